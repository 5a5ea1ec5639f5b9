// brume/scene.hpp - what a scene is: medium, phase, light, emission, march, camera, image.
//
// A plain description, free of file formats (the JSON loader is the separate module scene/,
// docs/scenes.md): values are doubles in the units of the kernels (lengths in scene units,
// coefficients in 1/scene unit, temperatures in kelvin, angles in degrees where named so),
// one-of choices are std::variant, absent parts are std::optional. Each value's domain, unit,
// doc line and JSON path are in brume/scene_schema.hpp (included at the end), whose validate()
// names the offending field by its path (e.g. "medium.scale_height"), so a loader's error and a
// program's error read alike.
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
    bool operator==(const box&) const = default;
};

// ---- Medium ---------------------------------------------------------------------------------

/// Constant coefficients inside a box, nothing outside.
struct homogeneous_box {
    double sigma_a = 0.1;  ///< absorption [1/scene unit], ≥ 0
    double sigma_s = 1.0;  ///< scattering [1/scene unit], ≥ 0
    box bounds;
    bool operator==(const homogeneous_box&) const = default;
};

/// Exponential height fog: σ(p) = σ_ref·exp(−(p.y − reference_height)/scale_height) for both
/// coefficients, +y up; everywhere, or only inside `bounds` when given.
struct height_fog {
    double sigma_a = 0.01;          ///< absorption at reference_height [1/scene unit], ≥ 0
    double sigma_s = 0.1;           ///< scattering at reference_height [1/scene unit], ≥ 0
    double reference_height = 0.0;  ///< [scene units], finite
    double scale_height = 1.0;      ///< e-folding height [scene units], > 0
    std::optional<box> bounds;      ///< absent: unbounded
    bool operator==(const height_fog&) const = default;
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
    double density_scale = 1.0;               ///< multiplies every density, ≥ 0
    double sigma_a = 0.1;                     ///< absorption per unit density [1/scene unit], ≥ 0
    double sigma_s = 1.0;                     ///< scattering per unit density [1/scene unit], ≥ 0
    grid_filter filter = grid_filter::exact;  ///< how the GPU shaders sample it
    bool operator==(const density_grid&) const = default;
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
    bool operator==(const noise_cloud&) const = default;
};

using medium = std::variant<homogeneous_box, height_fog, density_grid, noise_cloud>;

// ---- Phase ----------------------------------------------------------------------------------

struct isotropic {
    bool operator==(const isotropic&) const = default;
};

/// Henyey–Greenstein, g ∈ (−1, 1); g > 0 scatters forward (brume/phase.hpp).
struct henyey_greenstein {
    double g = 0.0;
    bool operator==(const henyey_greenstein&) const = default;
};

/// p = (1 − blend)·HG(g1) + blend·HG(g2), blend ∈ [0, 1].
struct dual_lobe {
    double g1 = 0.8;
    double g2 = -0.3;
    double blend = 0.2;
    bool operator==(const dual_lobe&) const = default;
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
    bool operator==(const sun&) const = default;
};

struct lighting {
    std::optional<sun> sun_light;  ///< absent: no sun, no shadow march
    std::optional<vec3> ambient;   ///< uniform sky radiance, linear RGB ≥ 0; absent: none
    bool operator==(const lighting&) const = default;
};

// ---- Emission -------------------------------------------------------------------------------

struct no_emission {
    bool operator==(const no_emission&) const = default;
};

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
    bool operator==(const blackbody&) const = default;
};

using emission = std::variant<no_emission, blackbody>;

// ---- March, camera, image -------------------------------------------------------------------

/// The start offset drawn per pixel (a hash of the pixel), instead of a fixed value.
struct jittered {
    bool operator==(const jittered&) const = default;
};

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
        case integrator::recipe:
            return "recipe";
        case integrator::recipe_marched_shadow:
            return "recipe_marched_shadow";
        default:
            return "brume";
    }
}

struct marching {
    int steps = 64;                               ///< primary steps, in [1, max_steps]
    double exit_transmittance = 0.01;             ///< stop below this transmittance, in [0, 1]
    std::variant<double, jittered> offset = 0.5;  ///< sample position within a step, [0, 1]
    scenes::integrator integrator = scenes::integrator::brume;
    scenes::march_span span = scenes::march_span::content;  ///< brume's march of a grid
    double density_cutoff = 0.001;  ///< recipes: samples of lower density are skipped, >= 0
    double shadow_distance = 0.3;   ///< recipe: the one shadow sample's distance, > 0 [scene units]
    bool operator==(const marching&) const = default;
};

/// A pinhole camera; fov_y is the full vertical field of view.
struct camera {
    vec3 eye{0.0, 0.0, 3.0};
    vec3 target{0.0, 0.0, 0.0};
    vec3 up{0.0, 1.0, 0.0};  ///< non-zero, not parallel to target − eye
    double fov_y = 45.0;     ///< [degrees], in (0, 180)
    bool operator==(const camera&) const = default;
};

struct image_size {
    int width = 96;   ///< [pixels], in [1, max_image_size]
    int height = 64;  ///< [pixels], in [1, max_image_size]
    bool operator==(const image_size&) const = default;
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
    bool operator==(const scene&) const = default;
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
                                    "largest is 3.4e+38), got " +
                                    format_number(v));
}

inline void require_finite(const std::string& path, double v, double hi = max_value) {
    if (!std::isfinite(v))
        throw scene_error(path, "must be a finite number, got " + format_number(v));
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

}  // namespace detail

}  // namespace brume::scenes

namespace brume {
using scenes::scene;
}  // namespace brume

// Every key described once, and validate() and tweakable_paths() driven by that table.
#include <brume/scene_schema.hpp>
