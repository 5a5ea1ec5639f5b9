// Shared by the GPU tests of the pixel shaders: the native integer-hash probe and its shaders,
// each built once per process.
#pragma once

#include <doctest/doctest.h>

#include "gpu_test.hpp"

#include "brume/render/image.hpp"
#include "brume/render/pixel_shaders.hpp"

namespace render_test {

using namespace brume::render;

inline constexpr int probe_w = 400, probe_h = 250;  // 10^5 hashes

inline const image& native_probe() {
    static const image img = hash_probe_native(probe_w, probe_h);
    return img;
}
inline const pixel_shaders& probe_shaders() {
    static const pixel_shaders s = hash_probe_shaders();
    return s;
}

}  // namespace render_test
