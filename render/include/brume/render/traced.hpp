// brume/render/traced.hpp - the cloud kernels for the shader generator (F = codegen::Float).
//
// brume_render_cloud_pixel is brume::render_cloud_pixel (brume/render.hpp) behind a named function
// boundary that takes the scene as one described struct (BRUME_STRUCT), emitted as GLSL structs:
//
//   vec4 brume_render_cloud_pixel(int x, int y, int width, int height, brume_cloud_scene scene)
//
// Used by the library registry (codegen/src/library.cpp, shaders/brume.glsl) and by the
// renderer's pixel entries (render/src/shaders.cpp), so both trace the same function.
#pragma once

#include <brume/codegen/symbolic.hpp>

#include <brume/render.hpp>

namespace brume::render {

/// A native scene (or any described struct, vector or scalar) as traced constants, each float
/// the literal of the shader bit for bit.
using codegen::traced_constant;

/// Calls brume_render_cloud_pixel (traced once per module).
inline codegen::Vec4 render_cloud_pixel_call(const codegen::Int& x, const codegen::Int& y,
                                             const codegen::Int& width, const codegen::Int& height,
                                             const cloud_scene<codegen::Float>& scene) {
    return codegen::function(
        "render_cloud_pixel", {"x", "y", "width", "height", "scene"},
        [](codegen::Int px, codegen::Int py, codegen::Int w, codegen::Int h,
           const cloud_scene<codegen::Float>& s) { return brume::render_cloud_pixel(px, py, w, h, s); },
        x, y, width, height, scene);
}

}  // namespace brume::render
