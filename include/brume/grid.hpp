// brume/grid.hpp - a dense grid of voxel values placed by a box, sampled trilinearly.
//
// A grid of nx × ny × nz values fills the box [box_min, box_max]. Value (i, j, k) belongs to
// its voxel's centre, ((i + ½)/nx, (j + ½)/ny, (k + ½)/nz) in the box's normalised
// coordinates s ∈ [0, 1]³: the texel centres of a GL / Vulkan 3D texture. Between centres the
// grid is trilinear; beyond the outermost centres it is constant (clamp to edge). This is what
// GLSL `texture()` returns for a texture with LINEAR filtering and CLAMP_TO_EDGE wrapping
// (OpenGL ES 3.0 §3.8.10, Vulkan §16.6), with exact weights instead of the hardware's few
// bits of sub-texel precision, so a shader reading the grid with texelFetch and this kernel
// computes what the native instantiation computes, and one sampling the texture is within the
// filter's weight quantisation of it (dense_grid_view::sample emulates that).
//
// Units: p, box_min, box_max in scene units; s dimensionless; the values in the caller's unit
// (a density multiplier, for march's medium).
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <vector>

#include "geometry.hpp"
#include "kernel.hpp"
#include "math.hpp"

namespace brume {

namespace detail {

/// a + t·(b − a) for t < ½, b − (1 − t)·(b − a) above: exact at t = 0 and t = 1 and wherever
/// a = b (a constant region stays exactly constant), within 1.5 ulp of max(|a|, |b|)
/// otherwise; 1 − t is exact for t ≥ ½ (Sterbenz). a·(1 − t) + b·t, mix's form, is exact at
/// the ends but not for a = b.
template <class F>
F grid_lerp(F a, F b, F t) {
    F d = b - a;
    return select(t < F(0.5), a + t * d, b - (F(1) - t) * d);
}

/// (s − min)/(max − min) of one axis; ½ where the span is not positive (or NaN): a flat box
/// has one layer of voxels, and ½ is its centre.
template <class F>
F grid_axis_coordinate(F p, F lo, F hi) {
    F span = hi - lo;
    bool_t<F> valid = span > F(0);
    return select(valid, (p - lo) / select(valid, span, F(1)), F(0.5));
}

/// One axis's texel addressing: u = s·n − ½ clamped to [0, n − 1] (NaN → 0), the lower
/// texel i0 = floor(u) and upper i1 = min(i0 + 1, n − 1), and the weight t = u − i0 of i1
/// (exact: u and i0 are within a factor 2 of each other or i0 = 0). Clamping u rather than
/// the indices keeps floor's argument (and the int conversion) in range for any s, and gives
/// clamp-to-edge: below the first centre u = 0 (t = 0, texel 0), beyond the last u = n − 1.
template <class F>
struct grid_axis {
    int_t<F> i0, i1;
    F t;
};

template <class F>
grid_axis<F> grid_address(F s, int_t<F> n) {
    using I = int_t<F>;
    I last = max(n, I(1)) - I(1);
    F u = clamp_to_domain(s * F(last + I(1)) - F(0.5), F(0), F(last));
    I i0 = I(floor(u));
    return {i0, min(i0 + I(1), last), u - F(i0)};
}

/// Trilinear interpolation at normalised coordinates s: the 8 texels around s, lerped in x,
/// then y, then z. `weight` maps each axis's exact weight t to the weight used (the identity,
/// or the hardware filter's quantisation).
template <class F, class Fetch, class Weight>
F trilinear_at(const vec3<F>& s, int_t<F> nx, int_t<F> ny, int_t<F> nz, Fetch&& fetch,
               Weight&& weight) {
    grid_axis<F> x = grid_address<F>(s.x, nx), y = grid_address<F>(s.y, ny),
                 z = grid_address<F>(s.z, nz);
    F tx = weight(x.t), ty = weight(y.t), tz = weight(z.t);
    F c00 = grid_lerp(fetch(x.i0, y.i0, z.i0), fetch(x.i1, y.i0, z.i0), tx);
    F c10 = grid_lerp(fetch(x.i0, y.i1, z.i0), fetch(x.i1, y.i1, z.i0), tx);
    F c01 = grid_lerp(fetch(x.i0, y.i0, z.i1), fetch(x.i1, y.i0, z.i1), tx);
    F c11 = grid_lerp(fetch(x.i0, y.i1, z.i1), fetch(x.i1, y.i1, z.i1), tx);
    return grid_lerp(grid_lerp(c00, c10, ty), grid_lerp(c01, c11, ty), tz);
}

}  // namespace detail

/// The normalised coordinates s = (p − box_min)/(box_max − box_min) of p in the box, per
/// component (s ∈ [0, 1]³ inside the box, outside it beyond): the texture coordinates of the
/// grid that fills the box, for grid_trilinear and for a shader's texture(). An axis whose
/// span is not positive (a flat or inverted box, or NaN) gives s = ½ on that axis.
template <class F>
vec3<F> grid_coordinates(const vec3<F>& p, const vec3<F>& box_min, const vec3<F>& box_max) {
    return vec3<F>(detail::grid_axis_coordinate(p.x, box_min.x, box_max.x),
                   detail::grid_axis_coordinate(p.y, box_min.y, box_max.y),
                   detail::grid_axis_coordinate(p.z, box_min.z, box_max.z));
}

/// Trilinear value at p of the nx × ny × nz grid filling [box_min, box_max], clamped to the
/// edge: with s = grid_coordinates(p, box_min, box_max), per axis u = s·n − ½ clamped to
/// [0, n − 1], i0 = floor(u), t = u − i0, i1 = min(i0 + 1, n − 1), the value is the lerp in x,
/// then y, then z of the 8 voxels fetch(i, j, k), i ∈ {i0, i1} etc. (GL's LINEAR /
/// CLAMP_TO_EDGE addressing of a 3D texture: texel centres at (i + ½)/n). `fetch(int_t<F> i,
/// int_t<F> j, int_t<F> k)` returns voxel (i, j, k) as F and is only called with
/// 0 ≤ i < max(nx, 1) (and so on). Each lerp is a + t·(b − a) below t = ½ and
/// b − (1 − t)·(b − a) above: exact at t = 0, so the voxel values are reproduced exactly at
/// their centres (where u is computed exactly, e.g. dyadic boxes), and exact where
/// neighbours are equal. Domain: box_min < box_max, n ≥ 1 (n < 1 reads as 1), any p (NaN
/// reads voxel 0 on that axis). Error: u carries ~2n ulp of s, times the neighbours'
/// difference, plus ~1.5 ulp per lerp level.
/// Float error: 4.3e-7 relative (5 ulp) against the long-double instantiation on the same
/// inputs (docs/numerics.md).
/// GLSL: brume_grid_trilinear
template <class F, class Fetch>
F grid_trilinear(const vec3<F>& p, const vec3<F>& box_min, const vec3<F>& box_max, int_t<F> nx,
                 int_t<F> ny, int_t<F> nz, Fetch&& fetch) {
    return detail::trilinear_at<F>(grid_coordinates<F>(p, box_min, box_max), nx, ny, nz, fetch,
                                   [](F t) { return t; });
}

/// grid_coordinates and grid_trilinear with F deduced from the vectors, as GLM deduces:
/// grid_trilinear(glm::vec3{...}, lo, hi, nx, ny, nz, fetch).
template <vec3_of_scalar V>
V grid_coordinates(const V& p, const V& box_min, const V& box_max) {
    return grid_coordinates<component_t<V>>(p, box_min, box_max);
}
template <vec3_of_scalar V, class Fetch>
component_t<V> grid_trilinear(const V& p, const V& box_min, const V& box_max,
                              int_t<component_t<V>> nx, int_t<component_t<V>> ny,
                              int_t<component_t<V>> nz, Fetch&& fetch) {
    return grid_trilinear<component_t<V>>(p, box_min, box_max, nx, ny, nz, fetch);
}

/// A dense grid in host memory read as a shader reads a 3D texture: `data` holds
/// nx·ny·nz values, x fastest (voxel (i, j, k) at data[i + nx·(j + ny·k)]); `fetch` is
/// texelFetch (no bounds check: 0 ≤ i < nx, ...), `sample` is texture() with LINEAR filtering
/// and CLAMP_TO_EDGE at normalised coordinates s (grid_coordinates). With subtexel_bits = 0
/// sample is grid_trilinear's formula exactly; with b > 0 each axis's weight is rounded to b
/// fractional bits first, t → floor(t·2^b + ½)/2^b, as GPU filtering units do (8 bits on
/// current hardware: the Direct3D 11 functional specification §7.18.16.1 requires at least 8;
/// the exact rounding is the vendor's, so this emulates the size of the effect, not the bits).
/// The code generator's sampler (codegen::sampler3d) offers the same fetch and sample, so a
/// kernel template written against either runs natively and in a shader.
template <std::floating_point F>
struct dense_grid_view {
    const F* data = nullptr;
    int nx = 0, ny = 0, nz = 0;
    int subtexel_bits = 0;  ///< 0: exact weights; b in 1..23: weights rounded to b bits
    /// Values from one voxel to the next: 1, or the channel count of interleaved channels
    /// (then `data` points at the channel read).
    int stride = 1;

    F fetch(int i, int j, int k) const {
        return data[static_cast<std::size_t>(stride) *
                    (static_cast<std::size_t>(i) +
                     static_cast<std::size_t>(nx) *
                         (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k))];
    }
    F sample(const vec3<F>& s) const {
        const int bits = subtexel_bits;
        return detail::trilinear_at<F>(
            s, nx, ny, nz, [this](int i, int j, int k) { return fetch(i, j, k); },
            [bits](F t) {
                if (bits <= 0) return t;
                const F scale = F(std::ldexp(1.0, bits));
                return std::floor(t * scale + F(0.5)) / scale;
            });
    }
};

/// A density in [0, scale] as an 8-bit normalised texel, round(255·ρ/scale), which a GPU reads
/// back as texel/255 (the UNORM conversion of OpenGL ES 3.0 §2.1.6.1) times scale: a grid's
/// R8 texture and a baked uint8 file encode alike. Values outside [0, scale] saturate and NaN
/// reads 0; scale > 0 (host only, not a kernel).
inline std::uint8_t unorm8_density(float density, float scale) {
    const double v = 255.0 * double(density) / double(scale);
    if (!(v > 0.0)) return 0;
    return v >= 255.0 ? std::uint8_t(255) : std::uint8_t(std::lround(v));
}

/// The exact path of a grid read through an object with `fetch(i, j, k)` (dense_grid_view,
/// or codegen::sampler3d, whose fetch is a shader's texelFetch): grid_trilinear of its voxels.
template <class F, class Grid>
F sample_grid_exact(const Grid& grid, const vec3<F>& p, const vec3<F>& box_min,
                    const vec3<F>& box_max, int_t<F> nx, int_t<F> ny, int_t<F> nz) {
    return grid_trilinear<F>(
        p, box_min, box_max, nx, ny, nz,
        [&grid](int_t<F> i, int_t<F> j, int_t<F> k) { return grid.fetch(i, j, k); });
}

/// The filtered path: `grid.sample(grid_coordinates(p, box_min, box_max))` (a shader's
/// hardware-filtered texture read; natively dense_grid_view::sample). Same addressing as
/// sample_grid_exact; differs from it by the filter's weight precision only.
template <class F, class Grid>
F sample_grid_filtered(const Grid& grid, const vec3<F>& p, const vec3<F>& box_min,
                       const vec3<F>& box_max) {
    return grid.sample(grid_coordinates<F>(p, box_min, box_max));
}

namespace detail {

/// One axis of the cell walk of grid_content_interval: the texel coordinate along the ray,
/// u(t) = u_origin + t·du (u = s·n − ½), and the time at which the walk leaves cell c
/// (u ∈ [c, c + 1)), t = (face − u_origin)/du, computed from the ray's own origin each time:
/// no running sum to drift, and no rounding of the walk's start in it. `up`: the walk
/// visits increasing c on this axis (du > 0 walking forward, du < 0 walking back).
template <class F>
struct cell_axis {
    F u_origin, du, inv_du;
    bool_t<F> up, parallel;
    int_t<F> last;  ///< n − 1
};

template <class F>
cell_axis<F> cell_axis_of(F origin, F direction, F lo, F hi, int_t<F> n, bool backward) {
    using I = int_t<F>;
    I last = max(n, I(1)) - I(1);
    F size = hi - lo;
    F du = direction * F(last + I(1)) / select(size > F(0), size, F(1));
    bool_t<F> parallel = abs(du) < smallest_normal<F>();
    F u_origin = grid_axis_coordinate(origin, lo, hi) * F(last + I(1)) - F(0.5);
    bool_t<F> up = backward ? du < F(0) : du > F(0);
    return {u_origin, du, F(1) / select(parallel, F(1), du), up, parallel, last};
}

/// The cell holding time t (clamped to the half cells −1 and n − 1 at the faces).
template <class F>
int_t<F> cell_at(const cell_axis<F>& a, F t) {
    using I = int_t<F>;
    return I(floor(clamp_to_domain(a.u_origin + t * a.du, F(-1), F(a.last))));
}

/// When the walk leaves cell c on this axis; never (+float_max forward, −float_max back)
/// where the ray is parallel to the axis or c is the last cell that way.
template <class F>
F cell_leave(const cell_axis<F>& a, int_t<F> c, bool backward) {
    using I = int_t<F>;
    bool_t<F> end = select(a.up, c >= a.last, c <= I(-1));
    F face = F(select(a.up, c + I(1), c));
    F t = (face - a.u_origin) * a.inv_du;
    F never = backward ? -float_max<F>() : float_max<F>();
    return select(a.parallel || end, never, t);
}

/// A point of cell c on one axis, as normalised coordinate s: the cell's centre (c + 1)/n
/// where all its texels weigh ½, inside the half cells at the box's faces (c = −1, n − 1,
/// where the read is clamped to the face texels).
template <class F>
F cell_probe(int_t<F> c, int_t<F> n) {
    using I = int_t<F>;
    F count = F(max(n, I(1)));
    return clamp_to_domain(F(c + I(1)) / count, F(0.25) / count, F(1) - F(0.25) / count);
}

/// Walks the cells of r from t_start toward t_stop (forward: t_start < t_stop; backward: the
/// reverse) until one holds content; returns the time the walk entered that cell (t_start
/// for the first) as t_enter and t_exit, and whether one was found.
template <class F, class Density>
box_interval<F> first_content(const ray<F>& r, F t_start, F t_stop, const vec3<F>& lo,
                              const vec3<F>& hi, int_t<F> nx, int_t<F> ny, int_t<F> nz,
                              bool backward, Density&& density) {
    using I = int_t<F>;
    cell_axis<F> ax = cell_axis_of(r.origin.x, r.direction.x, lo.x, hi.x, nx, backward);
    cell_axis<F> ay = cell_axis_of(r.origin.y, r.direction.y, lo.y, hi.y, ny, backward);
    cell_axis<F> az = cell_axis_of(r.origin.z, r.direction.z, lo.z, hi.z, nz, backward);
    vec3<F> size = hi - lo;
    // The walk starts in the cell holding t_start (on a face, either: both are conservative,
    // the walk tests the cell it only touches); then cell indices, the time the current cell
    // was entered, found (1) or not (0).
    auto state = std::make_tuple(cell_at(ax, t_start), cell_at(ay, t_start), cell_at(az, t_start),
                                 t_start, I(0));
    I cells = max(nx, I(1)) + max(ny, I(1)) + max(nz, I(1)) + I(3);
    // Faces crossed within `tie` of each other are crossed together (a diagonal step): the
    // cells between them, which the ray only grazes, are not tested. So an edge or a corner of
    // cells that the ray passes through within rounding (a symmetric camera's diagonal pixels)
    // is not a decision the rounding can flip; at most `tie` of the ray inside such a grazed
    // cell is cut.
    F tie = F(0x1p-14) * (abs(t_start) + abs(t_stop));
    state = bounded_loop<F>(cells, state, [&](I, auto& st) {
        auto& [cx, cy, cz, t_cell, found] = st;
        vec3<F> probe(cell_probe<F>(cx, nx), cell_probe<F>(cy, ny), cell_probe<F>(cz, nz));
        bool_t<F> occupied = density(lo + probe * size) > F(0);
        F tx = cell_leave(ax, cx, backward), ty = cell_leave(ay, cy, backward),
          tz = cell_leave(az, cz, backward);
        F t_out = backward ? max(max(tx, ty), tz) : min(min(tx, ty), tz);
        F reach = backward ? t_out - tie : t_out + tie;
        bool_t<F> step_x = backward ? tx >= reach : tx <= reach;
        bool_t<F> step_y = backward ? ty >= reach : ty <= reach;
        bool_t<F> step_z = backward ? tz >= reach : tz <= reach;
        // The cell is left at the latest of the faces crossed together.
        F t_next = backward ? min(min(select(step_x, tx, t_out), select(step_y, ty, t_out)),
                                  select(step_z, tz, t_out))
                            : max(max(select(step_x, tx, t_out), select(step_y, ty, t_out)),
                                  select(step_z, tz, t_out));
        bool_t<F> move = !occupied;
        cx = select(move && step_x, select(ax.up, cx + I(1), cx - I(1)), cx);
        cy = select(move && step_y, select(ay.up, cy + I(1), cy - I(1)), cy);
        cz = select(move && step_z, select(az.up, cz + I(1), cz - I(1)), cz);
        t_cell = select(move, t_next, t_cell);
        found = select(occupied, I(1), I(0));
        return move && (backward ? t_next > t_stop : t_next < t_stop);
    });
    F t = std::get<3>(state);
    return {t, t, std::get<4>(state) == I(1)};
}

}  // namespace detail

/// The part of [t_min, t_max] of ray r (any direction length; t as in r) over which an
/// nx × ny × nz grid filling [box_min, box_max] can be non-zero: the cells between texel
/// centres (and the half cells at the faces) that the ray crosses are walked (Amanatides &
/// Woo, Eurographics 1987) from each end until one holds content, and the interval runs from
/// the entry of the first such cell to the exit of the last. A cell holds content iff
/// `density` is positive at its probe point, where every texel of the cell has a positive
/// trilinear weight (½ per axis; the face's texels in a half cell), so for densities ≥ 0
/// the test is exact and the cut is conservative: the density is 0 everywhere on the ray
/// outside the interval, up to rounding of a cell's boundary time (where the density
/// vanishes) and to 2^-14·(|t_min| + |t_max|) of the ray inside a cell it only grazes between
/// two faces it crosses within that distance of each other (crossed as one step).
/// Why: brume's march spreads its steps over the interval, so they fall where the content is
/// (the cloud example at 32 / 16 steps: relative RMSE 1.73 % → 0.47 %, docs/report.md).
/// Cost: one density read per cell walked, at most nx + ny + nz + 3 per end, stopping at the
/// first cell with content. Domain: box_min < box_max, n ≥ 1 (fewer reads as 1), `density`
/// the grid's read (grid_trilinear or the filtered path, times any scale ≥ 0). hit = false
/// when no crossed cell holds content (then t_enter = t_exit = t_min).
template <class F, class Density>
box_interval<F> grid_content_interval(const ray<F>& r, F t_min, F t_max, const vec3<F>& box_min,
                                      const vec3<F>& box_max, int_t<F> nx, int_t<F> ny, int_t<F> nz,
                                      Density&& density) {
    box_interval<F> front =
        detail::first_content(r, t_min, t_max, box_min, box_max, nx, ny, nz, false, density);
    box_interval<F> back =
        detail::first_content(r, t_max, t_min, box_min, box_max, nx, ny, nz, true, density);
    bool_t<F> hit = front.hit && back.hit && t_min < t_max;
    F enter = select(hit, front.t_enter, t_min);
    F exit = select(hit, max(back.t_enter, enter), t_min);
    return {enter, exit, hit};
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

/// A 64 × 32 × 16 grid on [−1, 1]³: every x centre on a line, then uniform points in the box
/// enlarged by ¼ on each side; then the same grid on random boxes.
template <class F>
std::vector<record> samples_grid_trilinear() {
    std::vector<record> out;
    using v3 = glm::vec<3, F>;
    const v3 lo(F(-1)), hi(F(1));
    for (int i = 0; i < 64; ++i)
        out.push_back(
            make_record(v3(F(-1 + (2 * i + 1) / 64.0), F(0.1), F(0.2)), lo, hi, 64, 32, 16));
    source rng(1111);
    for (int k = 0; k < 25000; ++k) {
        const v3 p(F(rng.uniform(-1.25L, 1.25L)), F(rng.uniform(-1.25L, 1.25L)),
                   F(rng.uniform(-1.25L, 1.25L)));
        out.push_back(make_record(p, lo, hi, 64, 32, 16));
    }
    for (int k = 0; k < 25000; ++k) {
        const v3 a(F(rng.uniform(-3, 0)), F(rng.uniform(-3, 0)), F(rng.uniform(-3, 0)));
        const v3 b(F(ld(a.x) + rng.log_uniform(1e-2L, 1e2L)),
                   F(ld(a.y) + rng.log_uniform(1e-2L, 1e2L)),
                   F(ld(a.z) + rng.log_uniform(1e-2L, 1e2L)));
        const v3 p(F(ld(a.x) + (ld(b.x) - ld(a.x)) * rng.uniform(-0.25L, 1.25L)),
                   F(ld(a.y) + (ld(b.y) - ld(a.y)) * rng.uniform(-0.25L, 1.25L)),
                   F(ld(a.z) + (ld(b.z) - ld(a.z)) * rng.uniform(-0.25L, 1.25L)));
        out.push_back(make_record(p, a, b, 64, 32, 16));
    }
    return out;
}

}  // namespace kernel::numerics

namespace describe {

// s: subtraction and 2.5-ulp division; u = s·n − ½ (n ≤ 64: ~2n ulp of s in u), floor, and
// seven lerps of exact voxel values (1/16 steps of the reference grid).
struct grid_trilinear {
    static constexpr const char* name = "grid_trilinear";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        auto around = uniform(-2.5, 2.5);
        auto low = uniform(-2, -0.5), high = uniform(0.5, 2);
        return {.params = {vector3("p", components(around, around, around),
                                   {{0.0f, 0.0f, 0.0f}, {-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}}),
                           vector3("box_min", components(low, low, low), {{-1.0f, -1.0f, -1.0f}}),
                           vector3("box_max", components(high, high, high), {{1.0f, 1.0f, 1.0f}}),
                           integer("nx", 1, 16, {1, 2, 64}), integer("ny", 1, 16, {1, 3}),
                           integer("nz", 1, 16, {1, 4})},
                .tolerance = {flush_floor,
                              "division, u = s n - 1/2, floor, 7 lerps: ~2n ulp of s times the "
                              "voxel step"},
                // Texel centres and edges of a 4 x 2 x 1 grid on [-1, 1]^3 (u exact), a point
                // far outside, a flat box, grids of one voxel and zero voxels.
                .cases = {{-0.75f, -0.5f, 0.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {0.25f, 0.5f, 0.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {0.0f, 0.0f, 0.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {-1.0f, -1.0f, -1.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {1.0f, 1.0f, 1.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {1e30f, -1e30f, 0.0f, -1, -1, -1, 1, 1, 1, 4, 2, 1},
                          {0.3f, 0.2f, 0.1f, -1, 0, -1, 1, 0, 1, 4, 2, 3},
                          {0.3f, 0.2f, 0.1f, -1, -1, -1, 1, 1, 1, 1, 1, 1},
                          {0.3f, 0.2f, 0.1f, -1, -1, -1, 1, 1, 1, 0, -1, 0}},
                .constrain = [](std::vector<float>& r) { kernel::domains::order_box(r, 3, 6); }};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "a 64 × 32 × 16 grid on [−1, 1]³ and on random boxes; p at every x centre, "
                    "uniform in the box ± ¼",
                .stable_form =
                    "u = s·n − ½ clamped to [0, n − 1] before floor; lerps exact at t = 0 and "
                    "for equal neighbours",
                .extra = in_both([]<class F>() { return samples_grid_trilinear<F>(); })};
    }
    static void evaluate(auto& a) {
        auto p = a.v3();
        auto lo = a.v3();
        auto hi = a.v3();
        auto nx = a.i();
        auto ny = a.i();
        auto nz = a.i();
        a.out(brume::grid_trilinear(p, lo, hi, nx, ny, nz, a.external(ext::grid_voxel{})));
    }
};

}  // namespace describe

using grid_kernels = kernel::list<describe::grid_trilinear>;

}  // namespace brume
