// The conformance check judges what it should: a kernel without an adapter fails as NOT
// CHECKED, wrong results fail (perturbed outputs, a different kernel's outputs, a mutated
// shader on the GPU), right results pass; the report, the CSV and the exit codes.
#include <doctest/doctest.h>

#include "gpu_test.hpp"  // tests/runtime

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/shader_tools.hpp"
#include "brume/conformance/check.hpp"

namespace fs = std::filesystem;
using namespace brume::conformance;

namespace {

constexpr std::size_t small_batch = BRUME_CONFORMANCE_BATCH / 4;

const adapter& get(const std::string& name) {
    const adapter* a = find_adapter(adapters(), name);
    REQUIRE_MESSAGE(a != nullptr, name);
    return *a;
}

// The GPU contexts: one gpu::session per path and process, a missing device a skip (77).
using brume::gpu::test::gles;
using brume::gpu::test::vulkan;

/// Replaces the first `from` by `to`; the text must contain it.
std::string mutate(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

struct Run {
    int status = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

fs::path scratch() {
    static const fs::path dir = [] {
        fs::path d =
            fs::temp_directory_path() / ("brume_conformance_test_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

Run run_cli(const std::string& args) {
    const fs::path out = scratch() / "stdout", err = scratch() / "stderr";
    const std::string cmd = "'" + std::string(BRUME_CLI_PATH) + "' " + args + " >'" + out.string() +
                            "' 2>'" + err.string() + "'";
    const int rc = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

std::string last_line(const std::string& s) {
    std::string t = s;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    const std::size_t nl = t.rfind('\n');
    return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace

TEST_CASE("a kernel without an adapter is NOT CHECKED and fails the check") {
    std::vector<adapter> reduced;
    for (const adapter& a : adapters())
        if (a.kernel != "hg_phase") reduced.push_back(a);
    check_options o;
    o.kernels = {"hg_phase", "extinction"};
    o.vulkan = o.gles = false;
    o.batch = small_batch;
    o.adapter_list = &reduced;
    const check_result r = run_check(o);
    REQUIRE(r.rows.size() == 2);
    CHECK(r.rows[0].kernel == "hg_phase");
    CHECK(r.rows[0].status == row_status::not_checked);
    CHECK(std::string(to_string(r.rows[0].status)) == "NOT CHECKED");
    CHECK(r.rows[1].status == row_status::pass);
    CHECK(r.failed() == 1);
    CHECK(r.exit_code(false) == exit_fail);
    CHECK(r.exit_code(true) == exit_fail);  // a skip never hides a failure
    std::ostringstream report;
    print_report(r, report);
    CHECK(report.str().find("NOT CHECKED") != std::string::npos);
    CHECK(last_line(report.str()) == "1 passed, 1 failed");
}

TEST_CASE("native float passes every adapted kernel, and 1e-3 relative error fails every one") {
    for (const adapter& a : adapters()) {
        INFO(a.kernel);
        const prepared_kernel k = prepare_kernel(a, small_batch, 1);
        const std::vector<double> f = run_native_float(k);
        const judgement ok = judge(k, f);
        CHECK(ok.pass());
        CHECK(ok.judged > 0);
        // A wrong constant or formula of 0.1 % somewhere: caught on every kernel.
        std::vector<double> off = f;
        for (double& x : off) x = x * (1 + 1e-3) + 1e-3 * (x == 0);
        CHECK_FALSE(judge(k, off).pass());
        // One output pushed just beyond its bound: caught.
        std::vector<double> one = f;
        std::size_t i = 0;
        while (i < k.judged.size() && k.judged[i] != -1) ++i;
        REQUIRE(i < k.judged.size());
        double pushed = k.reference[i] + 1.01 * k.bound[i];
        while (!(std::fabs(pushed - k.reference[i]) > k.bound[i]))
            pushed = std::nextafter(pushed, HUGE_VAL);  // the bound may be below 1 ulp of double
        one[i] = pushed;
        const judgement j = judge(k, one);
        CHECK(j.failures == 1);
        CHECK(j.worst_record == i / k.n_out);
    }
}

TEST_CASE("another kernel's results fail (same interface, different formula)") {
    // optical_depth = sigma_t * distance and extinction = sigma_a + sigma_s both take two floats.
    const prepared_kernel depth = prepare_kernel(get("optical_depth"), small_batch, 1);
    prepared_kernel as_extinction = depth;
    as_extinction.source = &get("extinction");
    CHECK_FALSE(judge(depth, run_native_float(as_extinction)).pass());
    // hg_phase against the isotropic limit it tends to at g = 0.
    const prepared_kernel hg = prepare_kernel(get("hg_phase"), small_batch, 1);
    std::vector<double> iso(hg.reference.size(), 1.0 / (4 * 3.14159265358979323846));
    CHECK_FALSE(judge(hg, iso).pass());
}

TEST_CASE("vulkan: the kernels pass, another kernel's module and a mutated shader fail") {
    brume::gpu::vulkan_context& vk = vulkan();
    const prepared_kernel t = prepare_kernel(get("transmittance"), small_batch, 1);
    CHECK(judge(t, run_vulkan(vk, t)).pass());
    // The SPIR-V of a different kernel with the same interface.
    const prepared_kernel depth = prepare_kernel(get("optical_depth"), small_batch, 1);
    const brume::codegen::KernelModule ext = brume::codegen::build_kernel_module("extinction");
    CHECK_FALSE(judge(depth, run_vulkan(vk, depth, &ext.spirv, "extinction")).pass());
    // transmittance with exp replaced by exp2 in its compute shader: a one-token formula error.
    const std::string bad = mutate(t.module.compute.glsl, "exp(", "exp2(");
    std::vector<std::uint32_t> words;
    std::string log;
    REQUIRE(brume::codegen::shader_tools::compile_spirv(
        bad, brume::codegen::shader_tools::Stage::Compute, "transmittance", words, log));
    const judgement j = judge(t, run_vulkan(vk, t, &words));
    CHECK_FALSE(j.pass());
    MESSAGE("exp -> exp2 in transmittance: " << j.failures << " of " << j.judged
                                             << " outputs fail");
    // One result off by 1e-5 relative (about 80 ulp), the others as the GPU computed them.
    std::vector<double> got = run_vulkan(vk, t);
    got[1] = t.reference[1] * (1 + 1e-5) + 1e-30;
    CHECK(judge(t, got).failures == 1);
}

TEST_CASE("gles: the kernels pass, a mutated shader fails") {
    brume::gpu::gles_context& gl = gles();
    const prepared_kernel t = prepare_kernel(get("transmittance"), small_batch, 1);
    CHECK(judge(t, run_gles(gl, t)).pass());
    const std::string bad = mutate(t.module.es_fragment.glsl, "exp(", "exp2(");
    CHECK_FALSE(judge(t, run_gles(gl, t, &bad)).pass());
    // A kernel with 3 outputs, 12 inputs in 3 textures.
    const prepared_kernel box = prepare_kernel(get("intersect_box"), small_batch, 1);
    CHECK(judge(box, run_gles(gl, box)).pass());
}

TEST_CASE("ulp distances count flush-to-zero floats, relative errors have a floor") {
    CHECK(ulp_distance(1.0, 1.0) == 0);
    CHECK(ulp_distance(std::nextafter(1.0f, 2.0f), 1.0) == 1);
    CHECK(ulp_distance(-0.0, 0.0) == 0);
    CHECK(ulp_distance(1e-40, 0.0) == 0);  // a flushed subnormal is no error in ulps
    CHECK(ulp_distance(std::numeric_limits<float>::min(), 0.0) == 1);
    CHECK(std::isinf(ulp_distance(std::nan(""), 1.0)));
    CHECK(relative_floor_scale == 1e-6);
}

TEST_CASE("the report ends with the summary line and the CSV has one row per kernel x backend") {
    check_options o;
    o.kernels = {"hg_phase", "extinction"};
    o.vulkan = o.gles = false;
    o.batch = small_batch;
    const check_result r = run_check(o);
    CHECK(r.exit_code(false) == exit_pass);
    std::ostringstream report;
    print_report(r, report);
    const std::string s = report.str();
    CHECK(s.find("kernel") == 0);
    CHECK(s.find("max ulp") != std::string::npos);
    CHECK(s.find("Devices:") != std::string::npos);
    CHECK(last_line(s) == "2 passed, 0 failed");
    const std::string csv = to_csv(r);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
    CHECK(csv.rfind("kernel,backend,device,status,", 0) == 0);
    CHECK(csv.find("\nhg_phase,native-f32,") != std::string::npos);
}

TEST_CASE("brume check: exit codes, CSV written atomically") {
    const fs::path csv = scratch() / "check.csv";
    Run ok = run_cli("check --backend native --kernel hg_phase,extinction --batch 64 --csv '" +
                     csv.string() + "'");
    CHECK(ok.status == 0);
    CHECK(last_line(ok.out) == "2 passed, 0 failed");  // the summary, alone, last
    CHECK(slurp(csv).find("extinction,native-f32,") != std::string::npos);
    for (const auto& e : fs::directory_iterator(scratch()))
        CHECK_MESSAGE(e.path().filename().string().find(".tmp-") == std::string::npos,
                      e.path());  // no temporary left behind

    CHECK(run_cli("check --backend bogus").status == 2);
    const Run unknown = run_cli("check --backend native --kernel no_such_kernel");
    CHECK(unknown.status == 2);
    CHECK(unknown.err.find("hg_phase") != std::string::npos);  // the valid names are listed
    CHECK(
        run_cli("check --backend native --kernel hg_phase --batch 16 --csv /nonexistent/dir/x.csv")
            .status == 2);
    CHECK(run_cli("check --batch 0").status == 2);
}
