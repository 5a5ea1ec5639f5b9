// brume/codegen/traced_cloud.hpp - the cloud kernels for the shader generator (F = Float).
//
// brume_render_cloud_pixel is brume::render_cloud_pixel (brume/render.hpp) behind a named function
// boundary that takes the scene as one described struct (BRUME_STRUCT), emitted as GLSL structs:
//
//   vec4 brume_render_cloud_pixel(int x, int y, int width, int height, brume_cloud_scene scene)
//
// Used by the library registry (codegen/src/library.cpp, shaders/brume.glsl) and by the
// renderer's pixel entries (render/src/renderer.cpp), so both trace the same function. A native
// scene becomes traced constants with the generic codegen::traced_constant (symbolic.hpp).
#pragma once

#include <brume/render.hpp>

#include "symbolic.hpp"

namespace brume::codegen {

/// Calls brume_render_cloud_pixel (traced once per module).
inline Vec4 render_cloud_pixel_call(const Int& x, const Int& y, const Int& width, const Int& height,
                                    const cloud_scene<Float>& scene) {
    return function(
        "render_cloud_pixel", {"x", "y", "width", "height", "scene"},
        [](Int px, Int py, Int w, Int h, const cloud_scene<Float>& s) {
            return brume::render_cloud_pixel(px, py, w, h, s);
        },
        x, y, width, height, scene);
}

}  // namespace brume::codegen
