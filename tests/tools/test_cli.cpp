// The `brume` command run as a user runs it: subcommands, exit codes, stderr, file writes.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "brume/codegen/generate.hpp"
#include "run_tool.hpp"

namespace fs = std::filesystem;

namespace {

const std::string& hg_phase_glsl() {
    static const std::string s = brume::codegen::build_library({"hg_phase"}).glsl;
    return s;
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

TEST_CASE("an unknown subcommand or option is named, with the valid ones") {
    Run sub = run_cli("frobnicate");
    CHECK(sub.status == 2);
    CHECK(contains(sub.err, "unknown subcommand 'frobnicate'"));
    CHECK(contains(sub.err, "valid subcommands: glsl, spirv, generate, list"));
    Run opt = run_cli("glsl --frobnicate");
    CHECK(opt.status == 2);
    CHECK(contains(opt.err, "unknown option '--frobnicate' for 'brume glsl'"));
    CHECK(contains(opt.err, "-k/--kernel, --target, -o/--output"));
    Run top = run_cli("--frobnicate");
    CHECK(top.status == 2);
    CHECK(contains(top.err, "unknown option '--frobnicate' for 'brume'"));
    CHECK(contains(top.err, "subcommands: glsl, spirv"));
    Run none = run_cli("");
    CHECK(none.status == 2);
    CHECK(contains(none.err, "'brume' needs a subcommand: glsl, spirv, generate, list"));
    Run positional = run_cli("list extra");
    CHECK(positional.status == 2);
    CHECK(contains(positional.err, "unexpected argument 'extra'"));
    Run bad_value = run_cli("glsl --target nope");
    CHECK(bad_value.status == 2);
    CHECK(contains(bad_value.err, "nope not in {snippet,vulkan-compute,es-fragment}"));
#ifdef BRUME_SCENES_PATH
    Run scenes = run_shell("\"$cli\" --frobnicate", BRUME_SCENES_PATH);
    CHECK(scenes.status == 2);
    CHECK(contains(scenes.err, "unknown option '--frobnicate' for 'brume-scenes'"));
    CHECK(contains(scenes.err, "--out-dir"));
#endif
}

TEST_CASE("an empty output path is an error, not standard output") {
    for (const std::string args :
         {"glsl -o ''", "spirv -k hg_phase -o ''", "generate --out-dir ''"}) {
        Run r = run_cli(args);
        CHECK_MESSAGE(r.status == 2, args);
        CHECK_MESSAGE(contains(r.err, "the path is empty"), args);
        CHECK_MESSAGE(r.out.empty(), args);
    }
    Run no_value = run_cli("glsl --output=");  // CLI11: an option without its value
    CHECK(no_value.status == 2);
    CHECK(contains(no_value.err, "--output"));
    CHECK(no_value.out.empty());
#ifdef BRUME_SCENES_PATH
    Run scenes = run_shell("\"$cli\" --out-dir ''", BRUME_SCENES_PATH);
    CHECK(scenes.status == 2);
    CHECK(contains(scenes.err, "--out-dir: the path is empty"));
#endif
}

TEST_CASE("-o /dev/stdout and -o - print to standard output, a file or a pipe") {
    Run to_file = run_cli("glsl -k hg_phase -o /dev/stdout");
    CHECK(to_file.status == 0);
    CHECK(to_file.out == hg_phase_glsl());
    Run dash = run_cli("glsl -k hg_phase -o -");
    CHECK(dash.status == 0);
    CHECK(dash.out == hg_phase_glsl());
    Run piped = run_shell("\"$cli\" glsl -k hg_phase -o /dev/stdout | cat");
    CHECK(piped.status == 0);
    CHECK(piped.out == hg_phase_glsl());
    struct stat st {};
    REQUIRE(::lstat("/dev/stdout", &st) == 0);
    CHECK(S_ISLNK(st.st_mode));  // the device link is still there
}

TEST_CASE("-o through a symbolic link writes its target, keeps the link and the mode") {
    const fs::path target = scratch() / "target.glsl", link = scratch() / "link.glsl";
    { std::ofstream(target) << "old\n"; }
    REQUIRE(::chmod(target.c_str(), 0640) == 0);
    fs::create_symlink(target.filename(), link);
    Run r = run_cli("glsl -k hg_phase -o " + q(link));
    CHECK(r.status == 0);
    CHECK(fs::is_symlink(link));
    CHECK(slurp(target) == hg_phase_glsl());
    CHECK(mode_of(target) == 0640);
    fs::remove(link);
    fs::remove(target);
}

TEST_CASE("-o a FIFO writes to its reader") {
    const fs::path fifo = scratch() / "fifo", got = scratch() / "from_fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    Run r = run_shell("cat " + q(fifo) + " >" + q(got) + " & \"$cli\" glsl -k hg_phase -o " +
                      q(fifo) + "; rc=$?; wait; exit $rc");
    CHECK(r.status == 0);
    CHECK(slurp(got) == hg_phase_glsl());
    struct stat st {};
    REQUIRE(::lstat(fifo.c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
    fs::remove(fifo);
    fs::remove(got);
}

TEST_CASE("a read-only output file is refused and left as it was") {
    const fs::path ro = scratch() / "readonly.glsl";
    { std::ofstream(ro) << "keep\n"; }
    REQUIRE(::chmod(ro.c_str(), 0444) == 0);
    Run r = run_cli("glsl -k hg_phase -o " + q(ro));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "cannot write '" + ro.string() + "'"));
    CHECK(contains(r.err, "read-only (mode 0444)"));
    CHECK(slurp(ro) == "keep\n");
    CHECK(mode_of(ro) == 0444);
    Run spv = run_cli("spirv -k hg_phase -o " + q(ro));
    CHECK(spv.status == 2);
    CHECK(slurp(ro) == "keep\n");
    fs::remove(ro);
}

TEST_CASE("brume check refuses an unwritable --csv before it runs the check") {
    if (!contains(run_cli("--help").out, "check")) return;  // built without conformance/
    const fs::path ro = scratch() / "readonly.csv";
    { std::ofstream(ro) << "keep\n"; }
    REQUIRE(::chmod(ro.c_str(), 0444) == 0);
    for (const fs::path& csv : {scratch() / "no-such-dir" / "x.csv", ro}) {
        Run r = run_cli("check --backend native --kernel hg_phase --csv " + q(csv));
        CHECK_MESSAGE(r.status == 2, csv);
        CHECK_MESSAGE(contains(r.err, "--csv: cannot write '" + csv.string() + "'"), r.err);
        CHECK_MESSAGE(r.out.empty(), r.out);  // no report: the check did not run
    }
    CHECK(slurp(ro) == "keep\n");
    Run empty = run_cli("check --backend native --kernel hg_phase --csv ''");
    CHECK(empty.status == 2);
    CHECK(contains(empty.err, "--csv: the path is empty"));
    const fs::path ok = scratch() / "ok.csv";
    Run good = run_cli("check --backend native --kernel hg_phase --csv " + q(ok));
    CHECK(good.status == 0);
    CHECK(contains(slurp(ok), "hg_phase"));
    fs::remove(ro);
    fs::remove(ok);
}
