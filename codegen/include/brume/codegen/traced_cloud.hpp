// brume/codegen/traced_cloud.hpp - the cloud kernels for the shader generator (F = Float).
//
// brume_render_cloud_pixel is brume::render_cloud_pixel (brume/render.hpp) behind a named function
// boundary, with the scene flattened into parameters (described in render.hpp):
//
//   vec4 brume_render_cloud_pixel(int x, int y, int width, int height, vec3 eye, vec3 target,
//       vec3 up, float tan_half_fov_y, vec3 box_min, vec3 box_max, int steps, float offset,
//       float exit_transmittance, float sigma_a, float sigma_s, float hg_g, int shadow_steps,
//       vec3 to_light, vec3 irradiance)
//
// Used by the renderer's pixel entries (render/src/renderer.cpp). The function is the library
// registry's (call_library_kernel), so the renderer and shaders/brume.glsl trace the same one.
#pragma once

#include <brume/render.hpp>

#include "library.hpp"
#include "symbolic.hpp"

namespace brume::codegen {

/// Calls brume_render_cloud_pixel (traced once per module, from the kernel's description as
/// the library registry traces it). The scene travels as its leaf fields in BRUME_STRUCT order,
/// which is the order of the kernel's described parameters. A native scene becomes traced
/// constants with the generic codegen::traced_constant (symbolic.hpp).
inline Vec4 render_cloud_pixel_call(const Int& x, const Int& y, const Int& width, const Int& height,
                                    const cloud_scene<Float>& s) {
    std::vector<std::uint32_t> args;
    auto put = [&](const auto&... v) {
        (traced<std::remove_cvref_t<decltype(v)>>::flatten(v, args), ...);
    };
    put(x, y, width, height, s);  // the scene flattens in its described field order
    const std::vector<std::uint32_t> r = call_library_kernel("render_cloud_pixel", args);
    const std::uint32_t* it = r.data();
    return traced<Vec4>::make(it);
}

}  // namespace brume::codegen
