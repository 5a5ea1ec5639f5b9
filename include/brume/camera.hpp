// brume/camera.hpp - primary rays of a pinhole camera, and a point projected back into its image.
#pragma once

#include <tuple>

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

/// The camera's orthonormal frame: the view direction, screen right = forward × up and the
/// true up = right × forward (right-handed), shared by camera_ray and project_to_pixel so that
/// one is the other's inverse operation for operation.
template <class F>
std::tuple<vec3<F>, vec3<F>, vec3<F>> camera_frame(const pinhole_camera<F>& camera) {
    vec3<F> forward = normalize(camera.target - camera.eye);
    vec3<F> right = normalize(cross(forward, camera.up));
    return {forward, right, cross(right, forward)};
}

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
    const auto [forward, right, true_up] = camera_frame(camera);
    F aspect = F(width) / F(height);
    F sx = (F(2) * (F(x) + F(0.5)) / F(width) - F(1)) * camera.tan_half_fov_y * aspect;
    F sy = (F(1) - F(2) * (F(y) + F(0.5)) / F(height)) * camera.tan_half_fov_y;
    return {camera.eye, normalize(forward + right * sx + true_up * sy)};
}

/// Where `point` appears in a width × height image of `camera`: its continuous pixel
/// coordinates (u, v), pixel (x, y) covering [x, x + 1) × [y, y + 1) with its centre at
/// (x + ½, y + ½) (camera_ray's convention: (0, 0) the top-left corner, u to the right, v down),
/// and its depth, the distance from the eye along the view direction [scene units]. The inverse
/// of camera_ray: every point of camera_ray(camera, x, y, width, height) in front of the eye
/// projects to (x + ½, y + ½). What a renderer needs to find a sample in another frame's image
/// (reprojection with the previous camera). Returns vec3(u, v, depth). Domain: as camera_ray
/// (a camera the host has checked). A point not in front of the eye (depth ≤ 0, NaN included)
/// has no image: (u, v) = (−1, −1), outside every image, with its depth; a point very close to
/// the eye's plane but in front may give |u| or |v| up to +inf (far outside the image), never
/// NaN. Float error: 0.00034 of the larger of u and v (4152 ulp), on points 10⁻³ from the eye
/// where p − eye cancels: the conditioning of a point given in float, not of the formula
/// (brume-numerics, docs/numerics.md).
/// GLSL: brume_project_to_pixel
template <class F>
vec3<F> project_to_pixel(const pinhole_camera<F>& camera, const vec3<F>& point, int_t<F> width,
                         int_t<F> height) {
    const auto [forward, right, true_up] = camera_frame(camera);
    vec3<F> d = point - camera.eye;
    F depth = dot(d, forward);
    bool_t<F> in_front = depth > F(0);
    F safe_depth = select(in_front, depth, F(1));  // the discarded side must not divide by 0
    F aspect = F(width) / F(height);
    // The screen offsets camera_ray scales by tan(fov/2)·aspect and tan(fov/2), recovered.
    F sx = dot(d, right) / (safe_depth * (camera.tan_half_fov_y * aspect));
    F sy = dot(d, true_up) / (safe_depth * camera.tan_half_fov_y);
    F u = (sx + F(1)) * (F(0.5) * F(width));
    F v = (F(1) - sy) * (F(0.5) * F(height));
    return vec3<F>(select(in_front, u, F(-1)), select(in_front, v, F(-1)), depth);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

/// A random camera of the camera kernels' samples: the eye 1 … 10 from the origin in a random
/// direction, the target in [−1, 1]³, a random up, tan(fov/2) log-uniform in [0.05, 3], an
/// image of up to 2048 × 2048 pixels.
template <class F>
struct sample_camera {
    glm::vec<3, F> eye, target, up;
    F tan_half;
    int width, height;
};

template <class F>
sample_camera<F> random_camera(source& rng) {
    sample_camera<F> c;
    const F distance = F(rng.uniform(1, 10));
    c.eye = random_unit<F>(rng) * distance;
    const ld z = rng.uniform(-1, 1), y = rng.uniform(-1, 1), x = rng.uniform(-1, 1);
    c.target = {F(x), F(y), F(z)};
    c.up = random_unit<F>(rng);
    c.tan_half = F(rng.log_uniform(0.05L, 3));
    c.width = 1 + rng.pick(2048);
    c.height = 1 + rng.pick(2048);
    return c;
}

template <class F>
std::vector<record> samples_camera_ray() {
    std::vector<record> out;
    source rng(1717);
    for (int k = 0; k < 20000; ++k) {
        const sample_camera<F> c = random_camera<F>(rng);
        const int px = rng.pick(c.width), py = rng.pick(c.height);
        out.push_back(make_record(c.eye, c.target, c.up, c.tan_half, px, py, c.width, c.height));
    }
    return out;
}

/// Points on random cameras' pixel rays at distances 1e-3 … 1e3 from the eye (the inverse of
/// camera_ray's samples), and points behind the eye.
template <class F>
std::vector<record> samples_project_to_pixel() {
    std::vector<record> out;
    source rng(1818);
    for (int k = 0; k < 20000; ++k) {
        const sample_camera<F> c = random_camera<F>(rng);
        // A point along the view of a random pixel, computed in long double, rounded to F.
        const glm::vec<3, ld> e = up(c.eye), f = glm::normalize(up(c.target) - e);
        const glm::vec<3, ld> r = glm::normalize(glm::cross(f, up(c.up))), u = glm::cross(r, f);
        const ld aspect = ld(c.width) / ld(c.height);
        const ld sx = (2 * rng.uniform() - 1) * ld(c.tan_half) * aspect;
        const ld sy = (2 * rng.uniform() - 1) * ld(c.tan_half);
        const ld t = rng.log_uniform(1e-3L, 1e3L) * (rng.pick(8) == 0 ? -1 : 1);
        const glm::vec<3, ld> p = e + (f + r * sx + u * sy) * t;
        const glm::vec<3, F> point(F(p.x), F(p.y), F(p.z));
        out.push_back(make_record(c.eye, c.target, c.up, c.tan_half, point, c.width, c.height));
    }
    return out;
}

}  // namespace kernel::numerics

namespace describe {

/// The camera parameter of the camera kernels' descriptions: eyes in front of the unit box,
/// looking near its centre, up near +y.
inline kernel::param camera_param() {
    using namespace kernel;
    return structure<pinhole_camera>(
        "camera",
        {vector3("eye", components(uniform(-4, 4), uniform(-4, 4), uniform(2, 5)),
                 {{0.0f, 0.3f, 3.2f}}),
         vector3("target", components(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5)),
                 {{0.0f, 0.0f, 0.0f}}),
         vector3("up", components(uniform(-0.2, 0.2), constant(1.0f), uniform(-0.2, 0.2)),
                 {{0.0f, 1.0f, 0.0f}}),
         real("tan_half_fov_y", uniform(0.1, 1.5), {0.42f})});
}

struct camera_ray {
    static constexpr const char* name = "camera_ray";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {
            .params = {camera_param(), integer("x", 0, 95, {0, 95}), integer("y", 0, 63, {0, 63}),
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

// camera_ray's frame, three dot products and two divisions: ~12 ulp of the largest output.
struct project_to_pixel {
    static constexpr const char* name = "project_to_pixel";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {
            .params = {camera_param(),
                       vector3("point", components(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)),
                               {{0.0f, 0.0f, 0.0f}, {0.0f, 0.3f, 4.0f}}),
                       integer("width", 96, 512, {96}), integer("height", 64, 512, {64})},
            .tolerance = {flush_floor, "camera_ray's frame, 3 dot products, 2 divisions: ~12 ulp"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "points on random cameras' pixel rays at 1e-3 … 1e3 from the eye, ⅛ behind it; "
                    "cameras as camera_ray's",
                .stable_form = "the camera's frame, offsets over depth (depth ≤ 0: (−1, −1))",
                .extra = in_both([]<class F>() { return samples_project_to_pixel<F>(); }),
                .groups = {2, 1},
                .lo = -signed_range};
    }
    /// (u, v, depth).
    static void evaluate(auto& a) {
        auto camera = kernel::read<pinhole_camera>(a);
        auto point = a.v3();
        auto w = a.i();
        auto h = a.i();
        a.out(brume::project_to_pixel(camera, point, w, h));
    }
};

}  // namespace describe

using camera_kernels = kernel::list<describe::camera_ray, describe::project_to_pixel>;

}  // namespace brume
