// brume/camera.hpp - primary rays of a pinhole camera.
#pragma once

#include "geometry.hpp"
#include "kernel.hpp"
#include "math.hpp"

namespace brume {

/// A pinhole camera looking from `eye` toward `target`, with `up` fixing the roll and a
/// vertical field of view given as tan(fov_y/2) (dimensionless, > 0).
/// GLSL: struct brume_pinhole_camera
template <class F>
struct pinhole_camera {
    vec3<F> eye;
    vec3<F> target;
    vec3<F> up;
    F tan_half_fov_y;
};
BRUME_STRUCT(pinhole_camera, eye, target, up, tan_half_fov_y)

/// The unit-direction ray through the centre of pixel (x, y) of a width × height image;
/// pixel (0, 0) is the top-left corner, x to the right, y down; screen right is
/// forward × up (right-handed coordinates). Domain: 0 ≤ x < width,
/// 0 ≤ y < height, eye ≠ target, up not parallel to the view direction, tan_half_fov_y > 0.
/// Outside it: pixels outside the image extrapolate the same pinhole projection (a unit
/// direction); a degenerate camera (eye = target, up parallel to the view direction, zero up,
/// width or height ≤ 0) has no defined direction, and the result is NaN natively. Cameras come
/// from the host, which must reject those (no select can repair a camera without a view
/// direction).
/// Float error: 6.7e-7 of the largest direction component (11 ulp) against the long-double
/// instantiation on the same inputs (brume-numerics, docs/numerics.md).
/// GLSL: brume_camera_ray
template <class F>
ray<F> camera_ray(const pinhole_camera<F>& camera, int_t<F> x, int_t<F> y, int_t<F> width,
                  int_t<F> height) {
    vec3<F> forward = normalize(camera.target - camera.eye);
    vec3<F> right = normalize(cross(forward, camera.up));
    vec3<F> true_up = cross(right, forward);
    F aspect = F(width) / F(height);
    F sx = (F(2) * (F(x) + F(0.5)) / F(width) - F(1)) * camera.tan_half_fov_y * aspect;
    F sy = (F(1) - F(2) * (F(y) + F(0.5)) / F(height)) * camera.tan_half_fov_y;
    return {camera.eye, normalize(forward + right * sx + true_up * sy)};
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

template <class F>
std::vector<record> samples_camera_ray() {
    std::vector<record> out;
    source rng(1717);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 20000; ++k) {
        const F distance = F(rng.uniform(1, 10));
        const V eye = random_unit<F>(rng) * distance;
        const ld z = rng.uniform(-1, 1), y = rng.uniform(-1, 1), x = rng.uniform(-1, 1);
        const V target{F(x), F(y), F(z)};
        const V up_dir = random_unit<F>(rng);
        const F tan_half = F(rng.log_uniform(0.05L, 3));
        const int width = 1 + rng.pick(2048), height = 1 + rng.pick(2048);
        const int px = rng.pick(width), py = rng.pick(height);
        out.push_back(make_record(eye, target, up_dir, tan_half, px, py, width, height));
    }
    return out;
}

}  // namespace kernel::numerics

namespace describe {

struct camera_ray {
    static constexpr const char* name = "camera_ray";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {
            .params =
                {structure<pinhole_camera>(
                     "camera",
                     {vector3("eye", components(uniform(-4, 4), uniform(-4, 4), uniform(2, 5)),
                              {{0.0f, 0.3f, 3.2f}}),
                      vector3(
                          "target",
                          components(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5)),
                          {{0.0f, 0.0f, 0.0f}}),
                      vector3("up",
                              components(uniform(-0.2, 0.2), constant(1.0f), uniform(-0.2, 0.2)),
                              {{0.0f, 1.0f, 0.0f}}),
                      real("tan_half_fov_y", uniform(0.1, 1.5), {0.42f})}),
                 integer("x", 0, 95, {0, 95}), integer("y", 0, 63, {0, 63}),
                 integer("width", 96, 512, {96}), integer("height", 64, 512, {64})},
            .tolerance = {flush_floor, "3 normalize (2 ulp inversesqrt), 2 divisions: ~10 ulp"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "eye at 1 … 10 from [−1, 1]³ targets, random up, tan(fov/2) ∈ [0.05, 3], "
                    "images up to 2048², random pixels",
                .stable_form = "normalised forward, right = forward × up, pixel-centre offsets",
                .extra = in_both([]<class F>() { return samples_camera_ray<F>(); }),
                .lo = -signed_range};
    }
    /// The ray: origin (the eye) and unit direction.
    static void evaluate(auto& a) {
        auto camera = kernel::read<pinhole_camera>(a);
        auto x = a.i();
        auto y = a.i();
        auto w = a.i();
        auto h = a.i();
        a.out(brume::camera_ray(camera, x, y, w, h));
    }
};

}  // namespace describe

using camera_kernels = kernel::list<describe::camera_ray>;

}  // namespace brume
