// brume/scene.hpp - what a scene is: medium, phase, light, emission, march, camera, image.
//
// A plain description, free of file formats (the JSON loader is the separate module scene/,
// docs/scenes.md): values are doubles in the units of the kernels (lengths in scene units,
// coefficients in 1/scene unit, temperatures in kelvin, angles in degrees where named so),
// one-of choices are std::variant, absent parts are std::optional. validate() checks every
// value that has a domain and names the offending field by its path, the same path as in the
// JSON form (e.g. "medium.scale_height"), so a loader's error and a program's error read alike.
//
// Tweakables: scene::tweakable holds the paths of the numeric values that a generated shader
// keeps as uniforms (every other value becomes a compile-time literal). The paths a scene
// offers are tweakable_paths(scene); validate() rejects any other. A vector (a colour, a
// point) is tweaked whole, by its own path ("light.sun.colour"), not per component.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

namespace brume::scenes {

using vec3 = glm::dvec3;

/// An axis-aligned box [min, max] in scene units; min < max in every component.
struct box {
    vec3 min{-1.0, -1.0, -1.0};
    vec3 max{1.0, 1.0, 1.0};
};

// ---- Medium ---------------------------------------------------------------------------------

/// Constant coefficients inside a box, nothing outside.
struct homogeneous_box {
    double sigma_a = 0.1;  ///< absorption [1/scene unit], ≥ 0
    double sigma_s = 1.0;  ///< scattering [1/scene unit], ≥ 0
    box bounds;
};

/// Exponential height fog: σ(p) = σ_ref·exp(−(p.y − reference_height)/scale_height) for both
/// coefficients, +y up; everywhere, or only inside `bounds` when given.
struct height_fog {
    double sigma_a = 0.01;          ///< absorption at reference_height [1/scene unit], ≥ 0
    double sigma_s = 0.1;           ///< scattering at reference_height [1/scene unit], ≥ 0
    double reference_height = 0.0;  ///< [scene units], finite
    double scale_height = 1.0;      ///< e-folding height [scene units], > 0
    std::optional<box> bounds;      ///< absent: unbounded
};

/// How a GPU shader reads a density grid. exact: an R32F 3D texture read with texelFetch and
/// interpolated by brume::grid_trilinear, the native render's own arithmetic; linear_r16f and
/// linear_r8: the texture stored as half floats or 8-bit unsigned normalised values and read
/// with the hardware's trilinear filter (GLSL ES 3.00 cannot filter 32-bit float textures
/// without OES_texture_float_linear; a filter keeps only a few bits of sub-texel position),
/// cheaper and within the quantisation of the exact path. The native render is always exact.
enum class grid_filter { exact, linear_r16f, linear_r8 };

/// A voxel grid of densities (dimensionless) placed by a box, the voxel centres at the
/// cells of a dimensions[0] × dimensions[1] × dimensions[2] division of the box; the
/// coefficients at a point are density·density_scale·(sigma_a, sigma_s).
struct density_grid {
    std::array<int, 3> dimensions{1, 1, 1};  ///< nx, ny, nz, each in [1, max_grid_dimension]
    std::vector<float> densities;  ///< nx·ny·nz values, x fastest, then y, then z; ≥ 0
    box bounds;
    double density_scale = 1.0;  ///< multiplies every density, ≥ 0
    double sigma_a = 0.1;        ///< absorption per unit density [1/scene unit], ≥ 0
    double sigma_s = 1.0;        ///< scattering per unit density [1/scene unit], ≥ 0
    grid_filter filter = grid_filter::exact;  ///< how the GPU shaders sample it
};

/// Procedural value noise carved by a soft sphere (the parameters of brume::cloud_density,
/// whose defaults these are):
///   ρ(p) = max(0, fbm(frequency·p, octaves) − threshold − falloff·(|p| − radius))·density_scale
/// with fbm brume::fbm_noise, inside `bounds`; coefficients ρ·(sigma_a, sigma_s).
struct noise_cloud {
    double frequency = 2.5;      ///< lattice cells per scene unit, > 0
    int octaves = 4;             ///< fbm octaves, in [1, 8] (brume::fbm_noise's loop count)
    double threshold = 0.3;      ///< subtracted from the fbm value, finite
    double falloff = 0.9;        ///< per scene unit beyond `radius`, ≥ 0
    double radius = 0.55;        ///< radius of the sphere [scene units], ≥ 0
    double density_scale = 4.0;  ///< multiplies the carved value, ≥ 0
    double sigma_a = 0.2;        ///< absorption per unit density [1/scene unit], ≥ 0
    double sigma_s = 6.0;        ///< scattering per unit density [1/scene unit], ≥ 0
    box bounds;
};

using medium = std::variant<homogeneous_box, height_fog, density_grid, noise_cloud>;

// ---- Phase ----------------------------------------------------------------------------------

struct isotropic {};

/// Henyey–Greenstein, g ∈ (−1, 1); g > 0 scatters forward (brume/phase.hpp).
struct henyey_greenstein {
    double g = 0.0;
};

/// p = (1 − blend)·HG(g1) + blend·HG(g2), blend ∈ [0, 1].
struct dual_lobe {
    double g1 = 0.8;
    double g2 = -0.3;
    double blend = 0.2;
};

using phase = std::variant<isotropic, henyey_greenstein, dual_lobe>;

// ---- Light ----------------------------------------------------------------------------------

/// A directional light: irradiance colour·intensity [radiance unit × sr] arriving along
/// −direction, with shadow_steps samples of the shadow ray.
struct sun {
    vec3 direction{0.0, 1.0, 0.0};  ///< toward the light, unit length (within 1e-4)
    vec3 colour{1.0, 1.0, 1.0};     ///< linear RGB, each ≥ 0
    double intensity = 1.0;         ///< ≥ 0
    int shadow_steps = 8;           ///< in [1, max_shadow_steps]
};

struct lighting {
    std::optional<sun> sun_light;  ///< absent: no sun, no shadow march
    std::optional<vec3> ambient;   ///< uniform sky radiance, linear RGB ≥ 0; absent: none
};

// ---- Emission -------------------------------------------------------------------------------

struct no_emission {};

/// Blackbody emission: density → temperature by brume::density_to_temperature (linear,
/// clamped), temperature → colour through a table of lut_size entries. The density is the
/// factor of the medium's coefficients at the point: ρ·density_scale for a grid, ρ for the
/// noise, exp(−(y − reference_height)/scale_height) for a fog, 1 inside a homogeneous box.
struct blackbody {
    double density_lo = 0.0;    ///< density mapped to kelvin_lo, finite
    double density_hi = 1.0;    ///< density mapped to kelvin_hi, finite
    double kelvin_lo = 800.0;   ///< [K], > 0
    double kelvin_hi = 2000.0;  ///< [K], > 0
    int lut_size = 256;         ///< table entries, in [2, 4096]
};

using emission = std::variant<no_emission, blackbody>;

// ---- March, camera, image -------------------------------------------------------------------

/// The start offset drawn per pixel (a hash of the pixel), instead of a fixed value.
struct jittered {};

/// How the view ray's light is summed (brume/march.hpp, brume/recipe.hpp):
///   brume                  brume::march, shadow rays marched to the medium's far side
///   recipe                 the common shader recipe as a baseline (brume::recipe_march):
///                          per-step exp products, a density cut-off, a one-sample shadow at
///                          march.shadow_distance toward the light
///   recipe_marched_shadow  the same recipe with the shadow marched to the far side
enum class integrator { brume, recipe, recipe_marched_shadow };

/// Where brume's integrator marches a density grid (the recipes and other media always march
/// their box or range):
///   content  over the part of each view ray with content (the grid's occupied hull, then its
///            cells with content: brume::scenes::occupied_hull, brume::grid_content_interval),
///            shadow rays to the hull's far side; the same images in the limit, more accurate
///            per step
///   box      over the whole box (the report's reference, which this checks)
enum class march_span { content, box };

inline const char* integrator_name(integrator i) {
    switch (i) {
        case integrator::recipe: return "recipe";
        case integrator::recipe_marched_shadow: return "recipe_marched_shadow";
        default: return "brume";
    }
}

struct marching {
    int steps = 64;                               ///< primary steps, in [1, max_steps]
    double exit_transmittance = 0.01;             ///< stop below this transmittance, in [0, 1]
    std::variant<double, jittered> offset = 0.5;  ///< sample position within a step, [0, 1]
    scenes::integrator integrator = scenes::integrator::brume;
    scenes::march_span span = scenes::march_span::content;  ///< brume's march of a grid
    double density_cutoff = 0.001;   ///< recipes: samples of lower density are skipped, >= 0
    double shadow_distance = 0.3;    ///< recipe: the one shadow sample's distance, > 0 [scene units]
};

/// A pinhole camera; fov_y is the full vertical field of view.
struct camera {
    vec3 eye{0.0, 0.0, 3.0};
    vec3 target{0.0, 0.0, 0.0};
    vec3 up{0.0, 1.0, 0.0};  ///< non-zero, not parallel to target − eye
    double fov_y = 45.0;     ///< [degrees], in (0, 180)
};

struct image_size {
    int width = 96;   ///< [pixels], in [1, max_image_size]
    int height = 64;  ///< [pixels], in [1, max_image_size]
};

inline constexpr int max_steps = 16384;
inline constexpr int max_shadow_steps = 1024;
inline constexpr int max_image_size = 8192;
inline constexpr int max_grid_dimension = 4096;
inline constexpr std::int64_t max_grid_voxels = std::int64_t(1) << 28;  ///< 1 GiB of floats
inline constexpr int max_octaves = 8;
inline constexpr int min_lut_size = 2;
inline constexpr int max_lut_size = 4096;
/// How far a direction's length may be from 1.
inline constexpr double unit_tolerance = 1e-4;
/// Scene values are validated in double and rendered in float (largest 3.4e38), so each is
/// bounded where what the renderer computes from it stays finite, and refused beyond that by
/// its key: positions and heights so that a distance, its square (3e18) and σt·distance stay
/// within float; absorption and scattering coefficients so that σt·distance ≤ 2e25·3.5e9
/// does, as the closed forms need (an overflowing σt·d made a lit face black); every other
/// real value (colours, intensities, scales, frequencies, temperatures) within 1e30, so that
/// the sum of a few products of them does.
inline constexpr double max_coordinate = 1e9;
inline constexpr double max_coefficient = 1e25;
inline constexpr double max_value = 1e30;

struct scene {
    scenes::medium medium = homogeneous_box{};
    scenes::phase phase = isotropic{};
    lighting light;
    scenes::emission emission = no_emission{};
    marching march;
    scenes::camera camera;
    image_size image;
    vec3 background{0.0, 0.0, 0.0};   ///< radiance behind the medium, linear RGB ≥ 0
    std::set<std::string> tweakable;  ///< paths of values kept as shader uniforms
};

/// tan(fov_y / 2), the form brume::pinhole_camera takes.
inline double tan_half_fov_y(const camera& c) {
    return std::tan(c.fov_y * (3.14159265358979323846 / 360.0));
}

/// Irradiance of the sun, colour·intensity, the form brume::directional_light takes.
inline vec3 irradiance(const sun& s) { return s.colour * s.intensity; }

// ---- Errors and validation ------------------------------------------------------------------

/// A value outside its domain: path() is the field ("march.steps"), what() reads
/// "<path>: <problem>".
class scene_error : public std::invalid_argument {
public:
    scene_error(std::string path, const std::string& problem)
        : std::invalid_argument(path + ": " + problem), path_(std::move(path)) {}
    const std::string& path() const noexcept { return path_; }

private:
    std::string path_;
};

/// Shortest round-trip text of a double in %g style ("-1", "0.42", "0.0001", "1e+20", "nan").
inline std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
    return std::string(buf, r.ptr);
}

inline std::string format_vector(const vec3& v) {
    return "(" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + ")";
}

namespace detail {

/// A finite value beyond the bound `hi` that keeps its float rendering finite.
inline void require_within(const std::string& path, double v, double hi) {
    if (std::abs(v) > hi)
        throw scene_error(path, "must be at most " + format_number(hi) +
                                    " in magnitude (scene values are rendered in float, whose "
                                    "largest is 3.4e+38), got " + format_number(v));
}

inline void require_finite(const std::string& path, double v, double hi = max_value) {
    if (!std::isfinite(v)) throw scene_error(path, "must be a finite number, got " + format_number(v));
    require_within(path, v, hi);
}

inline void require_at_least(const std::string& path, double v, double lo, double hi = max_value) {
    if (!std::isfinite(v) || v < lo)
        throw scene_error(
            path, "must be finite and >= " + format_number(lo) + ", got " + format_number(v));
    require_within(path, v, hi);
}

inline void require_above(const std::string& path, double v, double lo, double hi = max_value) {
    if (!std::isfinite(v) || !(v > lo))
        throw scene_error(
            path, "must be finite and > " + format_number(lo) + ", got " + format_number(v));
    require_within(path, v, hi);
}

inline void require_closed(const std::string& path, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
        throw scene_error(path, "must be in [" + format_number(lo) + ", " + format_number(hi) +
                                    "], got " + format_number(v));
}

inline void require_open(const std::string& path, double v, double lo, double hi) {
    if (!(v > lo && v < hi))
        throw scene_error(path, "must be in (" + format_number(lo) + ", " + format_number(hi) +
                                    "), got " + format_number(v));
}

inline void require_int(const std::string& path, long long v, long long lo, long long hi) {
    if (v < lo || v > hi)
        throw scene_error(path, "must be an integer in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "], got " + std::to_string(v));
}

inline void require_finite_vector(const std::string& path, const vec3& v, double hi = max_value) {
    for (int i = 0; i < 3; ++i) require_finite(path + "[" + std::to_string(i) + "]", v[i], hi);
}

inline void require_colour(const std::string& path, const vec3& v) {
    for (int i = 0; i < 3; ++i) require_at_least(path + "[" + std::to_string(i) + "]", v[i], 0.0);
}

inline void require_box(const std::string& path, const box& b) {
    require_finite_vector(path + ".min", b.min, max_coordinate);
    require_finite_vector(path + ".max", b.max, max_coordinate);
    for (int i = 0; i < 3; ++i)
        if (!(b.min[i] < b.max[i]))
            throw scene_error(path, "min must be below max in every component, got min " +
                                        format_vector(b.min) + " and max " + format_vector(b.max));
}

inline void require_coefficients(const std::string& prefix, double sigma_a, double sigma_s) {
    require_at_least(prefix + "sigma_a", sigma_a, 0.0, max_coefficient);
    require_at_least(prefix + "sigma_s", sigma_s, 0.0, max_coefficient);
}

inline void validate_medium(const medium& m) {
    if (const auto* h = std::get_if<homogeneous_box>(&m)) {
        require_coefficients("medium.", h->sigma_a, h->sigma_s);
        require_box("medium.box", h->bounds);
    } else if (const auto* f = std::get_if<height_fog>(&m)) {
        require_coefficients("medium.", f->sigma_a, f->sigma_s);
        require_finite("medium.reference_height", f->reference_height, max_coordinate);
        require_above("medium.scale_height", f->scale_height, 0.0, max_coordinate);
        if (f->bounds) require_box("medium.box", *f->bounds);
    } else if (const auto* g = std::get_if<density_grid>(&m)) {
        std::int64_t voxels = 1;
        for (int i = 0; i < 3; ++i) {
            require_int("medium.dimensions[" + std::to_string(i) + "]",
                        g->dimensions[std::size_t(i)], 1, max_grid_dimension);
            voxels *= g->dimensions[std::size_t(i)];
        }
        if (voxels > max_grid_voxels)
            throw scene_error("medium.dimensions", "at most " + std::to_string(max_grid_voxels) +
                                                       " voxels, got " + std::to_string(voxels));
        if (std::int64_t(g->densities.size()) != voxels)
            throw scene_error("medium.data", "must hold nx*ny*nz = " + std::to_string(voxels) +
                                                 " densities, got " +
                                                 std::to_string(g->densities.size()));
        for (std::size_t k = 0; k < g->densities.size(); ++k) {
            const float d = g->densities[k];
            if (!std::isfinite(d) || d < 0.0f) {
                const std::size_t nx = std::size_t(g->dimensions[0]),
                                  ny = std::size_t(g->dimensions[1]);
                throw scene_error("medium.data[" + std::to_string(k) + "]",
                                  "densities must be finite and >= 0, got " +
                                      format_number(double(d)) + " at voxel (" +
                                      std::to_string(k % nx) + ", " + std::to_string(k / nx % ny) +
                                      ", " + std::to_string(k / (nx * ny)) + ")");
            }
        }
        require_box("medium.box", g->bounds);
        require_at_least("medium.density_scale", g->density_scale, 0.0);
        require_coefficients("medium.", g->sigma_a, g->sigma_s);
    } else if (const auto* n = std::get_if<noise_cloud>(&m)) {
        require_above("medium.frequency", n->frequency, 0.0);
        require_int("medium.octaves", n->octaves, 1, max_octaves);
        require_finite("medium.threshold", n->threshold);
        require_at_least("medium.falloff", n->falloff, 0.0);
        require_at_least("medium.radius", n->radius, 0.0);
        require_at_least("medium.density_scale", n->density_scale, 0.0);
        require_coefficients("medium.", n->sigma_a, n->sigma_s);
        require_box("medium.box", n->bounds);
    }
}

inline void validate_phase(const phase& p) {
    if (const auto* hg = std::get_if<henyey_greenstein>(&p)) {
        require_open("phase.g", hg->g, -1.0, 1.0);
    } else if (const auto* d = std::get_if<dual_lobe>(&p)) {
        require_open("phase.g1", d->g1, -1.0, 1.0);
        require_open("phase.g2", d->g2, -1.0, 1.0);
        require_closed("phase.blend", d->blend, 0.0, 1.0);
    }
}

inline void validate_light(const lighting& l) {
    if (l.sun_light) {
        const sun& s = *l.sun_light;
        require_finite_vector("light.sun.direction", s.direction);
        const double len = glm::length(s.direction);
        if (!(std::abs(len - 1.0) <= unit_tolerance)) {
            std::string hint =
                len > 0.0 ? "; normalised it is " + format_vector(s.direction / len) : "";
            throw scene_error("light.sun.direction",
                              "must have unit length (within " + format_number(unit_tolerance) +
                                  "), got length " + format_number(len) + hint);
        }
        require_colour("light.sun.colour", s.colour);
        require_at_least("light.sun.intensity", s.intensity, 0.0);
        require_int("light.sun.shadow_steps", s.shadow_steps, 1, max_shadow_steps);
    }
    if (l.ambient) require_colour("light.ambient", *l.ambient);
}

inline void validate_emission(const emission& e) {
    if (const auto* b = std::get_if<blackbody>(&e)) {
        require_finite("emission.density_lo", b->density_lo);
        require_finite("emission.density_hi", b->density_hi);
        require_above("emission.kelvin_lo", b->kelvin_lo, 0.0);
        require_above("emission.kelvin_hi", b->kelvin_hi, 0.0);
        require_int("emission.lut_size", b->lut_size, min_lut_size, max_lut_size);
    }
}

inline void validate_camera(const camera& c) {
    require_finite_vector("camera.eye", c.eye, max_coordinate);
    require_finite_vector("camera.target", c.target, max_coordinate);
    require_finite_vector("camera.up", c.up);
    const vec3 forward = c.target - c.eye;
    if (!(glm::length(forward) > 0.0))
        throw scene_error("camera.target",
                          "must differ from camera.eye, both are " + format_vector(c.eye));
    if (!(glm::length(c.up) > 0.0)) throw scene_error("camera.up", "must be non-zero");
    const double sine = glm::length(glm::cross(glm::normalize(forward), glm::normalize(c.up)));
    if (!(sine > 1e-6))
        throw scene_error("camera.up", "must not be parallel to target - eye " +
                                           format_vector(forward) + ", got " + format_vector(c.up));
    require_open("camera.fov_y", c.fov_y, 0.0, 180.0);
}

}  // namespace detail

/// The paths of the numeric values of `s` that may be marked tweakable, sorted. Scalars and
/// vectors that a shader can take as a uniform; not the values that fix a loop bound or a
/// resource's size or contents (medium.octaves, medium.dimensions and the grid's data,
/// emission.lut_size, emission.kelvin_lo and kelvin_hi, image.width, image.height), nor the
/// choices (the "type" keys). Only the chosen variant's
/// values exist: "medium.scale_height" is offered by a height fog alone.
inline std::set<std::string> tweakable_paths(const scene& s) {
    std::set<std::string> p;
    auto add_box = [&p](const std::string& prefix) {
        p.insert(prefix + ".min");
        p.insert(prefix + ".max");
    };
    p.insert("medium.sigma_a");
    p.insert("medium.sigma_s");
    if (std::holds_alternative<homogeneous_box>(s.medium)) {
        add_box("medium.box");
    } else if (const auto* f = std::get_if<height_fog>(&s.medium)) {
        p.insert("medium.reference_height");
        p.insert("medium.scale_height");
        if (f->bounds) add_box("medium.box");
    } else if (std::holds_alternative<density_grid>(s.medium)) {
        p.insert("medium.density_scale");
        add_box("medium.box");
    } else {
        for (const char* k : {"frequency", "threshold", "falloff", "radius", "density_scale"})
            p.insert(std::string("medium.") + k);
        add_box("medium.box");
    }
    if (std::holds_alternative<henyey_greenstein>(s.phase)) {
        p.insert("phase.g");
    } else if (std::holds_alternative<dual_lobe>(s.phase)) {
        p.insert("phase.g1");
        p.insert("phase.g2");
        p.insert("phase.blend");
    }
    if (s.light.sun_light)
        for (const char* k : {"direction", "colour", "intensity", "shadow_steps"})
            p.insert(std::string("light.sun.") + k);
    if (s.light.ambient) p.insert("light.ambient");
    // kelvin_lo and kelvin_hi fix the emission table's contents (a constant of the shader).
    if (std::holds_alternative<blackbody>(s.emission))
        for (const char* k : {"density_lo", "density_hi"}) p.insert(std::string("emission.") + k);
    p.insert("march.steps");
    p.insert("march.exit_transmittance");
    if (std::holds_alternative<double>(s.march.offset)) p.insert("march.offset");
    for (const char* k : {"eye", "target", "up", "fov_y"}) p.insert(std::string("camera.") + k);
    p.insert("background");
    return p;
}

/// Throws scene_error naming the first value of `s` outside its domain (the order of the
/// fields above), or a tweakable path that `s` does not offer.
inline void validate(const scene& s) {
    detail::validate_medium(s.medium);
    detail::validate_phase(s.phase);
    detail::validate_light(s.light);
    detail::validate_emission(s.emission);
    detail::require_int("march.steps", s.march.steps, 1, max_steps);
    detail::require_closed("march.exit_transmittance", s.march.exit_transmittance, 0.0, 1.0);
    if (const double* offset = std::get_if<double>(&s.march.offset))
        detail::require_closed("march.offset", *offset, 0.0, 1.0);
    detail::require_at_least("march.density_cutoff", s.march.density_cutoff, 0.0);
    detail::require_above("march.shadow_distance", s.march.shadow_distance, 0.0);
    detail::validate_camera(s.camera);
    detail::require_int("image.width", s.image.width, 1, max_image_size);
    detail::require_int("image.height", s.image.height, 1, max_image_size);
    detail::require_colour("background", s.background);
    if (s.tweakable.empty()) return;
    const std::set<std::string> valid = tweakable_paths(s);
    for (const std::string& t : s.tweakable)
        if (valid.count(t) == 0) {
            std::string list;
            for (const std::string& v : valid) list += (list.empty() ? "" : ", ") + v;
            throw scene_error(
                "tweakable",
                "\"" + t + "\" is not a tweakable value of this scene; " + "it offers: " + list);
        }
}

}  // namespace brume::scenes

namespace brume {
using scenes::scene;
}  // namespace brume
