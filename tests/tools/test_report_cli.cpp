// `brume report SCENE.json` as a user runs it: the table, the CSV and SVG files, the budget and
// target selections with their scene JSON, and bad input: a clear message, exit 2, no file.
// Small images and a reduced sweep, so that it stays cheap on two cores and under asan.
#include "run_tool.hpp"

#if defined(BRUME_HAVE_SCENES)

namespace {

const fs::path examples = fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes";

// BRUME_LEAN_TESTS (the asan test preset): the height fog, whose density is cheap, instead of
// the noise cloud, whose fbm noise the estimator's 2048-step probes spend most of their time in.
const bool lean = std::getenv("BRUME_LEAN_TESTS") != nullptr;
const std::string swept = lean ? "fog.json" : "noise.json";
const std::string swept_exit = lean ? "0.001" : "0.01";  // the scene's own early exit

/// A reduced sweep of the noise cloud (lean: the fog) at 24x16, with its own reference cache.
std::string quick(const std::string& extra, const std::string& steps = "8,32",
                  const std::string& shadow_steps = "2,8") {
    return "report " + q(examples / swept) + " --width 24 --height 16 --steps " + steps +
           " --shadow-steps " + shadow_steps +
           " --offsets fixed --exit 0 "
           "--repeats 1 --tolerance 0.01 --cache-dir " +
           q(scratch() / "report-cache") + " " + extra;
}

}  // namespace

TEST_CASE("brume report prints the table and writes the CSV and the SVG") {
    const fs::path csv = scratch() / "report.csv", svg = scratch() / "report.svg";
    const Run r = run_cli(quick("--csv " + q(csv) + " --svg " + q(svg)));
    REQUIRE(r.status == 0);
    CHECK(contains(r.out, "reference: brume march in double, converged"));
    CHECK(contains(r.out, "timing: native: wall time"));
    CHECK(contains(r.out, "recipe_marched_shadow"));
    CHECK(contains(r.out, "estimate against measurement: within a factor"));
    const std::string c = slurp(csv);
    CHECK(c.rfind("scene,integrator,steps,shadow_steps,offset,", 0) == 0);
    CHECK(contains(c, "\n" + swept + ",brume,32,8,fixed," + swept_exit + ",0,"));
    const std::string g = slurp(svg);
    CHECK(g.rfind("<svg ", 0) == 0);
    CHECK(contains(g, "Pareto front"));
    // The same table apart from the timings, the reference now cached.
    const Run again = run_cli(quick(""));
    REQUIRE(again.status == 0);
    CHECK(contains(again.out, "[cached]"));
    auto strip = [](const std::string& table) {  // the rows up to psnr_dB: no times, no marks
        std::string out;
        std::istringstream in(table);
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("recipe", 0) != 0 && line.rfind("brume", 0) != 0) continue;
            out += line.substr(0, 106) + "\n";
        }
        return out;
    };
    CHECK(strip(r.out) == strip(again.out));
    CHECK(!strip(r.out).empty());
}

TEST_CASE("brume report --svg-dir writes each scene's plot, named by its file") {
    const fs::path dir = scratch() / "plots";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string other = lean ? "homogeneous_box.json" : "fog.json";
    const Run r =
        run_cli("report " + q(examples / swept) + " " + q(examples / other) +
                " --width 24 --height 16 --steps 8,32 --shadow-steps 2 --offsets fixed --exit 0 "
                "--repeats 1 --tolerance 0.01 --cache-dir " +
                q(scratch() / "report-cache") + " --svg-dir " + q(dir));
    REQUIRE(r.status == 0);
    for (const std::string& scene : {swept, other}) {
        CAPTURE(scene);
        const std::string g = slurp(dir / (fs::path(scene).stem().string() + ".svg"));
        CHECK(g.rfind("<svg ", 0) == 0);
        CHECK(contains(g, "Pareto front"));
    }
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 2);
}

TEST_CASE("brume report --target-error and --budget-ms print the setting and its scene JSON") {
    const Run t = run_cli(quick("--target-error 50%"));
    REQUIRE(t.status == 0);
    CHECK(contains(t.out, "cheapest reaching a relative RMSE of 0.5: "));
    CHECK(contains(t.out, "scene JSON:\n\"march\": { \"integrator\": "));
    const Run b = run_cli(quick("--budget-ms 1e6"));
    REQUIRE(b.status == 0);
    CHECK(contains(b.out, "most accurate within 1e+06 ms on native: "));
    CHECK(contains(b.out, "\"light\": { \"sun\": { \"shadow_steps\": "));
    const Run e = run_cli(
        "report " + q(examples / swept) +
        " --width 24 --height 16 --steps 8,64 --shadow-steps 4 --estimate-only --target-error 0.5");
    REQUIRE(e.status == 0);
    CHECK(contains(e.out, "(by the estimate; cost = samples)"));
    CHECK(contains(e.out, "timing: none (--estimate-only)"));
}

TEST_CASE("brume report bad input: a clear message, exit 2, no output file") {
    const fs::path csv = scratch() / "bad.csv", svg = scratch() / "bad.svg";
    const std::string outs = " --csv " + q(csv) + " --svg " + q(svg);
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        {"report " + q(examples / "noise.json") + " --backend metal" + outs, "metal"},
        {quick(outs, "64..8"), "--steps: the range 64..8 is inverted"},
        {quick(outs, "''"), "--steps: the range is empty"},
        {quick(outs, "8", "0..4"), "--shadow-steps: 0 is outside [1, 1024]"},
        {quick("--budget-ms 1e-9" + outs),
         "no setting runs within 1e-09 ms on native; the fastest is"},
        {quick("--target-error 1e-9" + outs),
         "no setting reaches a relative RMSE of 1e-09; the closest is "},
        {quick("--target-error 0.1 --budget-ms 3" + outs), "exclude each other"},
        {quick("--target-error -1" + outs), "--target-error: expected a positive number"},
        {quick("--csv /nonexistent-dir/r.csv"), "/nonexistent-dir/r.csv"},
        {quick("--svg /nonexistent-dir/r.svg"), "/nonexistent-dir/r.svg"},
        {"report", "a scene file is required"},
        {"report --kernels " + q(examples / "noise.json") + outs, "--kernels takes no scene file"},
        {quick("--kernel hg_phase" + outs), "--kernel belongs to --kernels"},
        {"report " + q(examples / "noise.json") + " " + q(examples / "fog.json") + outs,
         "--svg plots one scene"},
        {quick("--svg-dir /nonexistent-dir"),
         "/nonexistent-dir/" + fs::path(swept).stem().string() + ".svg"},
        {quick("--svg-dir " + q(scratch()) + outs), "--svg and --svg-dir exclude each other"},
        {"report " + q(examples / "noise.json") + " " + q(examples / "noise.json") + " --svg-dir " +
             q(scratch()),
         "--svg-dir: two scenes would write"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.args);
        const Run r = run_cli(c.args);
        CHECK(r.status == 2);
        CHECK(contains(r.err, c.message));
        CHECK_FALSE(fs::exists(csv));
        CHECK_FALSE(fs::exists(svg));
    }
}

#endif
