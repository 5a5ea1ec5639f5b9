// brume - the command-line tool: shader generation (codegen/) and conformance (conformance/).
//
//   brume glsl [--kernel NAME ...] [--target snippet|vulkan-compute|es-fragment] [-o FILE]
//   brume spirv [--kernel NAME ...] -o FILE
//   brume generate [--out-dir DIR] [--check]
//   brume list
//   brume check [--backend native,vulkan,gles] [--kernel NAME ...] [--csv FILE] [--batch N]
//               [--seed S] [--vulkan-device D] [--egl-platform P] [--skip-unavailable]
//               [--verbose]                          (when built with conformance/)
//   brume --help | --version
//
// Every output is validated in-process before it is written (glslang for GLSL, SPIRV-Tools
// for SPIR-V) and written through a temporary file and a rename. Errors go to stderr with
// exit status 2; `generate --check` exits with 1 when files are out of date.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <brume/codegen/generate.hpp>
#include <brume/codegen/ir.hpp>
#include <brume/codegen/library.hpp>
#include <brume/codegen/shader_tools.hpp>
#include <brume/io/file.hpp>
#if defined(BRUME_HAVE_CONFORMANCE)
#include <brume/conformance/check.hpp>
#endif

namespace fs = std::filesystem;
using namespace brume::codegen;

namespace {

constexpr int exit_error = 2;
constexpr int exit_out_of_date = 1;

/// Test hook: BRUME_CODEGEN_TEST_CORRUPT=1 damages each output just before its validation, so
/// that tests can watch the tool refuse to write it (tests/tools/test_cli.cpp).
bool corrupt_for_test() {
    const char* v = std::getenv("BRUME_CODEGEN_TEST_CORRUPT");
    return v != nullptr && std::string(v) == "1";
}

void emit(const std::string& path, const std::string& bytes) {
    if (path.empty() || path == "-") {
        std::cout << bytes;
        std::cout.flush();
        if (!std::cout) throw Error("cannot write to standard output");
        return;
    }
    brume::io::write_file(path, bytes);
}

std::string read_file(const fs::path& p, bool& found) {
    std::ifstream in(p, std::ios::binary);
    found = static_cast<bool>(in);
    std::ostringstream s;
    if (found) s << in.rdbuf();
    return s.str();
}

std::string ms(double seconds) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%8.1f ms", seconds * 1e3);
    return buf;
}

int run_glsl(const std::vector<std::string>& kernels, const std::string& target,
             const std::string& out) {
    if (target == "snippet") {
        Library lib = build_library(kernels);
        if (corrupt_for_test()) lib.glsl += "\nthis is not GLSL\n";
        std::string what;
        shader_tools::Check c = validate_library(lib, &what);
        if (!c.ok) throw Error("validation by " + what + " failed:\n" + c.log);
        emit(out, lib.glsl);
        return 0;
    }
    if (kernels.size() != 1)
        throw Error("--target " + target +
                    " needs exactly one --kernel; valid kernels: " + kernel_list());
    if (target == "vulkan-compute") {
        KernelModule km = build_kernel_module(kernels[0]);  // compiles and validates
        emit(out, km.compute_glsl);
        return 0;
    }
    const std::string text = kernel_es_fragment_glsl(kernels[0]);
    shader_tools::Check c = shader_tools::check_glsl_es(text, shader_tools::Stage::Fragment);
    if (!c.ok) throw Error("validation by glslang (GLSL ES 3.00) failed:\n" + c.log);
    emit(out, text);
    return 0;
}

int run_spirv(const std::vector<std::string>& kernels, const std::string& out) {
    std::vector<std::uint32_t> words = build_spirv(kernels);  // validated
    if (corrupt_for_test()) words[words.size() / 2] = 0xdeadbeefu;
    shader_tools::Check c = shader_tools::validate_spirv(words);
    if (!c.ok) throw Error("validation by spirv-val failed:\n" + c.log);
    brume::io::write_file(out, spirv_bytes(words));
    return 0;
}

int run_generate(const std::string& dir, bool check) {
    const auto t0 = std::chrono::steady_clock::now();
    Generated g = generate_shaders();
    const fs::path root(dir);
    std::set<std::string> expected;
    for (const GeneratedFile& f : g.files) expected.insert(f.path);

    if (check) {
        std::vector<std::string> stale;
        for (const GeneratedFile& f : g.files) {
            bool found = false;
            const std::string have = read_file(root / f.path, found);
            if (!found)
                stale.push_back(f.path + " (missing)");
            else if (have != f.bytes)
                stale.push_back(f.path + " (differs)");
        }
        if (fs::is_directory(root / "spirv"))
            for (const auto& e : fs::directory_iterator(root / "spirv"))
                if (!expected.count("spirv/" + e.path().filename().string()))
                    stale.push_back("spirv/" + e.path().filename().string() + " (not generated)");
        if (!stale.empty()) {
            std::cerr << "brume: " << dir << " is out of date:\n";
            for (const std::string& s : stale) std::cerr << "  " << s << "\n";
            std::cerr << "regenerate with: " << regenerate_command << "\n";
            return exit_out_of_date;
        }
        std::cout << "brume: " << dir << " is up to date (" << g.files.size() << " files)\n";
        return 0;
    }

    const auto tw = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(root / "spirv", ec);
    if (ec) throw Error("cannot create '" + (root / "spirv").string() + "': " + ec.message());
    std::size_t bytes = 0;
    for (const GeneratedFile& f : g.files) {
        brume::io::write_file(root / f.path, f.bytes);
        bytes += f.bytes.size();
    }
    for (const auto& e : fs::directory_iterator(root / "spirv"))
        if (e.path().extension() == ".spv" &&
            !expected.count("spirv/" + e.path().filename().string()))
            fs::remove(e.path());
    g.timings.emplace_back(
        "write " + std::to_string(g.files.size()) + " files",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count());

    for (const GeneratedFile& f : g.files)
        std::cout << "brume: wrote " << (root / f.path).string() << " (" << f.bytes.size()
                  << " bytes)\n";
    std::cout
        << "brume: every output validated (glslang GLSL ES 3.00 and Vulkan GLSL, spirv-val)\n";
    for (const auto& [step, seconds] : g.timings)
        std::cout << "brume: " << ms(seconds) << "  " << step << "\n";
    std::cout << "brume: "
              << ms(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
              << "  total (" << bytes << " bytes)\n";
    return 0;
}

#if defined(BRUME_HAVE_CONFORMANCE)
struct CheckArgs {
    std::vector<std::string> backends{"native", "vulkan", "gles"};
    std::vector<std::string> kernels;
    std::string csv;
    std::size_t batch = 1024;
    std::uint32_t seed = 1;
    std::string vulkan_device, egl_platform;
    bool skip_unavailable = false;
    bool verbose = false;
};

/// brume check: docs/conformance.md. Exit 0 all pass, 1 a kernel left its tolerance (or was
/// NOT CHECKED, or a backend could not run), 2 usage or I/O errors, 77 with --skip-unavailable
/// when a GPU backend has no device and nothing failed.
int run_check(const CheckArgs& a) {
    namespace bc = brume::conformance;
    bc::check_options o;
    o.native = o.vulkan = o.gles = false;
    for (const std::string& b : a.backends) {
        if (b == "native") o.native = true;
        if (b == "vulkan") o.vulkan = true;
        if (b == "gles") o.gles = true;
    }
    o.kernels = a.kernels;
    o.batch = a.batch;
    o.seed = a.seed;
    o.vulkan_device = a.vulkan_device;
    o.egl_platform = a.egl_platform;
    o.verbose = a.verbose;
    const auto t0 = std::chrono::steady_clock::now();
    const bc::check_result r = bc::run_check(o, a.verbose ? &std::cerr : nullptr);
    if (r.usage_error) {
        std::cerr << "brume: error: " << r.usage_message << "\n";
        return bc::exit_usage;
    }
    std::vector<std::string> lines;
    for (const auto& [backend, device] : r.devices)
        if (device.rfind("unavailable: ", 0) == 0) {
            lines.push_back("SKIPPED: " + backend + " " + device);
            std::cerr << lines.back() << "\n";
        }
    lines.push_back(
        "brume check: " +
        ms(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) +
        " total");
    bc::print_report(r, std::cout, lines);
    std::cout.flush();
    if (!a.csv.empty()) {
        try {
            brume::io::write_file(a.csv, bc::to_csv(r));
        } catch (const std::exception& e) {
            std::cerr << "brume: error: " << e.what() << "\n";
            return bc::exit_usage;
        }
    }
    const int rc = r.exit_code(a.skip_unavailable);
    if (rc == bc::exit_fail && r.failed() == 0)
        std::cerr << "brume: a requested GPU backend is unavailable (see Devices); pass "
                     "--skip-unavailable to exit with 77 instead\n";
    return rc;
}
#endif

int run_list() {
    Library lib = build_library();
    for (std::size_t i = 0; i < lib.kernels.size(); ++i) std::cout << lib.kernels[i] << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"brume: generates GLSL ES 3.00 and SPIR-V from brume's C++ kernels"};
    app.set_version_flag("--version", std::string("brume ") + BRUME_CODEGEN_VERSION);
    app.require_subcommand(1, 1);

    std::vector<std::string> glsl_kernels, spirv_kernels;
    std::string glsl_out, spirv_out, target = "snippet", out_dir = "shaders";
    bool check = false;

    CLI::App* glsl = app.add_subcommand(
        "glsl", "GLSL: the snippet library (default) or one kernel's full shader");
    glsl->add_option("-k,--kernel", glsl_kernels,
                     "kernel to emit (repeatable; default: the whole library)")
        ->delimiter(',');
    glsl->add_option(
            "--target", target,
            "snippet (GLSL ES 3.00 functions, no #version), vulkan-compute (#version 450 compute "
            "shader, one kernel) or es-fragment (#version 300 es fragment shader, one kernel)")
        ->check(CLI::IsMember({"snippet", "vulkan-compute", "es-fragment"}));
    glsl->add_option("-o,--output", glsl_out, "output file (default: standard output)");

    CLI::App* spirv =
        app.add_subcommand("spirv", "SPIR-V: compute entry points named after the kernels");
    spirv
        ->add_option("-k,--kernel", spirv_kernels,
                     "kernel to compile (repeatable; default: all, linked)")
        ->delimiter(',');
    spirv->add_option("-o,--output", spirv_out, "output .spv file")->required();

    CLI::App* gen = app.add_subcommand(
        "generate",
        "write (or --check) shaders/: brume.glsl, spirv/<kernel>.spv, README.md; prints timings");
    gen->add_option("-d,--out-dir", out_dir, "directory to write (default: shaders)");
    gen->add_flag("--check", check,
                  "compare with the files in --out-dir instead of writing; exit 1 if they differ");

    app.add_subcommand("list", "list the kernels");

#if defined(BRUME_HAVE_CONFORMANCE)
    CheckArgs check_args;
    CLI::App* chk = app.add_subcommand(
        "check",
        "kernel conformance: every kernel natively (double reference, float), on Vulkan and on "
        "GLES, judged against the GPU precision rules (docs/conformance.md)");
    chk->add_option("-b,--backend", check_args.backends,
                    "backends to run (comma-separated; default: native,vulkan,gles)")
        ->delimiter(',')
        ->check(CLI::IsMember({"native", "vulkan", "gles"}));
    chk->add_option("-k,--kernel", check_args.kernels,
                    "kernel to check (repeatable; default: every kernel of the registry)")
        ->delimiter(',');
    chk->add_option("--csv", check_args.csv, "also write one CSV row per kernel x backend here");
    chk->add_option("--batch", check_args.batch,
                    "inputs per kernel (default 1024; expensive kernels use a fraction)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
    chk->add_option("--seed", check_args.seed,
                    "seed of the random part of the batches (default 1)");
    chk->add_option("--vulkan-device", check_args.vulkan_device,
                    "Vulkan device: index or name substring (default: BRUME_VULKAN_DEVICE, else "
                    "automatic)");
    chk->add_option("--egl-platform", check_args.egl_platform,
                    "EGL platform: surfaceless, device, default, auto (default: "
                    "BRUME_EGL_PLATFORM, else auto)");
    chk->add_flag("--skip-unavailable", check_args.skip_unavailable,
                  "exit 77 (skipped) instead of 1 when a GPU backend has no device");
    chk->add_flag("-v,--verbose", check_args.verbose,
                  "worst input of every row, progress on stderr");
#endif

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : exit_error;
    }

    try {
        if (glsl->parsed()) return run_glsl(glsl_kernels, target, glsl_out);
        if (spirv->parsed()) return run_spirv(spirv_kernels, spirv_out);
        if (gen->parsed()) return run_generate(out_dir, check);
#if defined(BRUME_HAVE_CONFORMANCE)
        if (chk->parsed()) return run_check(check_args);
#endif
        return run_list();
    } catch (const std::exception& e) {
        std::cerr << "brume: error: " << e.what() << "\n";
        return exit_error;
    }
}
