// brume/codegen/traced_cloud.hpp - the cloud kernels for the shader generator (F = Float).
//
// brume_render_cloud_pixel is brume::render_cloud_pixel (brume/render.hpp) behind a named function
// boundary, with the scene flattened into parameters (a GLSL function takes no C++ struct):
//
//   vec4 brume_render_cloud_pixel(int x, int y, int width, int height, vec3 eye, vec3 target,
//       vec3 up, float tan_half_fov_y, vec3 box_min, vec3 box_max, int steps, float offset,
//       float exit_transmittance, float sigma_a, float sigma_s, float hg_g, int shadow_steps,
//       vec3 to_light, vec3 irradiance)
//
// Used by the library registry (codegen/src/library.cpp, shaders/brume.glsl) and by the
// renderer's pixel entries (render/src/renderer.cpp), so both trace the same function.
#pragma once

#include <brume/render.hpp>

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

/// Calls brume_render_cloud_pixel (traced once per module).
inline Vec4 render_cloud_pixel_call(const Int& x, const Int& y, const Int& width, const Int& height,
                                    const cloud_scene<Float>& s) {
    return function(
        "render_cloud_pixel",
        {"x", "y", "width", "height", "eye", "target", "up", "tan_half_fov_y", "box_min", "box_max",
         "steps", "offset", "exit_transmittance", "sigma_a", "sigma_s", "hg_g", "shadow_steps",
         "to_light", "irradiance"},
        [](Int px, Int py, Int w, Int h, Vec3 eye, Vec3 target, Vec3 up, Float tan_half_fov_y,
           Vec3 box_min, Vec3 box_max, Int steps, Float offset, Float exit_transmittance,
           Float sigma_a, Float sigma_s, Float hg_g, Int shadow_steps, Vec3 to_light,
           Vec3 irradiance) {
            const cloud_scene<Float> scene{
                pinhole_camera<Float>{eye, target, up, tan_half_fov_y},
                box_min,
                box_max,
                march_settings<Float>{steps, offset, exit_transmittance},
                density_medium<Float>{sigma_a, sigma_s, hg_g, shadow_steps},
                directional_light<Float>{to_light, irradiance},
            };
            return brume::render_cloud_pixel(px, py, w, h, scene);
        },
        x, y, width, height, s.camera.eye, s.camera.target, s.camera.up, s.camera.tan_half_fov_y,
        s.box_min, s.box_max, s.settings.steps, s.settings.offset, s.settings.exit_transmittance,
        s.medium.sigma_a, s.medium.sigma_s, s.medium.hg_g, s.medium.shadow_steps, s.light.to_light,
        s.light.irradiance);
}

}  // namespace brume::codegen
