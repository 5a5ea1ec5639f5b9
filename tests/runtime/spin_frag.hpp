// The GLES timing shader of the runtime tests and brume-bench-gpu-clocks: `rounds` dependent
// integer steps per pixel (spin.comp's loop), so that a draw's work is proportional to it.
#pragma once

namespace brume::gpu::test {

inline constexpr const char* spin_fragment_shader = R"(#version 300 es
precision highp float;
precision highp int;
uniform uint u_rounds;
layout(location = 0) out vec4 colour;
void main() {
    uint x = uint(gl_FragCoord.x) + 64u * uint(gl_FragCoord.y);
    for (uint r = 0u; r < u_rounds; ++r) {
        x ^= x >> 15;
        x *= 0x2C1B3C6Du;
        x += r;
    }
    colour = vec4(float(x & 255u), 0.0, 0.0, 1.0);
}
)";

}  // namespace brume::gpu::test
