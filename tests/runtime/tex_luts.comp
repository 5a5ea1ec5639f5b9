#version 450
// Sampled-image plumbing for the runtime tests: a 1D LUT at binding 1 and a 2D LUT at binding
// 3 (binding 2 left empty), fetched texel by texel: dst[i] is lut1 texel i for i < n1, then
// lut2 texel (k % w2, k / w2) for k = i - n1 < n2.
layout(local_size_x = 32) in;
layout(std430, set = 0, binding = 0) writeonly buffer Dst { vec4 v[]; } dst;
layout(set = 0, binding = 1) uniform sampler1D lut1;
layout(set = 0, binding = 3) uniform sampler2D lut2;
layout(push_constant) uniform Params { int n1; int w2; int n2; } params;

void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i < params.n1) {
        dst.v[i] = texelFetch(lut1, i, 0);
    } else if (i - params.n1 < params.n2) {
        int k = i - params.n1;
        dst.v[i] = texelFetch(lut2, ivec2(k % params.w2, k / params.w2), 0);
    }
}
