// brume/render/report.hpp - error against run time for the settings of a scene (`brume report`,
// docs/report.md).
//
// A sweep renders the scene once per setting (integrator, primary steps, shadow steps, fixed or
// jittered offset, early-exit threshold, emission table size), every setting a marched render
// of the scene's own pixel template, natively and on the GPU paths, plus, for a scene with a
// closed form, the shader a user ships (`brume glsl`, marked "closed form"), and measures each
// against a reference:
//   - the closed form where the scene has one (homogeneous box; a height fog's transmittance),
//   - otherwise brume's march in double with the steps and shadow steps doubled until two
//     successive renders differ by less than a tolerance (relative RMSE), the remaining error
//     estimated from the observed order (Richardson), and cached by the scene's content.
// Errors are over every pixel and channel of the radiance the medium adds (the image less
// T·background): RMSE relative to the reference's mean radiance, max absolute, PSNR; and the
// transmittance RMSE.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brume/scene.hpp>

#include "image.hpp"

namespace brume::report {

/// A request that cannot be met (bad ranges, a budget no setting meets, ...): the CLI prints
/// what() and exits 2.
class report_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class backend { native, vulkan, gles };
const char* backend_name(backend b);
inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

/// One point of the sweep.
struct setting {
    scenes::integrator method = scenes::integrator::brume;
    int steps = 64;
    int shadow_steps = 8;  ///< unused by the one-sample recipe (reported as 1)
    bool jitter = false;
    double exit_transmittance = 0.01;
    int lut_size = 0;  ///< 0: the scene has no emission
    /// The shader a user ships for the scene (`brume glsl`): brume's integrator with the
    /// scene's closed forms (scenes::form::closed; the homogeneous box's image has no march at
    /// all, a height fog's transmittance and sun shadow are exact). false: every setting of
    /// the sweep is a marched render (scenes::form::marched).
    bool closed_form = false;
    bool operator==(const setting&) const = default;
};

/// Whether the scene's shipped shader uses a closed form (a homogeneous box or a height fog):
/// then settings_of adds its closed-form row.
bool has_closed_form(const scenes::scene& s);

/// `base` with the setting applied (march, shadow steps, emission table); the offset of a fixed
/// setting is base's fixed offset, else 0.5.
scenes::scene apply(const scenes::scene& base, const setting& s);
/// "brume N=64 S=8 fixed exit=0.01" (and "lut=256" with emission); "brume closed form ..."
/// for the closed-form row.
std::string label(const setting& s);
/// The paths of the scene keys a setting sets (march.*, light.sun.shadow_steps,
/// emission.lut_size): with apply(base, s), what a scene file needs to select it
/// (scene_io::write_scene_keys writes them).
std::vector<std::string> setting_keys(const setting& s);

/// What is swept. Steps and shadow steps are crossed with the integrators and offsets; the exit
/// thresholds and table sizes are swept one at a time at base_steps / base_shadow_steps.
struct sweep {
    std::vector<scenes::integrator> integrators{scenes::integrator::recipe,
                                                scenes::integrator::recipe_marched_shadow,
                                                scenes::integrator::brume};
    std::vector<int> steps{8, 16, 32, 64, 128, 256, 512};
    std::vector<int> shadow_steps{1, 2, 4, 8, 16, 32};
    std::vector<bool> jitter{false, true};
    std::vector<double> exit_transmittance{0.0, 0.001, 0.05};  ///< besides the scene's own
    std::vector<int> lut_sizes{16, 64, 256, 1024};             ///< emission scenes only
};
/// Inclusive powers of two from lo to hi ("8..512"), or a comma list ("8,24,96"); throws
/// report_error naming `what` for an empty or inverted range or a value outside [min, max].
std::vector<int> parse_int_range(const std::string& text, const std::string& what, int min,
                                 int max);
/// The settings of a sweep for `base`, in a fixed order, without duplicates; last, where the
/// scene has a closed form and brume's integrator is swept, the shipped shader's row (the
/// scene's own steps, shadow steps, offset and exit, closed_form set).
std::vector<setting> settings_of(const sweep& w, const scenes::scene& base);

struct errors {
    double relative_rmse = 0.0;       ///< RMSE / mean reference radiance (every channel)
    double max_abs = 0.0;             ///< largest |got − ref| of any channel
    double transmittance_rmse = 0.0;  ///< RMSE of the transmittance (alpha) channel
    double psnr_db = 0.0;             ///< 20·log10(peak reference value / RMSE); inf when equal
};
/// Errors of `got` against `ref` (same size, else report_error), of the radiance the medium
/// sends toward the eye: each image's colour less its transmittance times `background`.
errors compare(const render::image& got, const render::image& ref,
               const glm::dvec3& background = glm::dvec3(0.0));

struct reference_options {
    double tolerance = 1e-3;  ///< relative RMSE between successive doublings that stops them
    int start_steps = 64, start_shadow_steps = 8;
    int max_steps = 4096;   ///< stop doubling here (not converged: said so)
    std::string cache_dir;  ///< empty: no cache
    unsigned threads = 0;
    std::function<void(const std::string&)> log;  ///< progress lines (stderr)
};
struct reference {
    render::image img;
    std::string kind;  ///< "closed form", "converged march (transmittance closed form)", ...
    int steps = 0, shadow_steps = 0;
    double last_change = 0.0;  ///< relative RMSE of the last doubling
    double order = 0.0;        ///< observed convergence order (0 when not measured)
    double richardson = 0.0;   ///< estimated remaining relative RMSE of the reference
    bool converged = true;
    bool cached = false;
    std::string cache_key;
};
/// The scene's reference at its image size; the march and shadow-step values of `s` are not used.
reference make_reference(const scenes::scene& s, const reference_options& o);
/// The content key of the reference (hex FNV-1a 64 of everything that determines it).
std::string reference_key(const scenes::scene& s, const reference_options& o);

struct row {
    setting s;
    errors e;                        ///< the ranked backend's (result::ranked): the front's
    errors per[3];                   ///< per backend, each from its own image
    double estimate = not_measured;  ///< a-priori relative RMSE (estimator), NaN if none
    double ms[3] = {not_measured, not_measured, not_measured};  ///< per backend, median
    /// Per backend, how its times were taken: "wall", "timestamp" (Vulkan timestamp queries
    /// around the dispatch) or "timer_query" (GLES GL_TIME_ELAPSED_EXT), or a wall-time fallback
    /// naming a refused device time ("wall (timer_query implausible: above the wall time)",
    /// brume/gpu/device_time.hpp); "wall+timer_query"
    /// when the repeats differed (a disjoint event); "" when not measured.
    std::string timing[3];
    bool pareto = false;  ///< on the front of the backend the report ranks by
};

struct options {
    std::vector<backend> backends{backend::native};
    int repeats = 3;  ///< timed repeats after one warm-up (the warm-up's image is measured)
    unsigned threads = 0;
    bool estimate_only = false;
    reference_options ref;
    /// false: time the GPU paths by wall clock even where the device has timestamp or timer
    /// queries (as on a device without them).
    bool gpu_queries = true;
    std::function<void(const std::string&)> progress;  ///< one line per setting
    /// Called with each backend's measured image (the warm-up's) before it is compared.
    std::function<void(backend, render::image&)> on_image;
};

struct result {
    std::string scene_name;
    int width = 0, height = 0;
    reference ref;
    std::vector<row> rows;
    std::vector<backend> backends;          ///< those that ran
    std::vector<std::string> skipped;       ///< "vulkan: <why>" for a backend that could not run
    backend ranked = backend::native;       ///< the Pareto front's and the selections' time
    backend errors_from = backend::native;  ///< whose errors row::e holds (= ranked)
    std::string timing_method;
    /// Per backend, the timing method of its rows (row::timing) when they all agree, else
    /// the methods seen joined by "+"; "" for a backend that did not run.
    std::string timing[3];
    double estimate_factor_median = not_measured, estimate_factor_max = not_measured;
};

/// Runs the sweep. Throws report_error for requests that cannot be met.
result run(const scenes::scene& s, const std::vector<setting>& settings, const options& o);

/// Marks the Pareto front of r.rows by r.ranked's time and relative RMSE.
void mark_pareto(result& r);
/// The most accurate setting within budget_ms on r.ranked; report_error naming the fastest
/// setting and its time when none fits.
const row& within_budget(const result& r, double budget_ms);
/// The fastest setting with relative RMSE ≤ target; report_error naming the most accurate one.
const row& reaching(const result& r, double target);

/// The most accurate row of integrator m within t ms on r.ranked; nullptr when none fits.
const row* best_within(const result& r, scenes::integrator m, double t);
/// The fastest row of integrator m reaching relative RMSE e on r.ranked; nullptr when none does.
const row* fastest_reaching(const result& r, scenes::integrator m, double e);

/// The comparison the README shows, per scene: at t64, the time of the one-sample recipe at 64
/// fixed-offset steps (the recipe's common setting; the sweep's nearest step count when 64 is not
/// in it), each integrator's best relative RMSE and transmittance RMSE within t64; the recipe's
/// error over brume's at every measured time from t64 up (its smallest value); and the time
/// each integrator needs to reach 1 % relative RMSE.
struct head_to_head {
    std::string scene;
    double t64 = not_measured;
    double rel[3] = {not_measured, not_measured, not_measured};  ///< recipe, +marched shadow, brume
    double t_rmse[3] = {not_measured, not_measured, not_measured};
    double worst_ratio = not_measured;  ///< min over t ≥ t64 of recipe(t) / brume(t)
    double worst_ratio_at = not_measured;
    double to_1pc[3] = {not_measured, not_measured, not_measured};  ///< ms; NaN: never reached
    /// Whether brume's best within t64 / its fastest to 1 % is the shipped closed-form shader.
    bool brume_closed_form_at_t64 = false, brume_closed_form_to_1pc = false;
};
head_to_head compare_integrators(const result& r);
/// Markdown: a table of compare_integrators over `results`, with the method in a line above it.
std::string markdown_summary(const std::vector<result>& results);

std::string table(const result& r);
std::string csv(const result& r);
std::string svg(const result& r);

/// The a-priori error of a setting before its render: the setting's own pixel template in
/// double on a sparse lattice of probe pixels (one in 16 of the image, at least 8x8 of them), against
/// brume's march of the same pixels at 2048 steps and 256 shadow steps (the closed form for a
/// homogeneous box). A preview at about 1/16 of a render's cost, not a model of the scene:
/// it misses what lies between the probes and the float rounding of the real render.
class estimator {
public:
    explicit estimator(const scenes::scene& s, unsigned threads = 0);
    /// Relative RMSE over the probes, as errors::relative_rmse.
    double operator()(const setting& k) const;
    std::size_t probes() const { return pixels_.size(); }

private:
    scenes::scene scene_;
    unsigned threads_;
    std::vector<std::pair<int, int>> pixels_;
    std::vector<double> reference_;  ///< r, g, b per probe
};

}  // namespace brume::report
