// brume/render.hpp - one pixel of a procedural cloud: camera ray -> density-box march.
//
// A composition with no formula of its own: it chains brume::camera_ray,
// brume::march_density_box and brume::cloud_density, so the native renderer (F = float), the
// code generator (F = codegen::Float, hence the Vulkan and GLES shaders) and any later scalar
// type evaluate the very same template.
#pragma once

#include "camera.hpp"
#include "geometry.hpp"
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

}  // namespace brume
