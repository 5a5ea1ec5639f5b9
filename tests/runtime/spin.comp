#version 450
// Timing shader for the runtime tests: `rounds` dependent integer mixing steps per invocation,
// so that a dispatch's work is proportional to `rounds` (test_vulkan.cpp, timestamps).
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) writeonly buffer Dst { uint v[]; } dst;
layout(push_constant) uniform Params { uint count; uint rounds; } params;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.count) return;
    uint x = i;
    for (uint r = 0u; r < params.rounds; ++r) {
        x ^= x >> 15;
        x *= 0x2C1B3C6Du;
        x += r;
    }
    dst.v[i] = x;
}
