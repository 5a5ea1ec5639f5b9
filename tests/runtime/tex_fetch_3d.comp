#version 450
// Sampled-image plumbing for the runtime tests: dst[i] = texelFetch(grid, voxel[i], 0).
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Voxels { ivec4 v[]; } voxels;
layout(std430, set = 0, binding = 1) writeonly buffer Dst { vec4 v[]; } dst;
layout(set = 0, binding = 2) uniform sampler3D grid;
layout(push_constant) uniform Params { uint count; } params;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < params.count) dst.v[i] = texelFetch(grid, voxels.v[i].xyz, 0);
}
