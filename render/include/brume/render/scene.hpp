// brume/render/scene.hpp - the default cloud scene, the one description every back-end uses.
//
// The native renderer instantiates it with F = float, the shader generator with
// F = codegen::Float (the values become literals of the traced entry), so the three renders
// see bit-identical parameters: F(double) rounds each value to float exactly once in both.
#pragma once

#include <brume/render.hpp>

namespace brume::render {

/// Image size of the default render (small, so that lavapipe and llvmpipe stay fast).
inline constexpr int default_width = 96;
inline constexpr int default_height = 64;

/// A cumulus puff of brume::cloud_density (dimensionless density, up to ~3 at the centre) in
/// the box [-1, 1]^3, seen from 3.2 units in front and slightly above, lit by a warm sun from
/// the upper left, a little behind the camera, so that the lit side faces the viewer and the
/// core is in its own shadow:
///   camera     eye (0, 0.3, 3.2) -> target (0, 0, 0), up +y, tan(fov_y / 2) = 0.42 (~45°)
///   march      48 primary steps sampled at mid-step (offset 0.5), stop below T = 0.01
///   medium     σa = 0.2, σs = 6 per unit density [1/scene unit], Henyey-Greenstein g = 0.2,
///              6 shadow steps to the box exit
///   sun        toward (-0.48, 0.6, 0.64) (unit length in exact arithmetic), irradiance
///              (24, 22.8, 21) [radiance unit × sr]
template <class F>
cloud_scene<F> default_cloud_scene() {
    cloud_scene<F> s{
        pinhole_camera<F>{vec3<F>(F(0), F(0.3), F(3.2)), vec3<F>(F(0), F(0), F(0)),
                          vec3<F>(F(0), F(1), F(0)), F(0.42)},
        vec3<F>(F(-1), F(-1), F(-1)),
        vec3<F>(F(1), F(1), F(1)),
        march_settings<F>{int_t<F>(48), F(0.5), F(0.01)},
        density_medium<F>{F(0.2), F(6), F(0.2), int_t<F>(6)},
        directional_light<F>{vec3<F>(F(-0.48), F(0.6), F(0.64)), vec3<F>(F(24), F(22.8), F(21))},
    };
    return s;
}

}  // namespace brume::render
