// brume/render.hpp - one pixel of a procedural cloud: camera ray -> density-box march.
//
// A composition with no formula of its own: it chains brume::camera_ray,
// brume::march_density_box and brume::cloud_density, so the native renderer (F = float), the
// code generator (F = codegen::Float, hence the Vulkan and GLES shaders) and any later scalar
// type evaluate the very same template.
#pragma once

#include "camera.hpp"
#include "geometry.hpp"
#include "kernel.hpp"
#include "march.hpp"
#include "math.hpp"
#include "noise.hpp"

namespace brume {

/// Everything a cloud pixel depends on besides its position in the image: a pinhole camera,
/// the box [box_min, box_max] bounding the density (brume::cloud_density is zero outside
/// |p| ≳ 1), how the view ray is sampled, the medium per unit density and the sun.
template <class F>
struct cloud_scene {
    pinhole_camera<F> camera;
    vec3<F> box_min;
    vec3<F> box_max;
    march_settings<F> settings;  ///< primary steps, sample offset, early-exit transmittance
    density_medium<F> medium;    ///< σa, σs per unit density [1/scene unit], HG g, shadow steps
    directional_light<F> light;  ///< unit direction toward the sun, irradiance
};
BRUME_STRUCT(cloud_scene, camera, box_min, box_max, settings, medium, light)

/// Radiance toward the eye and transmittance through pixel (x, y) of a width × height image
/// (pixel (0, 0) top-left, as brume::camera_ray): the view ray of the camera marched through
/// the density field brume::cloud_density inside the scene's box, single-scattered sunlight
/// with shadow rays to the box exit. Returns (radiance.rgb, transmittance); composite over a
/// background B as rgb + transmittance·B. Domain: that of camera_ray and march_density_box.
template <class F>
vec4<F> render_cloud_pixel(int_t<F> x, int_t<F> y, int_t<F> width, int_t<F> height,
                           const cloud_scene<F>& scene) {
    ray<F> view = camera_ray(scene.camera, x, y, width, height);
    march_result<F> m =
        march_density_box(view, scene.box_min, scene.box_max, scene.settings, scene.medium,
                          scene.light, [](const vec3<F>& p) { return cloud_density<F>(p); });
    return vec4<F>(m.radiance.x, m.radiance.y, m.radiance.z, m.transmittance);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

namespace describe {

// The render kernel around the default scene of render/include/brume/render/scene.hpp.
struct render_cloud_pixel {
    static constexpr const char* name = "render_cloud_pixel";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {integer("x", 0, 95, {0, 48}), integer("y", 0, 63, {0, 32}),
                           integer("width", 96, 96), integer("height", 64, 64),
                           structure<cloud_scene>(
                               "scene",
                               {structure<pinhole_camera>(
                                    "camera",
                                    {vector3("eye", components(uniform(-1, 1), uniform(-1, 1), uniform(2.5, 4)),
                                             {{0.0f, 0.3f, 3.2f}}),
                                     vector3("target",
                                             components(uniform(-0.2, 0.2), uniform(-0.2, 0.2), uniform(-0.2, 0.2)),
                                             {{0.0f, 0.0f, 0.0f}}),
                                     vector3("up", components(uniform(-0.1, 0.1), constant(1.0f), uniform(-0.1, 0.1)),
                                             {{0.0f, 1.0f, 0.0f}}),
                                     real("tan_half_fov_y", uniform(0.2, 0.6), {0.42f})}),
                                vector3("box_min", components(constant(-1.0f), constant(-1.0f), constant(-1.0f))),
                                vector3("box_max", components(constant(1.0f), constant(1.0f), constant(1.0f))),
                                structure<march_settings>(
                                    "settings",
                                    {integer("steps", 1, 64, {48}), real("offset", uniform(0, 1), {0.5f}),
                                     real("exit_transmittance", either(0.5, constant(0.0f), uniform(0, 0.1)),
                                          {0.01f})}),
                                structure<density_medium>(
                                    "medium", {real("sigma_a", log_uniform(0.01, 1), {0.2f}),
                                               real("sigma_s", log_uniform(0.1, 10), {6.0f}),
                                               real("hg_g", uniform(-0.9, 0.9), {0.2f}),
                                               integer("shadow_steps", 1, 8, {6})}),
                                structure<directional_light>(
                                    "light",
                                    {vector3("to_light", unit_vector(), {{-0.48f, 0.6f, 0.64f}}),
                                     vector3("irradiance",
                                             components(uniform(0, 30), uniform(0, 30), uniform(0, 30)),
                                             {{24.0f, 22.8f, 21.0f}})})})},
                .tolerance = {flush_floor, "camera_ray + march_density_box(cloud_density)"},
                // The default scene's centre pixel and a pixel on the cloud's lit side, exactly.
                .cases = {{48, 32, 96, 64, 0,    0.3f, 3.2f,  0,    0,    0, 0,
                           1,  0,  0.42f, -1, -1, -1,  1,    1,    1,    48, 0.5f,
                           0.01f, 0.2f, 6, 0.2f, 6, -0.48f, 0.6f, 0.64f, 24, 22.8f, 21},
                          {40, 22, 96, 64, 0,    0.3f, 3.2f,  0,    0,    0, 0,
                           1,  0,  0.42f, -1, -1, -1,  1,    1,    1,    48, 0.5f,
                           0.01f, 0.2f, 6, 0.2f, 6, -0.48f, 0.6f, 0.64f, 24, 22.8f, 21}},
                .cost = 200};
    }
    static void evaluate(auto& a) {
        using F = kernel::scalar_of<decltype(a)>;
        auto x = a.i();
        auto y = a.i();
        auto w = a.i();
        auto h = a.i();
        auto scene = kernel::read<cloud_scene>(a);
        a.out(brume::render_cloud_pixel<F>(x, y, w, h, scene));
    }
};

}  // namespace describe

using render_kernels = kernel::list<describe::render_cloud_pixel>;

}  // namespace brume
