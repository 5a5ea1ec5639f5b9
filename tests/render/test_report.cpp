// The scene report (brume/render/report.hpp): reproducible numbers, references that are right
// and errors that notice when they are not, the Pareto front and the selections, the sweep's
// ranges, the estimate against the measurement. Small images and sweeps: this runs under asan.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <brume/render/report.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/write.hpp>

#include "scene_test.hpp"

namespace rp = brume::report;
namespace sc = brume::scenes;
using brume::render::image;
using scene_test::example;

namespace {

// BRUME_LEAN_TESTS (the asan test preset): the sweeps below on scenes whose density is cheap
// (no fbm noise, which the estimator's 2048-step probes spend most of their time in), the same
// assertions.
const bool lean = std::getenv("BRUME_LEAN_TESTS") != nullptr;
const char* const swept = lean ? "fog" : "noise";

sc::scene small(const std::string& name, int w = 24, int h = 16) {
    sc::scene s = example(name);
    s.image.width = w;
    s.image.height = h;
    return s;
}

rp::options quick() {
    rp::options o;
    o.repeats = 1;
    o.ref.tolerance = 1e-2;
    return o;
}

std::vector<rp::setting> tiny_sweep(const sc::scene& s) {
    rp::sweep w;
    w.steps = {8, 32};
    w.shadow_steps = {2, 8};
    w.exit_transmittance = {0.0};
    w.lut_sizes = {16};
    return rp::settings_of(w, s);
}

std::filesystem::path scratch_dir(const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() /
                   ("brume_report_test_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(d);
    return d;
}

}  // namespace

TEST_CASE("the report's numbers are reproducible: the same table apart from the timings") {
    const sc::scene s = small(swept);
    const std::vector<rp::setting> k = tiny_sweep(s);
    const rp::result a = rp::run(s, k, quick());
    const rp::result b = rp::run(s, k, quick());
    REQUIRE(a.rows.size() == k.size());
    REQUIRE(b.rows.size() == k.size());
    for (std::size_t i = 0; i < k.size(); ++i) {
        CAPTURE(rp::label(k[i]));
        CHECK(a.rows[i].s == b.rows[i].s);
        CHECK(a.rows[i].e.relative_rmse == b.rows[i].e.relative_rmse);
        CHECK(a.rows[i].e.max_abs == b.rows[i].e.max_abs);
        CHECK(a.rows[i].e.transmittance_rmse == b.rows[i].e.transmittance_rmse);
        CHECK(a.rows[i].estimate == b.rows[i].estimate);
        CHECK(std::isfinite(a.rows[i].ms[0]));
    }
    CHECK(a.ref.img.rgba == b.ref.img.rgba);
}

TEST_CASE("a wrong reference or a broken integrator shows up as large error") {
    const sc::scene s = small("noise");
    rp::reference_options ro;
    ro.tolerance = 1e-2;
    const rp::reference ref = rp::make_reference(s, ro);
    rp::setting good{sc::integrator::brume, 64, 16, false, 0.0, 0};
    const image img =
        brume::render::render_scene_native(rp::apply(s, good), 0, {}, sc::form::marched);
    const double fine = rp::compare(img, ref.img).relative_rmse;
    CHECK(fine < 0.1);

    image wrong = ref.img;  // 5 % too bright
    for (std::size_t i = 0; i < wrong.rgba.size(); ++i)
        if (i % 4 != 3) wrong.rgba[i] *= 1.05f;
    const double off = rp::compare(img, wrong).relative_rmse;
    CHECK(off > 0.04);
    CHECK(off > 3 * fine);

    // A recipe whose one shadow sample sits on the point itself: no self-shadowing at all.
    sc::scene broken = rp::apply(s, {sc::integrator::recipe, 64, 1, false, 0.0, 0});
    broken.march.shadow_distance = 1e-6;
    const rp::errors e =
        rp::compare(brume::render::render_scene_native(broken, 0, {}, sc::form::marched), ref.img);
    CHECK(e.relative_rmse > 0.5);
    CHECK(e.relative_rmse > 10 * fine);
}

TEST_CASE("errors are of the medium's radiance: the background a pixel lets through is taken out") {
    image ref(2, 1), got(2, 1);
    const glm::dvec3 sky(0.5, 0.5, 0.5);
    // Pixel 0: radiance 0.2 in front of half the sky; pixel 1: the sky alone.
    for (int c = 0; c < 3; ++c) {
        ref.pixel(0, 0)[c] = 0.2f + 0.5f * 0.5f;
        ref.pixel(1, 0)[c] = 0.5f;
        got.pixel(0, 0)[c] = 0.1f + 0.5f * 0.5f;  // half the radiance, the same transmittance
        got.pixel(1, 0)[c] = 0.5f;
    }
    ref.pixel(0, 0)[3] = got.pixel(0, 0)[3] = 0.5f;
    ref.pixel(1, 0)[3] = got.pixel(1, 0)[3] = 1.0f;
    const rp::errors e = rp::compare(got, ref, sky);
    // RMSE sqrt(0.1^2 / 2) over a mean radiance of 0.1.
    CHECK(e.relative_rmse == doctest::Approx(std::sqrt(0.005) / 0.1).epsilon(1e-5));
    CHECK(e.max_abs == doctest::Approx(0.1).epsilon(1e-5));
    CHECK(e.transmittance_rmse == 0.0);
    CHECK(e.psnr_db == doctest::Approx(20 * std::log10(0.2 / std::sqrt(0.005))).epsilon(1e-5));
    // Without the background the same difference reads against the composited mean.
    CHECK(rp::compare(got, ref).relative_rmse < e.relative_rmse / 3);
}

TEST_CASE("homogeneous box: the reference is the closed form and the march converges to it") {
    const sc::scene s = small("homogeneous_box");
    const rp::reference ref = rp::make_reference(s, {});
    CHECK(ref.kind.find("closed form") != std::string::npos);
    double previous = INFINITY;
    for (int n : {16, 32, 64}) {
        const image img = brume::render::render_scene_native(
            rp::apply(s, {sc::integrator::brume, n, n / 2, false, 0.0, 0}), 0, {},
            sc::form::marched);
        const double e = rp::compare(img, ref.img).relative_rmse;
        CAPTURE(n);
        CAPTURE(e);
        CHECK(e < previous / 2.5);  // about order 2: 4x per doubling of steps and shadow steps
        previous = e;
    }
}

TEST_CASE("a converged reference is cached by scene content and recomputed when it changes") {
    const sc::scene s = small("noise", 12, 8);
    rp::reference_options ro;
    ro.tolerance = 2e-2;
    ro.cache_dir = scratch_dir("cache").string();
    const rp::reference first = rp::make_reference(s, ro);
    CHECK_FALSE(first.cached);
    CHECK(first.steps >= 128);
    CHECK(first.last_change <= 2e-2);
    const rp::reference again = rp::make_reference(s, ro);
    CHECK(again.cached);
    CHECK(again.img.rgba == first.img.rgba);
    CHECK(again.steps == first.steps);
    CHECK(again.kind == first.kind);
    // The march settings are not content; the medium is.
    sc::scene other_march = s;
    other_march.march.steps = 7;
    CHECK(rp::reference_key(other_march, ro) == first.cache_key);
    sc::scene denser = s;
    std::get<sc::noise_cloud>(denser.medium).sigma_s *= 1.5;
    CHECK(rp::reference_key(denser, ro) != first.cache_key);
    std::filesystem::remove_all(ro.cache_dir);
}

TEST_CASE("the Pareto front and the budget and target selections") {
    rp::result r;
    auto add = [&](int steps, double err, double ms) {
        rp::row w;
        w.s.steps = steps;
        w.e.relative_rmse = err;
        w.ms[0] = ms;
        r.rows.push_back(w);
    };
    add(8, 0.5, 1.0);
    add(16, 0.2, 2.0);
    add(24, 0.3, 3.0);  // dominated by 16
    add(32, 0.05, 4.0);
    rp::mark_pareto(r);
    CHECK(r.rows[0].pareto);
    CHECK(r.rows[1].pareto);
    CHECK_FALSE(r.rows[2].pareto);
    CHECK(r.rows[3].pareto);
    CHECK(rp::within_budget(r, 3.5).s.steps == 16);
    CHECK(rp::within_budget(r, 100).s.steps == 32);
    CHECK(rp::reaching(r, 0.25).s.steps == 16);
    CHECK(rp::reaching(r, 0.05).s.steps == 32);
    CHECK_THROWS_WITH_AS(rp::within_budget(r, 0.5), doctest::Contains("the fastest is brume N=8"),
                         rp::report_error);
    CHECK_THROWS_WITH_AS(rp::reaching(r, 0.01), doctest::Contains("the closest is brume N=32"),
                         rp::report_error);
}

TEST_CASE("sweep ranges: powers of two, lists, and what is refused") {
    CHECK(rp::parse_int_range("8..512", "--steps", 1, 16384) ==
          std::vector<int>{8, 16, 32, 64, 128, 256, 512});
    CHECK(rp::parse_int_range("3..3", "--steps", 1, 16384) == std::vector<int>{3});
    CHECK(rp::parse_int_range("8,24,96", "--steps", 1, 16384) == std::vector<int>{8, 24, 96});
    CHECK_THROWS_WITH_AS(rp::parse_int_range("512..8", "--steps", 1, 16384),
                         doctest::Contains("inverted"), rp::report_error);
    CHECK_THROWS_WITH_AS(rp::parse_int_range("", "--steps", 1, 16384), doctest::Contains("empty"),
                         rp::report_error);
    CHECK_THROWS_WITH_AS(rp::parse_int_range("0..8", "--steps", 1, 16384),
                         doctest::Contains("outside [1, 16384]"), rp::report_error);
    CHECK_THROWS_WITH_AS(rp::parse_int_range("8,x", "--shadow-steps", 1, 1024),
                         doctest::Contains("'x' is not an integer"), rp::report_error);
    CHECK_THROWS_AS(rp::parse_int_range("8,8", "--steps", 1, 16384), rp::report_error);

    // The sweep crosses steps, shadow steps, offsets and integrators; the one-sample recipe has
    // no shadow steps; exits and table sizes are swept one at a time.
    const sc::scene fire = small("fire");
    rp::sweep w;
    w.steps = {8, 16};
    w.shadow_steps = {1, 4};
    w.exit_transmittance = {0.0};
    w.lut_sizes = {16, 1024};
    const std::vector<rp::setting> k = rp::settings_of(w, fire);
    // recipe 2 offsets x 2 steps; the others 2 x 2 x 2; then per integrator exit 0 and 2 tables.
    CHECK(k.size() == 4 + 8 + 8 + 3 * 3);
    for (const rp::setting& x : k) CHECK(x.lut_size > 0);
    w.steps.clear();
    CHECK_THROWS_AS(rp::settings_of(w, fire), rp::report_error);
}

TEST_CASE("the estimate is within a factor 4 of the measurement on the examples") {
    // Measured at 48x32 (96 probes, one pixel in 16): median factors 1.02-1.25, worst 1.03-1.4,
    // except the fire's 2.6 (its error at 8 steps sits in a few bright core pixels). At 24x16
    // the fire's worst was 10: a lattice this sparse misses the core.
    const std::vector<std::string> all = {"noise", "cloud", "fog", "homogeneous_box", "fire"};
    const std::vector<std::string> few = {"cloud", "homogeneous_box", "fire"};
    for (const std::string& name : lean ? few : all) {
        CAPTURE(name);
        const sc::scene s = small(name, 48, 32);
        rp::sweep w;
        w.steps = {8, 32};
        w.shadow_steps = {4};
        w.jitter = {false};
        w.exit_transmittance = {};
        w.lut_sizes = {16};
        const rp::result r = rp::run(s, rp::settings_of(w, s), quick());
        CAPTURE(r.estimate_factor_median);
        CAPTURE(r.estimate_factor_max);
        REQUIRE(std::isfinite(r.estimate_factor_max));
        CHECK(r.estimate_factor_median <= 2.0);
        CHECK(r.estimate_factor_max <= 4.0);
    }
}

TEST_CASE(
    "the scene keys of a setting, written, are a scene the loader reads back to that setting") {
    const sc::scene s = small("cloud");
    const rp::setting k{sc::integrator::recipe_marched_shadow, 96, 12, true, 0.001, 0};
    const std::string fragment =
        brume::scene_io::write_scene_keys(rp::apply(s, k), rp::setting_keys(k));
    const sc::scene back = brume::scene_io::parse_scene(
        "{\"brume_scene\": 1, \"medium\": {\"type\": \"homogeneous\"},\n" + fragment + "}", ".");
    REQUIRE(back.light.sun_light);
    CHECK(back.light.sun_light->shadow_steps == 12);
    CHECK(back.march.integrator == sc::integrator::recipe_marched_shadow);
    CHECK(back.march.steps == 96);
    CHECK(std::holds_alternative<sc::jittered>(back.march.offset));
    CHECK(back.march.exit_transmittance == 0.001);
    CHECK(fragment.find("\"shadow_steps\": 12") != std::string::npos);
}

TEST_CASE("the table, CSV and SVG say what was measured") {
    const sc::scene s = small(swept);
    rp::sweep w;
    w.steps = {8, 16};
    w.shadow_steps = {2};
    w.exit_transmittance = {};
    const rp::result r = rp::run(s, rp::settings_of(w, s), quick());
    const std::string t = rp::table(r), c = rp::csv(r), g = rp::svg(r);
    CHECK(t.find("reference: brume march in double") != std::string::npos);
    CHECK(t.find("timing: native: wall time") != std::string::npos);
    CHECK(t.find(" *\n") != std::string::npos);  // a Pareto mark
    CHECK(c.rfind("integrator,steps,shadow_steps,offset,", 0) == 0);
    CHECK(std::count(c.begin(), c.end(), '\n') == std::ptrdiff_t(r.rows.size() + 1));
    CHECK(g.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
    CHECK(g.find("run time per frame [ms]") != std::string::npos);
    CHECK(g.find("relative RMSE [%]") != std::string::npos);
    CHECK(g.find("Pareto front (native)") != std::string::npos);
    CHECK(g.find("<polyline") != std::string::npos);
}

TEST_CASE_TEMPLATE("the recipe integrators run on the GPU path as natively", B, scene_test::vulkan,
                   scene_test::gles) {
    for (const std::string name : {"noise", "fire", "fog"}) {
        for (sc::integrator m : {sc::integrator::recipe, sc::integrator::recipe_marched_shadow}) {
            CAPTURE(name);
            CAPTURE(sc::integrator_name(m));
            const sc::scene s = rp::apply(small(name), {m, 32, 4, name == "fog", 0.01, 0});
            const image native = brume::render::render_scene_native(s, 0, {}, sc::form::marched);
            const image gpu = B::run(brume::render::scene_shaders(s, sc::form::marched), s);
            const brume::render::comparison c = brume::render::compare(native, gpu);
            CHECK(c.non_finite == 0);
            CHECK(c.psnr >= 90.0);
            // And the recipe is what ran: it differs from brume's march on the same setting.
            sc::scene b = s;
            b.march.integrator = sc::integrator::brume;
            if (m == sc::integrator::recipe)
                CHECK(rp::compare(brume::render::render_scene_native(b, 0, {}, sc::form::marched),
                                  gpu)
                          .relative_rmse > 0.01);
        }
    }
}

TEST_CASE("the head-to-head reads the recipe's 64-step time and each integrator's 1 % time") {
    rp::result r;
    auto add = [&](sc::integrator m, int steps, double err, double t_err, double ms) {
        rp::row w;
        w.s = {m, steps, 8, false, 0.01, 0};
        w.e.relative_rmse = err;
        w.e.transmittance_rmse = t_err;
        w.ms[0] = ms;
        r.rows.push_back(w);
    };
    add(sc::integrator::recipe, 32, 1.5, 0.01, 1.0);
    add(sc::integrator::recipe, 64, 1.4, 0.005, 2.0);
    add(sc::integrator::recipe_marched_shadow, 32, 0.05, 0.01, 1.9);
    add(sc::integrator::recipe_marched_shadow, 128, 0.008, 0.002, 6.0);
    add(sc::integrator::brume, 32, 0.04, 0.008, 2.0);
    add(sc::integrator::brume, 128, 0.009, 0.002, 8.0);
    const rp::head_to_head h = rp::compare_integrators(r);
    CHECK(h.t64 == 2.0);
    CHECK(h.rel[0] == 1.4);
    CHECK(h.rel[1] == 0.05);
    CHECK(h.rel[2] == 0.04);
    CHECK(h.t_rmse[2] == 0.008);
    CHECK(h.worst_ratio == doctest::Approx(1.4 / 0.04));  // at 2, 6 and 8 ms: 35, 35, 155
    CHECK(h.to_1pc[0] != h.to_1pc[0]);                    // never reached: NaN
    CHECK(h.to_1pc[1] == 6.0);
    CHECK(h.to_1pc[2] == 8.0);
    const std::string md = rp::markdown_summary({r});
    CHECK(md.find("| scene | t64 | recipe |") != std::string::npos);
    CHECK(md.find("| 35× (at 2 ms) |") != std::string::npos);
    CHECK(md.find("| not reached | 6 ms | 8 ms |") != std::string::npos);
}

TEST_CASE("the README's performance block is the generator's table, one row per example scene") {
    // Its numbers are one machine's timings, which no test can reproduce; what a test can hold
    // is that the block is the output of scripts/report-readme as it is now: its markers, the
    // columns markdown_summary writes, and one row for every examples/scenes/*.json.
    std::ifstream in(std::filesystem::path(BRUME_SOURCE_DIR) / "README.md");
    REQUIRE(in);
    const std::string readme((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
    const std::string begin =
        "<!-- brume report: begin (written by scripts/report-readme; do not edit) -->\n";
    const std::string end = "<!-- brume report: end -->\n";
    const std::size_t b = readme.find(begin), e = readme.find(end);
    REQUIRE(b != std::string::npos);
    REQUIRE(e != std::string::npos);
    REQUIRE(b < e);
    CHECK(readme.find(begin, b + 1) == std::string::npos);
    const std::string block = readme.substr(b + begin.size(), e - b - begin.size());
    CHECK(block.find("Generated by `scripts/report-readme`") != std::string::npos);
    const std::string header = rp::markdown_summary({});
    CHECK(block.find(header) != std::string::npos);
    int examples = 0;
    for (const auto& f : std::filesystem::directory_iterator(
             std::filesystem::path(BRUME_SOURCE_DIR) / "examples" / "scenes")) {
        if (f.path().extension() != ".json") continue;
        ++examples;
        const std::string name = f.path().filename().string();
        CAPTURE(name);
        const std::size_t row = block.find("\n| " + name + " (");
        REQUIRE(row != std::string::npos);
        const std::string line = block.substr(row + 1, block.find('\n', row + 1) - row - 1);
        CHECK(std::count(line.begin(), line.end(), '|') == 11);
        // Each scene's plot, written by the same run (--svg-dir docs/images/report).
        std::ifstream plot(std::filesystem::path(BRUME_SOURCE_DIR) / "docs" / "images" / "report" /
                           (f.path().stem().string() + ".svg"));
        REQUIRE(plot);
        const std::string svg((std::istreambuf_iterator<char>(plot)),
                              std::istreambuf_iterator<char>());
        CHECK(svg.rfind("<svg ", 0) == 0);
        CHECK(svg.find("Pareto front") != std::string::npos);
    }
    CHECK(examples >= 6);
    // The block shows the cloud's plot.
    CHECK(block.find("](docs/images/report/cloud.svg)") != std::string::npos);
}

namespace {

/// One setting: brume, 16 steps, 4 shadow steps, fixed offset, the scene's exit threshold.
rp::sweep one_brume_setting() {
    rp::sweep w;
    w.integrators = {sc::integrator::brume};
    w.steps = {16};
    w.shadow_steps = {4};
    w.jitter = {false};
    w.exit_transmittance = {};
    return w;
}

rp::result gpu_run(const sc::scene& s, std::vector<rp::backend> backends, bool queries = true) {
    rp::options o = quick();
    o.backends = std::move(backends);
    o.gpu_queries = queries;
    return rp::run(s, rp::settings_of(one_brume_setting(), s), o);
}

}  // namespace

TEST_CASE("the GPU paths are timed by their queries where the device has them, else by wall time") {
    brume::gpu::vulkan_context& vk = brume::gpu::test::vulkan();  // skips without a device
    brume::gpu::gles_context& gl = brume::gpu::test::gles();
    const sc::scene s = small("noise", 16, 8);
    const rp::result r = gpu_run(s, {rp::backend::vulkan, rp::backend::gles});
    REQUIRE(r.backends.size() == 2);
    const std::string vk_method = vk.timestamps() ? "timestamp" : "wall";
    const std::string gl_method = gl.info().timer_query ? "timer_query" : "wall";
    if ((vk.device().driver_name + vk.device().name).find("llvmpipe") != std::string::npos)
        CHECK(vk_method == "timestamp");  // lavapipe has timestamp queries
    CHECK(r.timing[int(rp::backend::vulkan)] == vk_method);
    CHECK(r.timing[int(rp::backend::gles)] == gl_method);
    CHECK(r.rows.at(0).timing[int(rp::backend::vulkan)] == vk_method);
    CHECK(r.timing_method.find(vk.timestamps()
                                   ? "timestamp queries around the dispatch"
                                   : "wall time from vkQueueSubmit") != std::string::npos);
    const std::string c = rp::csv(r), t = rp::table(r);
    CHECK(c.find(",vulkan,") != std::string::npos);
    CHECK(c.find("," + vk_method + ",") != std::string::npos);
    CHECK(t.find(" " + gl_method) != std::string::npos);
    CHECK(std::isfinite(r.rows[0].ms[int(rp::backend::vulkan)]));
    CHECK(r.rows[0].ms[int(rp::backend::vulkan)] > 0.0);

    // Without the queries: wall time, and the report says so.
    const rp::result w = gpu_run(s, {rp::backend::vulkan, rp::backend::gles}, false);
    CHECK(w.timing[int(rp::backend::vulkan)] == "wall");
    CHECK(w.timing[int(rp::backend::gles)] == "wall");
    CHECK(w.timing_method.find(
              "wall time from vkQueueSubmit to its fence (timestamp queries not used)") !=
          std::string::npos);
    CHECK(w.timing_method.find("until glFinish returns") != std::string::npos);
}

TEST_CASE("each backend's errors are measured from its own image") {
    (void)brume::gpu::test::vulkan();  // skips without a device
    (void)brume::gpu::test::gles();
    const sc::scene s = small("noise", 16, 8);
    const int N = int(rp::backend::native), V = int(rp::backend::vulkan),
              G = int(rp::backend::gles);
    const rp::result plain =
        gpu_run(s, {rp::backend::native, rp::backend::vulkan, rp::backend::gles});
    REQUIRE(plain.backends.size() == 3);
    const rp::row& p = plain.rows.at(0);
    CHECK(p.e.relative_rmse == p.per[N].relative_rmse);  // ranked: native, the first
    // The GPU paths' images are their own: float renders of the same shader, not the native one.
    CHECK(p.per[V].relative_rmse != p.per[N].relative_rmse);
    CHECK(p.per[G].relative_rmse != p.per[N].relative_rmse);

    // The Vulkan image twice as bright: its errors, and only its, grow.
    rp::options o = quick();
    o.backends = {rp::backend::native, rp::backend::vulkan, rp::backend::gles};
    o.on_image = [](rp::backend b, image& img) {
        if (b != rp::backend::vulkan) return;
        for (std::size_t i = 0; i < img.rgba.size(); ++i)
            if (i % 4 != 3) img.rgba[i] *= 2.0f;
    };
    const rp::result r = rp::run(s, rp::settings_of(one_brume_setting(), s), o);
    const rp::row& x = r.rows.at(0);
    CHECK(x.per[V].relative_rmse > 0.5);
    CHECK(x.per[V].relative_rmse > 3 * x.per[N].relative_rmse);
    CHECK(x.per[V].relative_rmse > 3 * x.per[G].relative_rmse);
    CHECK(x.per[N].relative_rmse == p.per[N].relative_rmse);
    CHECK(x.per[G].relative_rmse == p.per[G].relative_rmse);
    CHECK(x.e.relative_rmse == x.per[N].relative_rmse);
    // The CSV's vulkan line carries the vulkan error, the others theirs.
    const std::string c = rp::csv(r);
    CHECK(std::count(c.begin(), c.end(), '\n') == 4);
    CHECK(c.find(",vulkan," + sc::format_number(x.per[V].relative_rmse) + ",") !=
          std::string::npos);
    CHECK(c.find(",gles," + sc::format_number(x.per[G].relative_rmse) + ",") != std::string::npos);
    CHECK(c.find(",native," + sc::format_number(x.per[N].relative_rmse) + ",") !=
          std::string::npos);
}

TEST_CASE(
    "a scene with a closed form reports the shader brume ships for it beside the marched "
    "settings") {
    // The box's shipped shader has no march at all; the fog's has exact transmittance and sun
    // shadow. Each is one row, "brume (closed form)", measured against the same reference.
    rp::sweep w;
    w.steps = {8, 32};
    w.shadow_steps = {4};
    w.jitter = {false};
    w.exit_transmittance = {};
    for (const std::string name : {"homogeneous_box", "fog", "noise"}) {
        CAPTURE(name);
        const sc::scene s = small(name);
        const std::vector<rp::setting> k = rp::settings_of(w, s);
        const auto closed =
            std::count_if(k.begin(), k.end(), [](const rp::setting& x) { return x.closed_form; });
        CHECK(rp::has_closed_form(s) == (name != "noise"));
        CHECK(closed == (rp::has_closed_form(s) ? 1 : 0));
        if (!closed) continue;
        CHECK(k.back().closed_form);
        CHECK(k.back().method == sc::integrator::brume);
        CHECK(k.back().steps == s.march.steps);  // the scene's own values
        const rp::result r = rp::run(s, k, quick());
        const rp::row& c = r.rows.back();
        CHECK(std::isfinite(c.ms[0]));
        CHECK(std::isfinite(c.e.relative_rmse));
        // Its error is its own: the native render of the shipped form against the reference.
        const image shipped =
            brume::render::render_scene_native(rp::apply(s, c.s), 0, {}, sc::form::closed);
        CHECK(rp::compare(shipped, r.ref.img, s.background).relative_rmse == c.e.relative_rmse);
        const std::string t = rp::table(r), csv = rp::csv(r);
        CHECK(t.find("brume (closed form)") != std::string::npos);
        CHECK(csv.find("\nbrume (closed form),") != std::string::npos);
        if (name == "homogeneous_box") {
            // The reference is the closed form in double: the float closed form is within its
            // rounding, far below any marched setting, and brume's best in the summary.
            MESSAGE("box: closed form " << c.e.relative_rmse << " relative RMSE in " << c.ms[0]
                                        << " ms");
            CHECK(c.e.relative_rmse < 1e-4);
            for (const rp::row& m : r.rows)
                if (!m.s.closed_form && m.s.method == sc::integrator::brume)
                    CHECK(m.e.relative_rmse > 10 * c.e.relative_rmse);
        }
    }
}

TEST_CASE("the box's shipped closed form is brume's best within t64 in the summary" *
          doctest::test_suite("timing")) {
    // Whether a row runs within t64 (the recipe's time at 64 steps) is a measured time: on a
    // loaded machine the closed form's one timed repeat can exceed it. Labelled `timing`, so
    // the test presets leave it out (cmake/BrumeTesting.cmake).
    rp::sweep w;
    w.steps = {8, 32};
    w.shadow_steps = {4};
    w.jitter = {false};
    w.exit_transmittance = {};
    const sc::scene s = small("homogeneous_box");
    const rp::result r = rp::run(s, rp::settings_of(w, s), quick());
    const rp::row& c = r.rows.back();
    REQUIRE(c.s.closed_form);
    const rp::head_to_head h = rp::compare_integrators(r);
    CHECK(h.brume_closed_form_at_t64);
    CHECK(h.rel[2] == c.e.relative_rmse);
    CHECK(rp::markdown_summary({r}).find("(closed form)") != std::string::npos);
}
