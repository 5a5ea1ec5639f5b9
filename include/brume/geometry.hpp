// brume/geometry.hpp - ray–box and ray–hull intersection for bounding a volume.
#pragma once

#include "kernel.hpp"
#include "math.hpp"

namespace brume {

/// A ray x(t) = origin + t·direction; direction need not be unit length (t then scales).
/// GLSL: struct brume_ray
template <class F>
struct ray {
    vec3<F> origin;
    vec3<F> direction;
};
BRUME_STRUCT(ray, origin, direction)

/// Parametric interval where a ray overlaps a box. `hit` is true when the interval is
/// non-empty and not entirely behind the origin (t_exit ≥ 0). t_enter is negative when the
/// origin is inside the box: march from max(t_enter, 0).
/// GLSL: struct brume_box_interval
template <class F>
struct box_interval {
    F t_enter;
    F t_exit;
    bool_t<F> hit;
};
BRUME_STRUCT(box_interval, t_enter, t_exit, hit)

namespace detail {

/// Slab interval of one axis. A direction component of ±0, or one so small (subnormal) that its
/// reciprocal would overflow, makes the ray parallel to the slab: the interval is then
/// everything when the origin lies in [lo, hi] (boundary included) and nothing otherwise.
/// That case is selected explicitly, because the general formula forms 0·∞ = NaN when the
/// origin sits on a slab plane; ±float_max stands for ±∞ (GLSL ES 3.00 does not guarantee
/// infinities). Treating subnormal components as 0 also matches GPUs that flush them to 0.
/// `parallel_below` (default the smallest normal float) is the |direction| below which the ray
/// counts as parallel.
template <class F>
void slab(F origin, F direction, F lo, F hi, F& t_near, F& t_far,
          F parallel_below = smallest_normal<F>()) {
    bool_t<F> parallel = abs(direction) < parallel_below;
    F inv = F(1) / select(parallel, F(1), direction);
    F t_lo = (lo - origin) * inv;
    F t_hi = (hi - origin) * inv;
    bool_t<F> inside = origin >= lo && origin <= hi;
    F big = float_max<F>();
    t_near = select(parallel, select(inside, -big, big), min(t_lo, t_hi));
    t_far = select(parallel, select(inside, big, -big), max(t_lo, t_hi));
}

}  // namespace detail

/// Ray–box intersection by the slab method (Kay & Kajiya 1986): the ray overlaps the box
/// [box_min, box_max] for t in [max over axes of t_near, min over axes of t_far].
/// Domain: box_min ≤ box_max component-wise; any direction, including ±0 components (a zero
/// direction vector hits iff the origin is inside). Exact up to one division per axis:
/// Float error: 1.6e-7 relative (2 ulp) measured (brume-numerics, docs/numerics.md).
/// Outside the domain: box_min > box_max on an axis is an empty box, and a NaN component of
/// the origin, direction or box gives hit = false, with unspecified t_enter and t_exit.
/// GLSL: brume_intersect_box
template <class F>
box_interval<F> intersect_box(const ray<F>& r, const vec3<F>& box_min, const vec3<F>& box_max) {
    F nx, fx, ny, fy, nz, fz;
    detail::slab(r.origin.x, r.direction.x, box_min.x, box_max.x, nx, fx);
    detail::slab(r.origin.y, r.direction.y, box_min.y, box_max.y, ny, fy);
    detail::slab(r.origin.z, r.direction.z, box_min.z, box_max.z, nz, fz);
    F t_enter = max(max(nx, ny), nz);
    F t_exit = min(min(fx, fy), fz);
    // The slab formula alone would treat an inverted box as the swapped one, and min/max
    // drop or keep a NaN depending on the operand order (GLSL leaves it undefined). So the box
    // must be ordered (false for NaN bounds) and each axis's own interval non-empty, which
    // holds for every finite input that hits and is false where an origin or direction
    // component is NaN. With a constant box the first three tests fold away in a shader.
    bool_t<F> ordered = box_min.x <= box_max.x && box_min.y <= box_max.y && box_min.z <= box_max.z;
    bool_t<F> axes = nx <= fx && ny <= fy && nz <= fz;
    return {t_enter, t_exit, ordered && axes && t_enter <= t_exit && t_exit >= F(0)};
}

/// A convex bound of a volume's content inside its box: a 26-sided discrete orientation
/// polytope (k-DOP, Klosowski et al., IEEE TVCG 1998), the intersection of 13 slabs
/// lo ≤ n·s ≤ hi in the box's normalised coordinates s = (p − box_min)/(box_max − box_min)
/// ∈ [0, 1]³. The normals n have components in {−1, 0, 1}: the 3 axes (axis_*), the face
/// diagonals x + y, x + z, y + z (sum_*) and x − y, x − z, y − z (diff_*), and the body
/// diagonals x + y − z, x − y + z, −x + y + z (odd_*) and x + y + z (all_*). Held in normalised
/// coordinates, the same hull bounds the content when the box is moved or resized. lo > hi
/// on any slab is an empty hull. Dimensionless.
template <class F>
struct slab_hull {
    vec3<F> axis_lo, axis_hi, sum_lo, sum_hi, diff_lo, diff_hi, odd_lo, odd_hi;
    F all_lo, all_hi;
};
BRUME_STRUCT(slab_hull, axis_lo, axis_hi, sum_lo, sum_hi, diff_lo, diff_hi, odd_lo, odd_hi, all_lo,
             all_hi)

/// The whole box as a slab_hull: every slab at the range n·s takes over [0, 1]³.
template <class F>
slab_hull<F> box_hull() {
    return {vec3<F>(F(0)), vec3<F>(F(1)),  vec3<F>(F(0)), vec3<F>(F(2)), vec3<F>(F(-1)),
            vec3<F>(F(1)), vec3<F>(F(-1)), vec3<F>(F(2)), F(0),          F(3)};
}

/// Where a ray overlaps the box [box_min, box_max] and the hull inside it: the slab method of
/// intersect_box over the box's 3 slabs and the hull's 13, the latter in normalised
/// coordinates (origin (o − box_min)/size, direction d/size, so t keeps its meaning).
/// Projections onto the normals are sums and differences of components, never products.
/// Why: a march over the hull's interval spends its steps where the content is (the
/// steps are shorter), and a shadow ray ends where the content ends.
/// A slab whose |n·d| is below 2^-14·|d|₁ (normalised) counts as parallel (see the body).
/// Domain: as intersect_box; box_min < box_max on every axis. Error: each slab's t is
/// (lo − n·o)/(n·d) with two or three rounded additions on each side (a few ulp of the
/// projected values, more where n·d cancels: then the slab is nearly parallel and its t
/// large); hulls built by brume::scenes::occupied_hull are widened by 2^-10 of the box so
/// that such errors never cut off content. Outside the domain as intersect_box: hit = false
/// for an empty hull, a degenerate box or NaN inputs.
template <class F>
box_interval<F> intersect_hull(const ray<F>& r, const vec3<F>& box_min, const vec3<F>& box_max,
                               const slab_hull<F>& h) {
    box_interval<F> box = intersect_box(r, box_min, box_max);
    vec3<F> size = box_max - box_min;
    vec3<F> o = (r.origin - box_min) / size;
    vec3<F> d = r.direction / size;
    F t_enter = box.t_enter, t_exit = box.t_exit;
    bool_t<F> nonempty = box.hit;
    // A projection n·d that is 0 but for rounding (d.x − d.y of a diagonal ray) must not be a
    // decision that rounding flips: below 2^-14·|d|₁ (far above a direction's rounding, a few
    // ulp) the slab counts as parallel. That cuts nothing of a hull widened by 2^-10, as
    // occupied_hull's are: a ray outside such a slab approaches its content at under
    // 2^-14·|d|₁ per unit t, so it needs t > 16/|d|₁ ≥ 9/|d|₂ to reach it, longer than any
    // chord of the unit box (√3/|d|₂).
    F parallel_below = max(F(0x1p-14) * ((abs(d.x) + abs(d.y)) + abs(d.z)), smallest_normal<F>());
    auto clip = [&](F origin, F direction, F lo, F hi) {
        F t_near, t_far;
        detail::slab(origin, direction, lo, hi, t_near, t_far, parallel_below);
        t_enter = max(t_enter, t_near);
        t_exit = min(t_exit, t_far);
        nonempty = nonempty && t_near <= t_far;
    };
    clip(o.x, d.x, h.axis_lo.x, h.axis_hi.x);
    clip(o.y, d.y, h.axis_lo.y, h.axis_hi.y);
    clip(o.z, d.z, h.axis_lo.z, h.axis_hi.z);
    clip(o.x + o.y, d.x + d.y, h.sum_lo.x, h.sum_hi.x);
    clip(o.x + o.z, d.x + d.z, h.sum_lo.y, h.sum_hi.y);
    clip(o.y + o.z, d.y + d.z, h.sum_lo.z, h.sum_hi.z);
    clip(o.x - o.y, d.x - d.y, h.diff_lo.x, h.diff_hi.x);
    clip(o.x - o.z, d.x - d.z, h.diff_lo.y, h.diff_hi.y);
    clip(o.y - o.z, d.y - d.z, h.diff_lo.z, h.diff_hi.z);
    clip((o.x + o.y) - o.z, (d.x + d.y) - d.z, h.odd_lo.x, h.odd_hi.x);
    clip((o.x - o.y) + o.z, (d.x - d.y) + d.z, h.odd_lo.y, h.odd_hi.y);
    clip((o.y + o.z) - o.x, (d.y + d.z) - d.x, h.odd_lo.z, h.odd_hi.z);
    clip((o.x + o.y) + o.z, (d.x + d.y) + d.z, h.all_lo, h.all_hi);
    return {t_enter, t_exit, nonempty && t_enter <= t_exit && t_exit >= F(0)};
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

template <class F>
std::vector<record> samples_intersect_box() {
    std::vector<record> out;
    source rng(808);
    using V = glm::vec<3, F>;
    auto draw3 = [&](ld lo, ld hi) {
        const ld z = rng.uniform(lo, hi), y = rng.uniform(lo, hi), x = rng.uniform(lo, hi);
        return glm::vec<3, ld>(x, y, z);
    };
    for (int k = 0; k < 100000; ++k) {
        const ld size = rng.log_uniform(1e-2L, 1e2L);
        const glm::vec<3, ld> centre = draw3(-10, 10);
        const glm::vec<3, ld> below = draw3(0.2L, 1), above = draw3(0.2L, 1);
        const V lo(centre - size * below), hi(centre + size * above);
        // Origins inside and around the box, aimed roughly at it; a quarter of the directions
        // get one or two components of +0 or −0 (rays parallel to slabs).
        const V origin(centre + 3 * size * draw3(-1, 1));
        V dir = random_unit<F>(rng);
        const glm::vec<3, ld> aim = centre - up(origin);
        if (rng.pick(2) == 0) {
            const ld n = std::sqrt(aim.x * aim.x + aim.y * aim.y + aim.z * aim.z);
            if (n > 0) dir = V(aim / n + 0.2L * up(dir));
        }
        if (rng.pick(4) == 0) {
            const int axis = rng.pick(3);
            dir[axis] = rng.pick(2) ? F(0) : F(-0.0);
            if (rng.pick(2)) dir[(axis + 1) % 3] = rng.pick(2) ? F(0) : F(-0.0);
        }
        out.push_back(make_record(origin, dir, lo, hi));
    }
    return out;
}

}  // namespace kernel::numerics

namespace describe {

// Per slab 1/d (2.5 ulp) times (lo − o) (1 ulp + the subtraction's 1 ulp, which cancels when
// the origin is near a slab plane); ±0 and subnormal components are exact "parallel"
// selections (a subnormal reads as itself or 0, both below FLT_MIN).
struct intersect_box {
    static constexpr const char* name = "intersect_box";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using namespace kernel::domains;
        return {.params = {structure<ray>(
                               "view",
                               {vector3("origin",
                                        components(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)),
                                        {{0.0f, 0.0f, 0.0f}}),
                                vector3("direction", unit_vector(), direction_extremes())}),
                           vector3("box_min", components(box_low(), box_low(), box_low())),
                           vector3("box_max", components(box_high(), box_high(), box_high()))},
                .tolerance = {flush_floor,
                              "per slab (lo - o) / d: median 25 ulp (cancellation near a plane)"},
                // Origins on the slab planes of [-1, 1]^3 with a direction parallel to them
                // (boundary included), a degenerate box, the origin on a corner.
                .cases = {{1, 0, 0, 0, 1, 0, -1, -1, -1, 1, 1, 1},
                          {-1, 0, 0, 0, 0, -1, -1, -1, -1, 1, 1, 1},
                          {1.5f, 0, 0, 0, 1, 0, -1, -1, -1, 1, 1, 1},
                          {0, 0, -3, 0, 0, 1, 0, 0, 0, 0, 0, 0},
                          {1, 1, 1, -1, -0.0f, 0, -1, -1, -1, 1, 1, 1},
                          {0, 0, 5, 0, 0, 1, -1, -1, -1, 1, 1, 1}},
                .constrain = [](std::vector<float>& r) { order_box(r, 6, 9); }};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "boxes 1e-2 … 1e2 at ±10, origins in and around, ¼ of directions with ±0 "
                    "components",
                .stable_form = "slab test, ±0 direction selected explicitly (no 0·∞)",
                .relative_to = "\\|ref\\| (t_enter, t_exit, on a hit); hit exact",
                .extra = in_both([]<class F>() { return samples_intersect_box<F>(); }),
                .lo = -signed_range,
                .only_where_flags_set = true};
    }
    static void evaluate(auto& a) {
        auto view = kernel::read<ray>(a);
        auto lo = a.v3();
        auto hi = a.v3();
        a.out(brume::intersect_box(view, lo, hi));
    }
};

}  // namespace describe

using geometry_kernels = kernel::list<describe::intersect_box>;

}  // namespace brume
