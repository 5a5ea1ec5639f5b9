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

/// A native scene as traced constants (each float is the literal of the shader, bit for bit).
inline Vec3 traced_constant(const glm::vec3& v) { return Vec3(Float(v.x), Float(v.y), Float(v.z)); }
inline cloud_scene<Float> traced_constant(const cloud_scene<float>& s) {
    return cloud_scene<Float>{
        pinhole_camera<Float>{traced_constant(s.camera.eye), traced_constant(s.camera.target),
                              traced_constant(s.camera.up), Float(s.camera.tan_half_fov_y)},
        traced_constant(s.box_min),
        traced_constant(s.box_max),
        march_settings<Float>{Int(s.settings.steps), Float(s.settings.offset),
                              Float(s.settings.exit_transmittance)},
        density_medium<Float>{Float(s.medium.sigma_a), Float(s.medium.sigma_s),
                              Float(s.medium.hg_g), Int(s.medium.shadow_steps)},
        directional_light<Float>{traced_constant(s.light.to_light),
                                 traced_constant(s.light.irradiance)},
    };
}

/// Calls brume_render_cloud_pixel (traced once per module, from the kernel's description as
/// the library registry traces it). The scene travels flattened in the described order.
inline Vec4 render_cloud_pixel_call(const Int& x, const Int& y, const Int& width, const Int& height,
                                    const cloud_scene<Float>& s) {
    std::vector<std::uint32_t> args;
    auto put = [&](const auto&... v) {
        (traced<std::remove_cvref_t<decltype(v)>>::flatten(v, args), ...);
    };
    put(x, y, width, height, s.camera.eye, s.camera.target, s.camera.up, s.camera.tan_half_fov_y,
        s.box_min, s.box_max, s.settings.steps, s.settings.offset, s.settings.exit_transmittance,
        s.medium.sigma_a, s.medium.sigma_s, s.medium.hg_g, s.medium.shadow_steps,
        s.light.to_light, s.light.irradiance);
    const std::vector<std::uint32_t> r = call_library_kernel("render_cloud_pixel", args);
    const std::uint32_t* it = r.data();
    return traced<Vec4>::make(it);
}

}  // namespace brume::codegen
