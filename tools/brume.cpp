// brume - the command-line tool: shader generation (codegen/) and conformance (conformance/).
//
//   brume glsl [--kernel NAME ...] [--target snippet|vulkan-compute|es-fragment] [-o FILE]
//   brume glsl SCENE.json [--fragment-only] [-o FILE]      (a scene's WebGL2 program)
//   brume spirv [--kernel NAME ...] -o FILE
//   brume spirv SCENE.json -o FILE                          (a scene's compute module)
//   brume render SCENE.json [--backend native|vulkan|gles] -o OUT.png|OUT.pfm
//                [--width W --height H] [--threads N] [--progress] [--marched]
//   brume report SCENE.json ... [--backend native|vulkan|gles|all] [--csv F] [--svg F]
//                [--budget-ms T | --target-error E] [--estimate-only]   (docs/report.md)
//   brume web SCENE.json -o DIR [--force] [--width W --height H] [--tweakable PATH ...]
//                                                        (a scene's WebGL2 page, docs/web.md)
//   brume generate [--out-dir DIR] [--check]
//   brume embed --out-dir D --header H --namespace NS [--format F]... [--scene S]...
//               [--set NAME --kernel K...]             (brume_add_shaders; embed_command.cpp)
//   brume list
//   brume check [--backend native,vulkan,gles] [--kernel NAME ...] [--csv FILE] [--batch N]
//               [--seed S] [--vulkan-device D] [--egl-platform P] [--skip-unavailable]
//               [--verbose]                          (when built with conformance/)
//   brume --help | --version
//
// Every output is validated in-process before it is written (glslang for GLSL, SPIRV-Tools
// for SPIR-V) and written with brume::io::write_file: a file is replaced whole or not at all
// (through a temporary file and a rename, keeping its mode; a symbolic link is followed), and
// standard output (`-o -`, `-o /dev/stdout`), FIFOs and devices are written directly. Errors
// go to stderr with exit status 2, naming what was wrong and what is allowed; `generate
// --check` exits with 1 when files are out of date.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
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

#include "cli.hpp"
#include "embed_command.hpp"
#if defined(BRUME_HAVE_SCENES)
#include <brume/scene_io/schema_doc.hpp>

#include "report_command.hpp"
#include "scene_commands.hpp"
#include "web_command.hpp"
#endif

namespace fs = std::filesystem;
using namespace brume::codegen;

namespace {

using brume::tools::add_any_grid_path_flag;
using brume::tools::exit_usage;
using brume::tools::non_empty_path;
constexpr int exit_out_of_date = 1;

/// Test hook: BRUME_CODEGEN_TEST_CORRUPT=1 damages each output just before its validation, so
/// that tests can watch the tool refuse to write it (tests/tools/test_cli.cpp).
bool corrupt_for_test() {
    const char* v = std::getenv("BRUME_CODEGEN_TEST_CORRUPT");
    return v != nullptr && std::string(v) == "1";
}

/// Writes an output: `-` (the default of glsl) is standard output.
void emit(const std::string& path, const std::string& bytes) {
    if (path == "-") {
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
        emit(out, km.compute.glsl);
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
    emit(out, spirv_bytes(words));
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
    if (!a.csv.empty() && a.csv != "-") {
        // Before the check, which takes seconds to minutes: an unwritable --csv fails now.
        try {
            brume::io::check_writable(a.csv);
        } catch (const std::exception& e) {
            std::cerr << "brume: error: --csv: " << e.what() << "\n";
            return exit_usage;
        }
    }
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
            emit(a.csv, bc::to_csv(r));
        } catch (const std::exception& e) {
            std::cerr << "brume: error: --csv: " << e.what() << "\n";
            return exit_usage;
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

/// One subcommand: its options, registered on `app`, and what runs it once they are parsed.
/// A new subcommand is one more add_* function below and one line in main().
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

Command add_glsl(CLI::App& app) {
    struct Args {
        std::vector<std::string> kernels;
        std::string target = "snippet", out = "-";
        std::string scene;
        bool fragment_only = false;
        bool any_grid_path = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "glsl",
        "GLSL: the snippet library (default), one kernel's full shader, or a scene "
        "file's WebGL2 program");
#if defined(BRUME_HAVE_SCENES)
    c->add_option("scene", a->scene,
                  "a scene file (docs/scenes.md): print its WebGL2 program (vertex and fragment "
                  "shader) instead")
        ->check(non_empty_path);
    c->add_flag("--fragment-only", a->fragment_only, "with a scene: the fragment shader alone");
    add_any_grid_path_flag(c, a->any_grid_path);
#endif
    c->add_option("-k,--kernel", a->kernels,
                  "kernel to emit (repeatable; default: the whole library)")
        ->delimiter(',');
    c->add_option(
         "--target", a->target,
         "snippet (GLSL ES 3.00 functions, no #version), vulkan-compute (#version 450 compute "
         "shader, one kernel) or es-fragment (#version 300 es fragment shader, one kernel)")
        ->check(CLI::IsMember({"snippet", "vulkan-compute", "es-fragment"}));
    c->add_option("-o,--output", a->out, "output file (default: -, standard output)")
        ->check(non_empty_path);
    return {c, [a, c] {
#if defined(BRUME_HAVE_SCENES)
                if (!a->scene.empty()) {
                    if (!a->kernels.empty() || c->count("--target") > 0)
                        throw Error(
                            "a scene file takes no --kernel or --target (its program is one "
                            "WebGL2 fragment shader; --fragment-only prints it alone)");
                    return brume::tools::run_glsl_scene(
                        {a->scene, a->fragment_only, a->out, a->any_grid_path});
                }
                if (a->fragment_only) throw Error("--fragment-only needs a scene file");
#endif
                return run_glsl(a->kernels, a->target, a->out);
            }};
}

Command add_spirv(CLI::App& app) {
    struct Args {
        std::vector<std::string> kernels;
        std::string out;
        std::string scene;
        bool any_grid_path = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "spirv", "SPIR-V: compute entry points named after the kernels, or a scene's module");
#if defined(BRUME_HAVE_SCENES)
    c->add_option("scene", a->scene,
                  "a scene file (docs/scenes.md): its Vulkan compute module instead (one "
                  "invocation per pixel)")
        ->check(non_empty_path);
    add_any_grid_path_flag(c, a->any_grid_path);
#endif
    c->add_option("-k,--kernel", a->kernels, "kernel to compile (repeatable; default: all, linked)")
        ->delimiter(',');
    c->add_option("-o,--output", a->out, "output .spv file (- for standard output)")
        ->required()
        ->check(non_empty_path);
    return {c, [a] {
#if defined(BRUME_HAVE_SCENES)
                if (!a->scene.empty()) {
                    if (!a->kernels.empty()) throw Error("a scene file takes no --kernel");
                    return brume::tools::run_spirv_scene(a->scene, a->out, a->any_grid_path);
                }
#endif
                return run_spirv(a->kernels, a->out);
            }};
}

Command add_generate(CLI::App& app) {
    struct Args {
        std::string out_dir = "shaders";
        bool check = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "generate",
        "write (or --check) shaders/: brume.glsl, spirv/<kernel>.spv, README.md; prints timings");
    c->add_option("-d,--out-dir", a->out_dir, "directory to write (default: shaders)")
        ->check(non_empty_path);
    c->add_flag("--check", a->check,
                "compare with the files in --out-dir instead of writing; exit 1 if they differ");
    return {c, [a] { return run_generate(a->out_dir, a->check); }};
}

#if defined(BRUME_HAVE_SCENES)
/// docs/scenes.md's key tables, generated from the scene schema (brume/scene_schema.hpp).
int run_docs(const std::string& file, bool check) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error("cannot read " + file + " (run from the repository root, or pass --file)");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string now = text.str(), updated = brume::scene_io::update_scene_doc(now);
    if (check) {
        if (updated == now) {
            std::cout << "brume docs: " << file << " is current\n";
            return 0;
        }
        std::cerr << "brume docs: the key tables of " << file << " differ from the scene schema\n"
                  << "regenerate with: brume docs\n";
        return 1;
    }
    if (updated != now) brume::io::write_file(file, updated);
    std::cout << "brume docs: " << file << (updated == now ? " was current" : " updated") << "\n";
    return 0;
}

Command add_docs(CLI::App& app) {
    struct Args {
        std::string file = "docs/scenes.md";
        bool check = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "docs", "write (or --check) the key tables of docs/scenes.md from the scene schema");
    c->add_option("-f,--file", a->file, "the file (default: docs/scenes.md)")
        ->check(non_empty_path);
    c->add_flag("--check", a->check, "compare instead of writing; exit 1 if the tables differ");
    return {c, [a] { return run_docs(a->file, a->check); }};
}
#endif

Command add_list(CLI::App& app) {
    return {app.add_subcommand("list", "list the kernels"), [] { return run_list(); }};
}

#if defined(BRUME_HAVE_CONFORMANCE)
Command add_check(CLI::App& app) {
    auto a = std::make_shared<CheckArgs>();
    CLI::App* c = app.add_subcommand(
        "check",
        "kernel conformance: every kernel natively (double reference, float), on Vulkan and on "
        "GLES, judged against the GPU precision rules (docs/conformance.md)");
    c->add_option("-b,--backend", a->backends,
                  "backends to run (comma-separated; default: native,vulkan,gles)")
        ->delimiter(',')
        ->check(CLI::IsMember({"native", "vulkan", "gles"}));
    c->add_option("-k,--kernel", a->kernels,
                  "kernel to check (repeatable; default: every kernel of the registry)")
        ->delimiter(',');
    c->add_option("--csv", a->csv,
                  "also write one CSV row per kernel x backend here (- for standard output); "
                  "checked for writability before the check runs")
        ->check(non_empty_path);
    c->add_option("--batch", a->batch,
                  "inputs per kernel (default 1024; expensive kernels use a fraction)")
        ->check(brume::tools::integer_in(1, 1 << 20));
    c->add_option("--seed", a->seed, "seed of the random part of the batches (default 1)");
    c->add_option("--vulkan-device", a->vulkan_device,
                  "Vulkan device: index or name substring (default: BRUME_VULKAN_DEVICE, else "
                  "automatic)");
    c->add_option("--egl-platform", a->egl_platform,
                  "EGL platform: surfaceless, device, default, auto (default: "
                  "BRUME_EGL_PLATFORM, else auto)");
    c->add_flag("--skip-unavailable", a->skip_unavailable,
                "exit 77 (skipped) instead of 1 when a GPU backend has no device");
    c->add_flag("-v,--verbose", a->verbose, "worst input of every row, progress on stderr");
    return {c, [a] { return run_check(*a); }};
}

#endif

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"brume: generates GLSL ES 3.00 and SPIR-V from brume's C++ kernels", "brume"};
    app.set_version_flag("--version", std::string("brume ") + BRUME_CODEGEN_VERSION);
    app.require_subcommand(1, 1);

    const std::vector<Command> commands = {
        add_glsl(app),
        add_spirv(app),
        add_generate(app),
        add_list(app),
#if defined(BRUME_HAVE_CONFORMANCE)
        add_check(app),
#endif
        [&app] {
            brume::tools::embed_command e = brume::tools::add_embed(app);
            return Command{e.app, e.run};
        }(),
#if defined(BRUME_HAVE_SCENES)
        [&app] {
            brume::tools::render_command r = brume::tools::add_render(app);
            return Command{r.app, r.run};
        }(),
        [&app] {
            brume::tools::report_command r = brume::tools::add_report(app);
            return Command{r.app, r.run};
        }(),
        [&app] {
            brume::tools::web_command w = brume::tools::add_web(app);
            return Command{w.app, w.run};
        }(),
        add_docs(app),
#endif
    };

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return brume::tools::report_parse_error(app, e);
    }

    try {
        for (const Command& c : commands)
            if (c.app->parsed()) return c.run();
        std::cerr << "brume: error: no subcommand\n";
        return exit_usage;
    } catch (const std::exception& e) {
        std::cerr << "brume: error: " << e.what() << "\n";
        return exit_usage;
    }
}
