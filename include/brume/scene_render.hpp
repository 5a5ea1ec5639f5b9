// brume/scene_render.hpp - one pixel of a brume::scene (scene.hpp), from the kernels alone.
//
// A composition with no formula of its own beyond the choice of kernels: camera_ray, then per
// medium either a closed form or a march (brume/march.hpp), the phase function, the sun's
// shadow and the emission the scene asks for. One template, render_pixel: the scene's choices
// (which medium, which phase, whether there is a sun, sky light or emission) are brume::if_stmt
// branches on `scene_switches<F>`, and its numbers are `scene_values<F>`. Natively and in a
// specialised shader the switches are literals, so each branch is decided while tracing and a
// shader holds only the code of the choices its scene made; the general shader makes every
// switch a uniform (codegen/include/brume/codegen/scene_shader.hpp). The native render
// (F = float, double), the bounds of tests/render/test_scene_bounds.cpp and every generated
// shader (F = codegen::Float) evaluate this one template.
//
// Closed forms (`form::closed`, the default):
//   homogeneous box  transmittance e^(−σt·Δ); sun single scattering σs·p(θ)·E·I with I
//                    brume::homogeneous_box_sun_integral (no primary march, no shadow loop);
//                    sky light and emission σs·A·J and σa·Le·J, J = Δ·(1 − e^(−σt·Δ))/(σt·Δ)
//   height fog       transmittance to the background from brume::exponential_fog_optical_depth;
//                    the sun's shadow from the same closed form along the light ray (no shadow
//                    loop); the in-scattered light is marched
//   grid, noise      marched, shadow rays marched to the box exit in graded steps
//                    (shadow_transmittance_graded, the steps growing toward the light); a
//                    grid's view rays span only its cells with content (occupied_hull, then
//                    grid_content_interval) and its shadow rays end at the hull's far side
//                    (brume's integrator; the recipes march the box)
// `form::marched` marches every medium the same way (primary march, shadow loop, the march's
// own transmittance): the reference the closed forms are tested against, and what a general
// shader without closed forms computes.
//
// Light model (single scattering): the sun's in-scattered radiance per unit σs is
// p(θ)·E·T_sun(x) with cos θ = dot(to_light, view direction) (the convention of
// brume::hg_phase: g > 0 scatters forward); the sky light is a uniform radiance A from every
// direction, not shadowed by the medium, so its in-scattered radiance per unit σs is A (every
// phase function integrates to 1 over the sphere). Emission is σa·Le with Le the blackbody
// table's colour at density_to_temperature(density factor); the table holds
// blackbody_rgb(T)·blackbody_luminance(T)/blackbody_luminance(kelvin_hi) (luminance 1 at
// kelvin_hi, dimmer and redder below it), so a fire's core is the brightest.
// The result is (radiance + transmittance·background, transmittance).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "camera.hpp"
#include "emission.hpp"
#include "fog.hpp"
#include "geometry.hpp"
#include "grid.hpp"
#include "homogeneous.hpp"
#include "march.hpp"
#include "math.hpp"
#include "medium.hpp"
#include "noise.hpp"
#include "phase.hpp"
#include "recipe.hpp"
#include "scene.hpp"
#include "transmittance.hpp"

namespace brume::scenes {

/// Which way a medium with a closed form is rendered.
enum class form { closed, marched };

/// brume's shadow rays take graded steps (brume::shadow_transmittance_graded), the last this
/// many times the first: short steps near the sample, where the light's attenuation starts,
/// long ones toward the light. 3 was chosen as the growth closest to the best one for every
/// example and shadow-step count, grids marched over their content (docs/report.md, "The
/// integrators", tabulates the growths tried). The recipes keep uniform steps: they are the
/// baselines.
inline constexpr double shadow_growth = 3.0;

/// The numbers of a scene as F values, named by their scene paths. A value that the scene's
/// variants do not use holds its default (it is never read).
template <class F>
struct scene_values {
    F sigma_a, sigma_s;                       // medium.sigma_a, medium.sigma_s
    brume::vec3<F> box_min, box_max;          // medium.box.min, .max
    F reference_height, scale_height;         // height fog
    F frequency, threshold, falloff, radius;  // noise
    F density_scale;                          // grid, noise
    F g, g1, g2, blend;                       // phase
    brume::vec3<F> to_light, sun_colour;      // light.sun.direction, .colour
    F sun_intensity;                          // light.sun.intensity
    int_t<F> shadow_steps;                    // light.sun.shadow_steps
    brume::vec3<F> ambient;                   // light.ambient
    F density_lo, density_hi;                 // emission
    int_t<F> steps;                           // march.steps
    F exit_transmittance, offset;             // march
    F density_cutoff, shadow_distance;        // march, the recipe integrators
    slab_hull<F> hull;               // a grid's occupied_hull (box_hull otherwise); derived
    brume::vec3<F> eye, target, up;  // camera
    F tan_half_fov_y;                // tan(camera.fov_y / 2)
    brume::vec3<F> background;
};

/// The slab_hull (geometry.hpp) of the points where a density grid's trilinear read, exact
/// or filtered (grid.hpp), can be non-zero: voxel (i, j, k) with a non-zero density enters the
/// reads for normalised coordinates within one voxel of its centre ((i + ½)/nx, ...), since
/// u = s·n − ½ takes the voxels floor(u) and floor(u) + 1. So the hull spans the cubes of
/// half-width (1/nx, 1/ny, 1/nz) around those centres, each slab widened by 2^-10 (in
/// normalised units) against the rounding of a ray's intersection. A grid with no non-zero
/// density (NaN counts as non-zero) has an empty hull (lo = 1 > hi = 0 on every slab). Host
/// only: the scene's shaders hold it as constants.
inline slab_hull<double> occupied_hull(const density_grid& g) {
    const int nx = std::max(g.dimensions[0], 1), ny = std::max(g.dimensions[1], 1),
              nz = std::max(g.dimensions[2], 1);
    // The 13 normals in slab_hull's order: axes, sums, differences, odd diagonals, all.
    static constexpr int normals[13][3] = {
        {1, 0, 0},  {0, 1, 0},  {0, 0, 1},  {1, 1, 0},  {1, 0, 1},  {0, 1, 1}, {1, -1, 0},
        {1, 0, -1}, {0, 1, -1}, {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, 1}};
    const double hx = 1.0 / nx, hy = 1.0 / ny, hz = 1.0 / nz;
    double lo[13], hi[13], reach[13];
    for (int m = 0; m < 13; ++m) {
        lo[m] = INFINITY;
        hi[m] = -INFINITY;
        const int* n = normals[m];
        reach[m] = std::abs(n[0]) * hx + std::abs(n[1]) * hy + std::abs(n[2]) * hz;
    }
    const std::size_t count = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const std::size_t at =
                    std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * k);
                if (at >= g.densities.size() || at >= count || g.densities[at] == 0.0f) continue;
                const double c[3] = {(i + 0.5) * hx, (j + 0.5) * hy, (k + 0.5) * hz};
                for (int m = 0; m < 13; ++m) {
                    const int* n = normals[m];
                    const double along = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
                    lo[m] = std::min(lo[m], along);
                    hi[m] = std::max(hi[m], along);
                }
            }
    constexpr double margin = 1.0 / 1024.0;
    for (int m = 0; m < 13; ++m) {
        if (!(lo[m] <= hi[m])) {
            lo[m] = 1.0;
            hi[m] = 0.0;
        } else {
            lo[m] -= reach[m] + margin;
            hi[m] += reach[m] + margin;
        }
    }
    return {{lo[0], lo[1], lo[2]},
            {hi[0], hi[1], hi[2]},
            {lo[3], lo[4], lo[5]},
            {hi[3], hi[4], hi[5]},
            {lo[6], lo[7], lo[8]},
            {hi[6], hi[7], hi[8]},
            {lo[9], lo[10], lo[11]},
            {hi[9], hi[10], hi[11]},
            lo[12],
            hi[12]};
}

/// Fills scene_values from `s` through `src`, which decides what each value becomes:
///   src.real(path, double) -> F, src.integer(path, int) -> int_t<F>,
///   src.vector(path, glm::dvec3) -> brume::vec3<F>
/// (natively a literal; the shader generator makes a tweakable path a uniform). Paths are
/// those of docs/scenes.md and scenes::tweakable_paths, except medium.hull.*: a grid's
/// occupied_hull, derived from its voxels (no scene key; a uniform only in the general shader).
template <class F, class Source>
scene_values<F> bind_values(const scene& s, Source&& src) {
    // Each value by its scene key (brume/scene_schema.hpp), its default where the scene's
    // choices leave it out.
    const auto real = [&](const char* path) { return src.real(path, real_of(s, path)); };
    const auto vector = [&](const char* path) { return src.vector(path, vector_of(s, path)); };
    const auto integer = [&](const char* path) { return src.integer(path, integer_of(s, path)); };
    scene_values<F> v{};
    v.sigma_a = real("medium.sigma_a");
    v.sigma_s = real("medium.sigma_s");
    v.box_min = vector("medium.box.min");
    v.box_max = vector("medium.box.max");
    v.reference_height = real("medium.reference_height");
    v.scale_height = real("medium.scale_height");
    v.frequency = real("medium.frequency");
    v.threshold = real("medium.threshold");
    v.falloff = real("medium.falloff");
    v.radius = real("medium.radius");
    v.density_scale = real("medium.density_scale");
    v.g = real("phase.g");
    v.g1 = real("phase.g1");
    v.g2 = real("phase.g2");
    v.blend = real("phase.blend");
    v.to_light = vector("light.sun.direction");
    v.sun_colour = vector("light.sun.colour");
    v.sun_intensity = real("light.sun.intensity");
    v.shadow_steps = integer("light.sun.shadow_steps");
    v.ambient = vector("light.ambient");
    v.density_lo = real("emission.density_lo");
    v.density_hi = real("emission.density_hi");
    v.steps = integer("march.steps");
    v.exit_transmittance = real("march.exit_transmittance");
    v.offset = real("march.offset");
    v.density_cutoff = real("march.density_cutoff");
    v.shadow_distance = real("march.shadow_distance");
    v.eye = vector("camera.eye");
    v.target = vector("camera.target");
    v.up = vector("camera.up");
    v.tan_half_fov_y = src.tan_half_angle("camera.fov_y", real_of(s, "camera.fov_y"));
    v.background = vector("background");
    const auto* grid = std::get_if<density_grid>(&s.medium);
    const slab_hull<double> h = grid ? occupied_hull(*grid) : box_hull<double>();
    v.hull = {
        src.vector("medium.hull.axis_lo", h.axis_lo), src.vector("medium.hull.axis_hi", h.axis_hi),
        src.vector("medium.hull.sum_lo", h.sum_lo),   src.vector("medium.hull.sum_hi", h.sum_hi),
        src.vector("medium.hull.diff_lo", h.diff_lo), src.vector("medium.hull.diff_hi", h.diff_hi),
        src.vector("medium.hull.odd_lo", h.odd_lo),   src.vector("medium.hull.odd_hi", h.odd_hi),
        src.real("medium.hull.all_lo", h.all_lo),     src.real("medium.hull.all_hi", h.all_hi)};
    return v;
}

/// Every value a literal: the native binding.
template <class F>
struct literal_source {
    F real(const char*, double x) const { return F(x); }
    int_t<F> integer(const char*, int x) const { return int_t<F>(x); }
    bool_t<F> boolean(const char*, bool b) const { return bool_t<F>(b); }
    brume::vec3<F> vector(const char*, const vec3& x) const {
        return brume::vec3<F>(F(x.x), F(x.y), F(x.z));
    }
    F tan_half_angle(const char*, double degrees) const {
        return F(std::tan(degrees * (3.14159265358979323846 / 360.0)));
    }
};

/// The blackbody table of a scene's emission (see the file comment), lut_size entries over
/// [kelvin_lo, kelvin_hi]; empty without emission. Host only: the shader holds it as a
/// constant table, the native render reads it directly.
inline std::vector<glm::vec3> emission_table(const scene& s) {
    const auto* e = std::get_if<blackbody>(&s.emission);
    if (!e) return {};
    const double lo = std::min(e->kelvin_lo, e->kelvin_hi),
                 hi = std::max(e->kelvin_lo, e->kelvin_hi);
    const double top = blackbody_luminance(hi);
    const std::vector<glm::dvec3> t =
        build_blackbody_lut<double>(e->lut_size, lo, hi > lo ? hi : lo * (1.0 + 1e-9),
                                    lut_scaling::radiance, top > 0.0 ? 1.0 / top : 0.0);
    std::vector<glm::vec3> out(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) out[k] = glm::vec3(t[k]);
    return out;
}

namespace detail {

/// Distance along `view` from its origin at which a height fog's optical depth reaches `tau`,
/// the end of an unbounded fog's march (beyond it the transmittance is below e^(−tau)); for a
/// rising ray that never reaches it, the distance over which the density falls by e^(−30).
/// Inverts τ(t) = σ e^(−a)·(1 − e^(−k t))/k (rising, k = d_y/H), σ e^(−a)·(e^(k t) − 1)/k
/// (falling, k = |d_y|/H), σ e^(−a)·t (level); capped at 1e6 scene units. A march range, not
/// a radiometric value: its rounding moves where samples fall, never what a sample adds.
template <class F>
F fog_march_distance(const ray<F>& view, const exponential_fog<F>& fog, F tau) {
    F scale = max(fog.scale_height, F(1e-30));
    F a = (view.origin.y - fog.ref_height) / scale;
    F start = fog.sigma_ref * exp(min(-a, F(80)));  // σt at the origin
    F c = tau / max(start, F(1e-30));               // level-ray distance
    F dy = view.direction.y;
    F k = abs(dy) / scale;
    F ck = c * k;
    F k_safe = max(k, F(1e-30));
    F rising = select(ck < F(1), -log(F(1) - ck) / k_safe, F(30) / k_safe);
    F falling = log(F(1) + ck) / k_safe;
    F t = select(ck < F(1e-4), c, select(dy > F(0), rising, falling));
    return min(t, F(1e6));
}

/// Distance from p toward the sun to the far side of the scene's hull (v.hull); 0 where the
/// light ray misses it (no content lies ahead).
template <class F>
F hull_exit_distance(const scene_values<F>& v, const brume::vec3<F>& p) {
    box_interval<F> h = intersect_hull(ray<F>{p, v.to_light}, v.box_min, v.box_max, v.hull);
    return select(h.hit, max(h.t_exit, F(0)), F(0));
}

template <class F>
F fog_density_factor(const scene_values<F>& v, const brume::vec3<F>& p) {
    F scale = max(v.scale_height, F(1e-30));
    return exp(min(-(p.y - v.reference_height) / scale, F(80)));
}

}  // namespace detail

// ---- The scene's choices -------------------------------------------------------------------

/// The choices of a scene as values. Natively and in a specialised shader each is a literal,
/// so every branch on it is decided while tracing and the shader holds only the code of the
/// choices its scene made (brume::if_stmt traces only the taken body of a constant condition);
/// in the general shader each is a uniform and the branch is a run-time conditional. Integers
/// select: medium 0 = homogeneous, 1 = height fog, 2 = grid, 3 = noise (the index of
/// scene::medium); phase 0 = isotropic, 1 = HG, 2 = dual lobe.
template <class F>
struct scene_switches {
    int_t<F> medium, phase, octaves, lut_entries;
    int_t<F> grid_nx, grid_ny, grid_nz;  ///< a grid's dimensions (1 without one)
    bool_t<F> bounded, sun, ambient, emission, jitter;
    bool_t<F> content_span;  ///< a grid marched over its content (march.span), not its box
    F kelvin_lo, kelvin_hi;  ///< the emission table's range
};

/// The switches of `s` through `src` (as bind_values): src.integer(name, int) and
/// src.boolean(name, bool), names "switch.medium", ...
template <class F, class Source>
scene_switches<F> bind_switches(const scene& s, Source&& src) {
    const blackbody* fire = std::get_if<blackbody>(&s.emission);
    const height_fog* fog = std::get_if<height_fog>(&s.medium);
    const noise_cloud* noise = std::get_if<noise_cloud>(&s.medium);
    int phase = std::holds_alternative<isotropic>(s.phase)           ? 0
                : std::holds_alternative<henyey_greenstein>(s.phase) ? 1
                                                                     : 2;
    scene_switches<F> w{};
    w.medium = src.integer("switch.medium", int(s.medium.index()));
    w.phase = src.integer("switch.phase", phase);
    w.octaves = src.integer("switch.octaves", noise ? noise->octaves : 1);
    w.lut_entries = src.integer("switch.lut_entries", fire ? fire->lut_size : 2);
    const density_grid* grid = std::get_if<density_grid>(&s.medium);
    w.grid_nx = src.integer("switch.grid_nx", grid ? grid->dimensions[0] : 1);
    w.grid_ny = src.integer("switch.grid_ny", grid ? grid->dimensions[1] : 1);
    w.grid_nz = src.integer("switch.grid_nz", grid ? grid->dimensions[2] : 1);
    w.bounded = src.boolean("switch.bounded", !fog || fog->bounds.has_value());
    w.sun = src.boolean("switch.sun", s.light.sun_light.has_value());
    w.ambient = src.boolean("switch.ambient", s.light.ambient.has_value());
    w.emission = src.boolean("switch.emission", fire != nullptr);
    w.jitter = src.boolean("switch.jitter", std::holds_alternative<jittered>(s.march.offset));
    w.content_span =
        src.boolean("switch.content_span", grid != nullptr && s.march.span == march_span::content);
    w.kelvin_lo =
        src.real("switch.kelvin_lo", fire ? std::min(fire->kelvin_lo, fire->kelvin_hi) : 0.0);
    w.kelvin_hi =
        src.real("switch.kelvin_hi", fire ? std::max(fire->kelvin_lo, fire->kelvin_hi) : 1.0);
    return w;
}

/// How a pixel is integrated: choices of the host, never a shader's uniform. The general
/// shader is {form::marched, integrator::brume}.
struct pixel_method {
    form shape = form::closed;
    integrator with = integrator::brume;
};

/// The density factor of the medium `w.medium` at p (multiplies σa and σs): 1 in a
/// homogeneous box (the march only samples inside it), e^(−(y − h)/H) in a height fog (capped
/// at e^80), grid(p, box_min, box_max)·density_scale for a grid, and for the noise
/// max(0, fbm(frequency·p, octaves) − threshold − falloff·(|p| − radius))·density_scale.
template <class F, class Grid>
F scene_density(const scene_switches<F>& w, const scene_values<F>& v, const brume::vec3<F>& p,
                const Grid& grid) {
    using I = int_t<F>;
    return if_stmt<F>(
        w.medium == I(0), F(1), [&](F&) {},
        [&](F& rho) {
            rho = if_stmt<F>(
                w.medium == I(1), rho, [&](F& r) { r = detail::fog_density_factor(v, p); },
                [&](F& r) {
                    r = if_stmt<F>(
                        w.medium == I(2), r,
                        [&](F& q) { q = grid(p, v.box_min, v.box_max) * v.density_scale; },
                        [&](F& q) {
                            F shape = fbm_noise<F>(p * v.frequency, w.octaves) - v.threshold -
                                      v.falloff * (length(p) - v.radius);
                            q = select(shape > F(0), shape, F(0)) * v.density_scale;
                        });
                });
        });
}

/// Radiance and transmittance through pixel (x, y) of a width × height image (pixel (0, 0)
/// top-left, as brume::camera_ray) of the scene whose choices are `w` (bind_switches) and whose
/// numbers are `v` (bind_values), integrated as `method` says. `grid(p, box_min, box_max) -> F`
/// is a density grid's raw density at p (read only for medium 2); `lut(int_t<F> k) ->
/// brume::vec3<F>` is entry k of emission_table (read only with emission). The one pixel of
/// brume: the native render, the specialised shaders (literal switches) and the general shader
/// (uniform switches) all evaluate it. Returns (radiance + transmittance·background,
/// transmittance).
template <class F, class Grid, class Lut>
brume::vec4<F> render_pixel(const scene_switches<F>& w, const scene_values<F>& v, int_t<F> x,
                            int_t<F> y, int_t<F> width, int_t<F> height, const Grid& grid,
                            const Lut& lut, pixel_method method = {}) {
    using I = int_t<F>;
    using V3 = brume::vec3<F>;
    // The recipes are marched baselines: no closed form replaces any part of them.
    const bool recipe = method.with != integrator::brume;
    const bool closed = method.shape == form::closed && !recipe;

    pinhole_camera<F> cam{v.eye, v.target, v.up, v.tan_half_fov_y};
    ray<F> view = camera_ray(cam, x, y, width, height);
    exponential_fog<F> fog_k{v.sigma_a + v.sigma_s, v.reference_height, v.scale_height};

    // brume's march of a grid spans the part of the view ray where the grid has content
    // (the occupied_hull, then grid_content_interval), not its whole box: the same steps fall
    // where the density is; shadow rays end at the hull's far side (the recipes are baselines
    // and march the box).
    const bool_t<F> content_clip = recipe ? bool_t<F>(false) : w.content_span;
    // The marched interval: the box (or the hull), or [0, far] for an unbounded fog.
    const auto marched = if_stmt<F>(
        w.bounded, std::make_tuple(F(0), F(0)),
        [&](std::tuple<F, F>& ts) {
            auto span = if_stmt<F>(
                content_clip, std::make_tuple(F(0), F(0), bool_t<F>(false)),
                [&](std::tuple<F, F, bool_t<F>>& h) {
                    box_interval<F> b = intersect_hull(view, v.box_min, v.box_max, v.hull);
                    h = std::make_tuple(b.t_enter, b.t_exit, b.hit);
                },
                [&](std::tuple<F, F, bool_t<F>>& h) {
                    box_interval<F> b = intersect_box(view, v.box_min, v.box_max);
                    h = std::make_tuple(b.t_enter, b.t_exit, b.hit);
                });
            const auto& [enter, exit, hit] = span;
            // Named first: the order of a call's arguments is unspecified, the trace's is not.
            F t_enter = select(hit, max(enter, F(0)), F(0));
            F t_exit = select(hit, exit, F(0));
            ts = std::make_tuple(t_enter, t_exit);
        },
        [&](std::tuple<F, F>& ts) {
            F stop = -log(max(brume::detail::clamp_exit(v.exit_transmittance), F(2e-9)));
            std::get<1>(ts) = detail::fog_march_distance(view, fog_k, stop);
        });
    F t_min = std::get<0>(marched), t_max = std::get<1>(marched);

    F cos_theta = dot(v.to_light, view.direction);
    F phase = if_stmt<F>(w.sun, F(0), [&](F& p) {
        p = if_stmt<F>(
            w.phase == I(1), p, [&](F& q) { q = hg_phase(cos_theta, v.g); },
            [&](F& q) {
                q = if_stmt<F>(
                    w.phase == I(2), q,
                    [&](F& r) { r = dual_lobe_hg_phase(cos_theta, v.g1, v.g2, v.blend); },
                    [&](F& r) { r = isotropic_phase<F>(); });
            });
    });
    V3 irradiance = v.sun_colour * v.sun_intensity;
    V3 sun_radiance = irradiance * phase;  // per unit σs, before the shadow

    auto density = [&](const V3& p) -> F { return scene_density<F>(w, v, p, grid); };
    auto emitted = [&](F rho) -> V3 {
        return if_stmt<F>(w.emission, V3(F(0)), [&](V3& e) {
            F kelvin =
                density_to_temperature(rho, v.density_lo, v.density_hi, w.kelvin_lo, w.kelvin_hi);
            e = lut_lookup(kelvin, w.kelvin_lo, w.kelvin_hi, w.lut_entries, lut);
        });
    };
    F sigma_t = extinction(v.sigma_a, v.sigma_s);
    V3 sky = if_stmt<F>(w.ambient, V3(F(0)), [&](V3& a) { a = v.ambient; });
    const bool_t<F> is_fog = w.medium == I(1);

    // The homogeneous box's closed form.
    auto closed_box = [&](std::tuple<V3, F>& out) {
        auto& [radiance, transmittance] = out;
        F span = max(t_max - t_min, F(0));
        transmittance = transmittance_from_optical_depth(optical_depth(sigma_t, span));
        // J = ∫ e^(−σt·u) du over the span.
        F j = span * one_minus_exp_over_x(sigma_t * span);
        radiance = if_stmt<F>(w.sun, radiance, [&](V3& r) {
            F i = homogeneous_box_sun_integral(view, t_min, t_max, v.box_min, v.box_max, sigma_t,
                                               v.to_light);
            r = r + sun_radiance * (v.sigma_s * i);
        });
        radiance = if_stmt<F>(w.ambient, radiance, [&](V3& r) { r = r + sky * (v.sigma_s * j); });
        radiance = if_stmt<F>(w.emission, radiance,
                              [&](V3& r) { r = r + emitted(F(1)) * (v.sigma_a * j); });
    };
    // Every other medium (and every medium when not closed): marched.
    auto marched_medium = [&](std::tuple<V3, F>& out) {
        // A grid: within the hull, from its first cell with content to the last.
        const auto content =
            if_stmt<F>(content_clip, std::make_tuple(t_min, t_max), [&](std::tuple<F, F>& ts) {
                auto& [lo, hi] = ts;
                box_interval<F> c = grid_content_interval(view, lo, hi, v.box_min, v.box_max,
                                                          w.grid_nx, w.grid_ny, w.grid_nz, density);
                lo = c.t_enter;
                hi = c.t_exit;
            });
        const F lo = std::get<0>(content), hi = std::get<1>(content);
        march_settings<F> settings{v.steps, v.offset, v.exit_transmittance};
        settings.offset =
            if_stmt<F>(w.jitter, settings.offset, [&](F& o) { o = lattice_value<F>(x, y, I(0)); });
        auto sample_medium = [&](const V3& p) {
            F rho = density(p);
            return medium_sample<F>{brume::detail::per_density(rho, v.sigma_a),
                                    brume::detail::per_density(rho, v.sigma_s), emitted(rho)};
        };
        auto sigma_t_at = [&](const V3& q) {
            return brume::detail::per_density(density(q), sigma_t);
        };
        // Distance from p to the medium's far side toward the sun: the box's (1e30 for an
        // unbounded fog), or with content_clip the hull's (0 where the light ray misses the
        // hull: no density lies ahead).
        auto to_box_exit = [&](const V3& p) -> F {
            return if_stmt<F>(w.bounded, F(1e30), [&](F& d) {
                d = max(intersect_box(ray<F>{p, v.to_light}, v.box_min, v.box_max).t_exit, F(0));
            });
        };
        auto to_exit = [&](const V3& p) -> F {
            return if_stmt<F>(
                content_clip, F(0), [&](F& d) { d = detail::hull_exit_distance(v, p); },
                [&](F& d) { d = to_box_exit(p); });
        };
        auto graded_shadow = [&](const V3& p, F& shadow) {
            shadow = shadow_transmittance_graded(p, v.to_light, min(to_exit(p), F(1e6)),
                                                 v.shadow_steps, F(shadow_growth), sigma_t_at);
        };
        auto in_scattering = [&](const V3& p) -> V3 {
            return if_stmt<F>(w.sun, sky, [&](V3& s_total) {
                F shadow = F(1);
                if (closed) {
                    // A height fog's shadow: its closed-form optical depth along the light ray.
                    shadow = if_stmt<F>(
                        is_fog, shadow,
                        [&](F& t) {
                            t = transmittance_from_optical_depth(exponential_fog_optical_depth(
                                ray<F>{p, v.to_light}, F(0), to_exit(p), fog_k));
                        },
                        [&](F& t) { graded_shadow(p, t); });
                } else {
                    graded_shadow(p, shadow);
                }
                s_total = s_total + sun_radiance * shadow;
            });
        };
        auto integrate = [&]() -> march_result<F> {
            if (!recipe) return march(view, lo, hi, settings, sample_medium, in_scattering);
            // The recipe's source per unit extinction: ωs·(sky + sun·shadow) + ωa·Le, the
            // shadow one sample at march.shadow_distance or marched to the far side.
            auto source = [&](const V3& p, F rho) -> V3 {
                V3 s_total = if_stmt<F>(w.sun, sky, [&](V3& t) {
                    F shadow =
                        method.with == integrator::recipe
                            ? one_sample_shadow(p, v.to_light, v.shadow_distance, sigma_t_at)
                            : shadow_transmittance(p, v.to_light, min(to_box_exit(p), F(1e6)),
                                                   v.shadow_steps, sigma_t_at);
                    t = t + sun_radiance * shadow;
                });
                return brume::detail::source_per_extinction(
                    brume::detail::per_density(rho, v.sigma_a),
                    brume::detail::per_density(rho, v.sigma_s), s_total, emitted(rho));
            };
            return recipe_march(view, lo, hi, settings, sigma_t, v.density_cutoff, density, source);
        };
        march_result<F> m = integrate();
        auto& [radiance, transmittance] = out;
        radiance = m.radiance;
        transmittance = m.transmittance;
        // A height fog's transmittance to the background: its closed-form optical depth.
        if (closed)
            transmittance = if_stmt<F>(is_fog, transmittance, [&](F& t) {
                t = transmittance_from_optical_depth(exponential_fog_optical_depth(
                    view, lo, if_stmt<F>(w.bounded, F(INFINITY), [&](F& far) { far = hi; }),
                    fog_k));
            });
    };
    std::tuple<V3, F> lit(V3(F(0)), F(1));
    if (closed)
        lit = if_stmt<F>(w.medium == I(0), lit, closed_box, marched_medium);
    else
        marched_medium(lit);
    const auto& [radiance, transmittance] = lit;
    V3 colour = radiance + v.background * transmittance;
    return brume::vec4<F>(colour.x, colour.y, colour.z, transmittance);
}

/// render_pixel with the choices of `s` as literals and its integrator: the native render and
/// the specialised shaders.
template <class F, class Grid, class Lut>
brume::vec4<F> render_scene_pixel(const scene& s, const scene_values<F>& v, int_t<F> x, int_t<F> y,
                                  int_t<F> width, int_t<F> height, const Grid& grid, const Lut& lut,
                                  form f = form::closed) {
    return render_pixel<F>(bind_switches<F>(s, literal_source<F>{}), v, x, y, width, height, grid,
                           lut, pixel_method{f, s.march.integrator});
}

/// The scene's pixel natively in float: a grid read exactly (brume::sample_grid_exact, the
/// texelFetch path of the shaders), the table directly.
inline glm::vec4 render_scene_pixel_native(const scene& s, const scene_values<float>& v,
                                           const std::vector<glm::vec3>& table, int x, int y,
                                           form f = form::closed) {
    const density_grid* g = std::get_if<density_grid>(&s.medium);
    const dense_grid_view<float> view{g ? g->densities.data() : nullptr, g ? g->dimensions[0] : 1,
                                      g ? g->dimensions[1] : 1, g ? g->dimensions[2] : 1};
    auto grid = [&](const glm::vec3& p, const glm::vec3& lo, const glm::vec3& hi) {
        return sample_grid_exact<float>(view, p, lo, hi, view.nx, view.ny, view.nz);
    };
    auto lut = [&](int k) { return table[std::size_t(k)]; };
    return render_scene_pixel<float>(s, v, x, y, s.image.width, s.image.height, grid, lut, f);
}

}  // namespace brume::scenes
