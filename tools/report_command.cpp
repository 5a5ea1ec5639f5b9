// report_command.cpp - `brume report SCENE.json ...`: the scene report (brume/render/report.hpp),
// and `brume report --kernels` (kernel_report.hpp) when built.
//
// Everything that can be checked is checked before the sweep (backends, ranges, that --csv and
// --svg can be written); a selection that no setting satisfies fails after it with the
// closest setting named. Either way the exit status is 2 and no output file is written: the
// CSV and SVG are written whole (brume::io::write_file) only once every scene succeeded.
#include "report_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <brume/io/file.hpp>
#include <brume/render/report.hpp>
#include <brume/scene_io/load.hpp>
#include <brume/scene_io/write.hpp>

#include "cli.hpp"
#include "kernel_report.hpp"

namespace brume::tools {

namespace {

namespace rp = brume::report;
namespace sc = brume::scenes;

struct report_args {
    std::vector<std::string> scenes;
    std::vector<std::string> backends{"native"};
    std::string csv, svg, svg_dir, markdown;
    std::string budget_ms, target_error;
    bool estimate_only = false;
    bool any_grid_path = false;
    bool kernels = false, quick = false;
    bool backend_given = false;
    std::vector<std::string> kernel_names;
    std::string steps = "8..512", shadow_steps = "1..32", luts = "16,64,256,1024";
    std::vector<std::string> integrators{"recipe", "recipe_marched_shadow", "brume"};
    std::vector<std::string> offsets{"fixed", "jitter"};
    std::vector<std::string> exits{"0", "0.001", "0.05"};
    int width = 0, height = 0;
    int repeats = 3;
    unsigned threads = 0;
    double tolerance = 1e-3;
    std::string cache_dir;
    bool no_cache = false;
    bool progress = false;
    bool wall_time = false;
};

double positive_number(const std::string& text, const std::string& what, bool percent_allowed) {
    std::string t = text;
    double scale = 1.0;
    if (percent_allowed && !t.empty() && t.back() == '%') {
        t.pop_back();
        scale = 0.01;
    }
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v) || !(v > 0.0))
        throw rp::report_error(
            what + ": expected a positive number" +
            (percent_allowed ? std::string(" (a fraction, 0.01, or a percentage, 1%)") : "") +
            ", got " + quoted_input(text));
    return v * scale;
}

std::string default_cache_dir() {
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
        return std::string(x) + "/brume/report";
    if (const char* h = std::getenv("HOME"); h && *h)
        return std::string(h) + "/.cache/brume/report";
    return {};
}

/// Progress on stderr: a line per setting when stderr is a terminal or asked for.
struct progress_lines {
    bool on;
    std::string scene;
    void operator()(const std::string& line) const {
        if (!on) return;
        std::fprintf(stderr, "brume report: %s %s\n", scene.c_str(), line.c_str());
        std::fflush(stderr);
    }
};

/// The cheapest setting whose estimate reaches the target, by work (primary samples times one
/// plus the shadow samples each): --estimate-only has no times.
const rp::row& cheapest_estimate(const rp::result& r, double target) {
    auto work = [](const rp::setting& k) {
        return double(k.steps) *
               (1.0 + (k.method == sc::integrator::recipe ? 1.0 : double(k.shadow_steps)));
    };
    const rp::row* best = nullptr;
    const rp::row* closest = nullptr;
    for (const rp::row& w : r.rows) {
        if (!closest || w.estimate < closest->estimate) closest = &w;
        if (w.estimate <= target && (!best || work(w.s) < work(best->s))) best = &w;
    }
    if (!best)
        throw rp::report_error("no setting's estimate reaches a relative RMSE of " +
                               sc::format_number(target) + "; the closest is " +
                               rp::label(closest->s) + " with an estimated " +
                               sc::format_number(closest->estimate));
    return *best;
}

int run_report(const report_args& a) {
    if (a.kernels) {
        if (!a.scenes.empty()) throw rp::report_error("--kernels takes no scene file");
#if defined(BRUME_HAVE_KERNEL_REPORT)
        kernel_report_options k;
        if (a.backend_given) {
            k.native = k.vulkan = k.gles = false;
            for (const std::string& b : a.backends) {
                k.native = k.native || b == "native" || b == "all";
                k.vulkan = k.vulkan || b == "vulkan" || b == "all";
                k.gles = k.gles || b == "gles" || b == "all";
            }
        }
        k.quick = a.quick;
        k.csv = a.csv;
        k.kernels = a.kernel_names;
        return run_kernel_report(k);
#else
        throw rp::report_error("--kernels: the kernel report is not part of this build");
#endif
    }
    if (a.scenes.empty()) throw rp::report_error("a scene file is required (or --kernels)");
    if (!a.kernel_names.empty() || a.quick)
        throw rp::report_error(std::string(a.quick ? "--quick" : "--kernel") +
                               " belongs to --kernels");
    if (!a.budget_ms.empty() && !a.target_error.empty())
        throw rp::report_error("--budget-ms and --target-error exclude each other: give one");
    if (a.estimate_only && !a.budget_ms.empty())
        throw rp::report_error(
            "--budget-ms needs measured times; with --estimate-only give --target-error");
    if (!a.svg.empty() && a.scenes.size() != 1)
        throw rp::report_error("--svg plots one scene; got " + std::to_string(a.scenes.size()));
    if (a.estimate_only && (!a.svg.empty() || !a.svg_dir.empty()))
        throw rp::report_error("--svg plots measured times; --estimate-only measures none");
    if (!a.svg.empty() && !a.svg_dir.empty())
        throw rp::report_error(
            "--svg and --svg-dir exclude each other: --svg-dir writes every scene's plot");
    const double budget =
        a.budget_ms.empty() ? 0.0 : positive_number(a.budget_ms, "--budget-ms", false);
    const double target =
        a.target_error.empty() ? 0.0 : positive_number(a.target_error, "--target-error", true);

    rp::options o;
    o.backends.clear();
    for (const std::string& b : a.backends) {
        auto add = [&](rp::backend x) {
            if (std::find(o.backends.begin(), o.backends.end(), x) == o.backends.end())
                o.backends.push_back(x);
        };
        if (b == "native" || b == "all") add(rp::backend::native);
        if (b == "vulkan" || b == "all") add(rp::backend::vulkan);
        if (b == "gles" || b == "all") add(rp::backend::gles);
    }
    o.repeats = a.repeats;
    o.threads = a.threads;
    o.estimate_only = a.estimate_only;
    o.gpu_queries = !a.wall_time;
    o.ref.tolerance = a.tolerance;
    o.ref.threads = a.threads;
    o.ref.cache_dir =
        a.no_cache ? std::string() : (a.cache_dir.empty() ? default_cache_dir() : a.cache_dir);

    rp::sweep w;
    w.steps = rp::parse_int_range(a.steps, "--steps", 1, sc::max_steps);
    w.shadow_steps = rp::parse_int_range(a.shadow_steps, "--shadow-steps", 1, sc::max_shadow_steps);
    w.lut_sizes = rp::parse_int_range(a.luts, "--lut", sc::min_lut_size, sc::max_lut_size);
    w.integrators.clear();
    for (const std::string& m : a.integrators)
        w.integrators.push_back(m == "recipe" ? sc::integrator::recipe
                                : m == "recipe_marched_shadow"
                                    ? sc::integrator::recipe_marched_shadow
                                    : sc::integrator::brume);
    w.jitter.clear();
    for (const std::string& f : a.offsets) w.jitter.push_back(f == "jitter");
    w.exit_transmittance.clear();
    for (const std::string& e : a.exits) {
        char* end = nullptr;
        const double v = std::strtod(e.c_str(), &end);
        if (e.empty() || end != e.c_str() + e.size() || !(v >= 0.0 && v <= 1.0))
            throw rp::report_error("--exit: expected numbers in [0, 1], got '" + e + "'");
        w.exit_transmittance.push_back(v);
    }

    if (!a.csv.empty()) io::check_writable(a.csv);
    if (!a.svg.empty()) io::check_writable(a.svg);
    // --svg-dir: DIR/<scene file's stem>.svg for each scene, two scenes never one file.
    std::vector<std::filesystem::path> svg_files;
    for (const std::string& file : a.svg_dir.empty() ? std::vector<std::string>{} : a.scenes) {
        const std::filesystem::path p = std::filesystem::path(a.svg_dir) /
                                        (std::filesystem::path(file).stem().string() + ".svg");
        if (std::find(svg_files.begin(), svg_files.end(), p) != svg_files.end())
            throw rp::report_error("--svg-dir: two scenes would write " + p.string() +
                                   "; give scene files of distinct names");
        io::check_writable(p);
        svg_files.push_back(p);
    }
    if (!a.markdown.empty()) io::check_writable(a.markdown);
    if (a.estimate_only && !a.markdown.empty())
        throw rp::report_error("--markdown compares measured times; --estimate-only measures none");

    // Every scene loaded and its sweep formed before any is run.
    std::vector<sc::scene> scenes;
    std::vector<std::vector<rp::setting>> sweeps;
    for (const std::string& file : a.scenes) {
        sc::scene s = scene_io::load_scene(file, {a.any_grid_path});
        if (a.width > 0) s.image.width = a.width;
        if (a.height > 0) s.image.height = a.height;
        sc::validate(s);
        sweeps.push_back(rp::settings_of(w, s));
        scenes.push_back(std::move(s));
    }

    const bool show = a.progress || ::isatty(2) == 1;
    std::ostringstream out, csv;
    std::string svg;
    std::vector<std::string> svgs;
    std::vector<rp::result> results;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string name = std::filesystem::path(a.scenes[i]).filename().string();
        rp::options oi = o;
        const progress_lines lines{show, name};
        oi.progress = lines;
        oi.ref.log = lines;
        rp::result r = rp::run(scenes[i], sweeps[i], oi);
        r.scene_name = name + " (" + r.scene_name + ")";
        out << rp::table(r);
        if (target > 0.0 || budget > 0.0) {
            const rp::row& pick = a.estimate_only ? cheapest_estimate(r, target)
                                  : budget > 0.0  ? rp::within_budget(r, budget)
                                                  : rp::reaching(r, target);
            out << (budget > 0.0
                        ? "most accurate within " + sc::format_number(budget) + " ms on " +
                              rp::backend_name(r.ranked)
                        : "cheapest reaching a relative RMSE of " + sc::format_number(target) +
                              (a.estimate_only ? " (by the estimate; cost = samples)" : ""))
                << ": " << rp::label(pick.s);
            if (!a.estimate_only)
                out << " (relative RMSE " << sc::format_number(pick.e.relative_rmse) << ", "
                    << sc::format_number(pick.ms[int(r.ranked)]) << " ms)";
            out << "\nscene JSON:\n"
                << brume::scene_io::write_scene_keys(rp::apply(scenes[i], pick.s),
                                                     rp::setting_keys(pick.s))
                << "\n";
        }
        out << "\n";
        std::string rows = rp::csv(r);
        const std::size_t header_end = rows.find('\n');
        if (i == 0) csv << "scene," << rows.substr(0, header_end + 1);
        std::istringstream body(rows.substr(header_end + 1));
        for (std::string line; std::getline(body, line);) csv << name << "," << line << "\n";
        if (!a.svg.empty()) svg = rp::svg(r);
        if (!a.svg_dir.empty()) svgs.push_back(rp::svg(r));
        results.push_back(std::move(r));
    }
    std::cout << out.str();
    std::cout.flush();
    if (!a.csv.empty()) io::write_file(a.csv, csv.str());
    if (!a.svg.empty()) io::write_file(a.svg, svg);
    for (std::size_t i = 0; i < svgs.size(); ++i) io::write_file(svg_files[i], svgs[i]);
    if (!a.markdown.empty()) io::write_file(a.markdown, rp::markdown_summary(results));
    return 0;
}

}  // namespace

report_command add_report(CLI::App& app) {
    auto a = std::make_shared<report_args>();
    CLI::App* c = app.add_subcommand(
        "report",
        "error against run time of a scene's settings (integrator, steps, shadow steps, "
        "offset, early exit, emission table), with the Pareto front (docs/report.md)");
    c->add_option("scene", a->scenes, "scene files (docs/scenes.md)")->check(non_empty_path);
    c->add_option("-b,--backend", a->backends,
                  "where to time: native (all cores), vulkan, gles or all (comma-separated; the "
                  "first ranks the Pareto front and the selections; default native)")
        ->delimiter(',')
        ->check(CLI::IsMember({"native", "vulkan", "gles", "all"}));
    c->add_option("--csv", a->csv, "also write every row here (written whole, after the sweep)")
        ->check(non_empty_path);
    c->add_option("--svg", a->svg, "also write the log-log plot of error against time here")
        ->check(non_empty_path);
    c->add_option("--svg-dir", a->svg_dir,
                  "also write each scene's plot as DIR/<scene file name without .json>.svg")
        ->check(non_empty_path);
    c->add_option("--markdown", a->markdown,
                  "also write the integrators' head-to-head per scene as a Markdown table (the "
                  "README's performance section, scripts/report-readme)")
        ->check(non_empty_path);
    // An empty value is an error, not "not given" (the text is parsed in run_report).
    const CLI::Validator given(
        [](std::string& v) {
            return v.empty() ? std::string("the value is empty; expected a positive number")
                             : std::string();
        },
        "");
    c->add_option("--budget-ms", a->budget_ms,
                  "print the most accurate setting within T ms per frame")
        ->check(given);
    c->add_option("--target-error", a->target_error,
                  "print the cheapest setting reaching relative RMSE E (0.01 or 1%)")
        ->check(given);
    c->add_flag("--estimate-only", a->estimate_only,
                "no sweep: the a-priori estimates alone (with --target-error, the cheapest setting "
                "by estimate)");
    c->add_flag("--kernels", a->kernels, "the kernel report instead of a scene's");
    c->add_option("-k,--kernel", a->kernel_names,
                  "with --kernels: only this kernel and its variants (repeatable)")
        ->delimiter(',');
    c->add_flag("--quick", a->quick, "with --kernels: few samples and short timings");
    c->add_option("--steps", a->steps,
                  "primary steps: LO..HI (powers of two) or a list (default 8..512)");
    c->add_option("--shadow-steps", a->shadow_steps, "shadow steps, as --steps (default 1..32)");
    c->add_option("--integrators", a->integrators,
                  "recipe, recipe_marched_shadow, brume (comma-separated; default all three)")
        ->delimiter(',')
        ->check(CLI::IsMember({"recipe", "recipe_marched_shadow", "brume"}));
    c->add_option("--offsets", a->offsets, "fixed, jitter (comma-separated; default both)")
        ->delimiter(',')
        ->check(CLI::IsMember({"fixed", "jitter"}));
    c->add_option(
         "--exit", a->exits,
         "early-exit thresholds swept besides the scene's, at its steps (default 0,0.001,0.05)")
        ->delimiter(',');
    c->add_option("--lut", a->luts, "emission table sizes, as --steps (default 16,64,256,1024)");
    c->add_option("--width", a->width, "image width (default: the scene's)")
        ->check(brume::tools::integer_in(1, sc::max_image_size));
    c->add_option("--height", a->height, "image height (default: the scene's)")
        ->check(brume::tools::integer_in(1, sc::max_image_size));
    c->add_option("--repeats", a->repeats, "timed repeats after the warm-up (default 3)")
        ->check(brume::tools::integer_in(1, 100));
    c->add_option("--threads", a->threads, "native threads (default 0: every core)")
        ->check(brume::tools::integer_in(0, 1024));
    c->add_option(
         "--tolerance", a->tolerance,
         "reference: relative RMSE between successive doublings that ends them (default 1e-3)")
        ->check(brume::tools::number_in(1e-7, 0.5));
    c->add_option("--cache-dir", a->cache_dir,
                  "where references are cached (default $XDG_CACHE_HOME/brume/report or "
                  "~/.cache/brume/report)")
        ->check(non_empty_path);
    c->add_flag("--no-cache", a->no_cache,
                "compute the reference, neither read nor write the cache");
    c->add_flag("--progress", a->progress, "progress on stderr even when it is not a terminal");
    add_any_grid_path_flag(c, a->any_grid_path);
    c->add_flag("--wall-time", a->wall_time,
                "time the GPU paths by wall clock even where the device has timestamp or timer "
                "queries");
    return {c, [a, c] {
                a->backend_given = c->count("--backend") > 0;
                try {
                    return run_report(*a);
                } catch (const rp::report_error& e) {
                    std::cerr << "brume report: error: " << e.what() << "\n";
                    return exit_usage;
                }
            }};
}

}  // namespace brume::tools
