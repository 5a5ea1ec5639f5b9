// The `brume` command run as a user runs it: subcommands, exit codes, stderr, file writes.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "brume/codegen/generate.hpp"

namespace fs = std::filesystem;

namespace {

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

/// A scratch directory for this process, removed at exit.
struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("brume_cli_test_" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

fs::path scratch() {
    static const Scratch s;
    return s.dir;
}

Run run_cli(const std::string& args, const std::string& env = "") {
    const fs::path out = scratch() / "stdout", err = scratch() / "stderr";
    const std::string cmd = env + " '" + std::string(BRUME_CLI_PATH) + "' " + args + " >'" +
                            out.string() + "' 2>'" + err.string() + "'";
    const int rc = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

}  // namespace

TEST_CASE("brume --help and --version") {
    Run h = run_cli("--help");
    CHECK(h.status == 0);
    CHECK(h.out.find("glsl") != std::string::npos);
    CHECK(h.out.find("spirv") != std::string::npos);
    CHECK(h.out.find("generate") != std::string::npos);
    Run v = run_cli("--version");
    CHECK(v.status == 0);
    CHECK(v.out == std::string("brume ") + BRUME_CODEGEN_VERSION + "\n");
    CHECK(run_cli("").status == 2);  // a subcommand is required
    CHECK(run_cli("frobnicate").status == 2);
}

TEST_CASE("brume glsl writes the validated snippet library, whole or per kernel") {
    Run all = run_cli("glsl");
    CHECK(all.status == 0);
    CHECK(all.out == brume::codegen::build_library().glsl);
    const fs::path file = scratch() / "subset.glsl";
    Run sub = run_cli("glsl --kernel hg_phase --kernel blackbody_rgb -o '" + file.string() + "'");
    CHECK(sub.status == 0);
    CHECK(sub.out.empty());
    CHECK(slurp(file) == brume::codegen::build_library({"hg_phase", "blackbody_rgb"}).glsl);
    Run comp = run_cli("glsl --target vulkan-compute --kernel planck");
    CHECK(comp.status == 0);
    CHECK(comp.out.rfind("#version 450", 0) == 0);
    Run frag = run_cli("glsl --target es-fragment --kernel planck");
    CHECK(frag.status == 0);
    CHECK(frag.out.rfind("#version 300 es", 0) == 0);
}

TEST_CASE("brume spirv writes a validated module") {
    const fs::path file = scratch() / "k.spv";
    Run r = run_cli("spirv --kernel hg_phase -o '" + file.string() + "'");
    CHECK(r.status == 0);
    CHECK(slurp(file) ==
          brume::codegen::spirv_bytes(brume::codegen::build_kernel_module("hg_phase").spirv));
    CHECK(run_cli("spirv --kernel hg_phase").status == 2);  // -o is required
}

TEST_CASE("errors go to stderr with exit code 2 and never leave a half-written file") {
    Run unknown = run_cli("glsl --kernel no_such_kernel");
    CHECK(unknown.status == 2);
    CHECK(unknown.out.empty());
    CHECK(unknown.err.find("unknown kernel 'no_such_kernel'") != std::string::npos);
    CHECK(unknown.err.find("hg_phase") != std::string::npos);  // the valid names are listed

    Run unwritable = run_cli("glsl -o /nonexistent-dir/x.glsl");
    CHECK(unwritable.status == 2);
    CHECK(unwritable.err.find("cannot write") != std::string::npos);

    // A validation failure (forced through the tool's test hook) keeps the previous file.
    const fs::path file = scratch() / "keep.glsl";
    { std::ofstream(file) << "previous contents\n"; }
    Run invalid = run_cli("glsl --kernel hg_phase -o '" + file.string() + "'",
                          "BRUME_CODEGEN_TEST_CORRUPT=1");
    CHECK(invalid.status == 2);
    CHECK(invalid.err.find("validation") != std::string::npos);
    CHECK(slurp(file) == "previous contents\n");
    Run invalid_spv =
        run_cli("spirv --kernel hg_phase -o '" + (scratch() / "never.spv").string() + "'",
                "BRUME_CODEGEN_TEST_CORRUPT=1");
    CHECK(invalid_spv.status == 2);
    CHECK_FALSE(fs::exists(scratch() / "never.spv"));
    for (const auto& e : fs::directory_iterator(scratch()))
        CHECK_MESSAGE(e.path().filename().string().find(".tmp-") == std::string::npos, e.path());
}

TEST_CASE("brume generate writes shaders/ and --check compares it") {
    const fs::path dir = scratch() / "shaders";
    Run gen = run_cli("generate --out-dir '" + dir.string() + "'");
    CHECK(gen.status == 0);
    CHECK(gen.out.find("wrote") != std::string::npos);
    CHECK(gen.out.find("glslang start-up") != std::string::npos);
    CHECK(gen.out.find(" ms ") != std::string::npos);
    CHECK(fs::exists(dir / "brume.glsl"));
    CHECK(fs::exists(dir / "README.md"));
    CHECK(fs::exists(dir / "spirv" / "hg_phase.spv"));
    CHECK(run_cli("generate --check --out-dir '" + dir.string() + "'").status == 0);
    { std::ofstream(dir / "brume.glsl", std::ios::app) << "// edited\n"; }
    Run stale = run_cli("generate --check --out-dir '" + dir.string() + "'");
    CHECK(stale.status == 1);
    CHECK(stale.err.find("brume.glsl (differs)") != std::string::npos);
    CHECK(stale.err.find("regenerate with") != std::string::npos);
}
