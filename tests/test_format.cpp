// The C++ sources are as .clang-format formats them: clang-format (Debian clang-format, installed
// by scripts/install-deps) finds nothing to change in any .cpp, .hpp or .h file of the
// repository. To format: `clang-format -i FILE...`.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = BRUME_SOURCE_DIR;

/// Every C++ source of the repository, outside build trees, .git and generated shaders.
std::vector<fs::path> sources() {
    std::vector<fs::path> out;
    for (auto it = fs::recursive_directory_iterator(source_dir);
         it != fs::recursive_directory_iterator(); ++it) {
        const std::string name = it->path().filename().string();
        if (it->is_directory() && it.depth() == 0 &&
            (name == "build" || name == ".git" || name == "shaders" ||
             name.rfind("build", 0) == 0)) {
            it.disable_recursion_pending();
            continue;
        }
        const std::string ext = it->path().extension().string();
        if (it->is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".h"))
            out.push_back(it->path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// Runs `command`, returning its exit status and its standard output and error.
int run(const std::string& command, std::string& output) {
    output.clear();
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    if (!p) return -1;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) output.append(buf, n);
    return ::pclose(p);
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("every C++ source is formatted as .clang-format says") {
    std::string version;
    REQUIRE_MESSAGE(
        run("clang-format --version", version) == 0,
        "clang-format is missing: scripts/install-deps installs it (Debian clang-format)");
    MESSAGE(version);
    const std::vector<fs::path> files = sources();
    CHECK(files.size() > 100);
    std::vector<std::string> unformatted;
    for (const fs::path& f : files) {
        std::string out;
        const int status = run("clang-format --style=file --dry-run --Werror " + quoted(f), out);
        if (status != 0) unformatted.push_back(fs::relative(f, source_dir).string());
    }
    std::string list;
    for (const std::string& f : unformatted) list += "\n  " + f;
    CHECK_MESSAGE(unformatted.empty(),
                  unformatted.size()
                      << " files differ from clang-format's output (clang-format -i them):"
                      << list);
}

TEST_CASE("the format check sees a file clang-format would change") {
    const fs::path dir = fs::temp_directory_path() / "brume-format-test";
    fs::create_directories(dir);
    fs::copy_file(source_dir / ".clang-format", dir / ".clang-format",
                  fs::copy_options::overwrite_existing);
    const fs::path bad = dir / "bad.cpp";
    {
        FILE* f = std::fopen(bad.c_str(), "w");
        REQUIRE(f);
        std::fputs("int   f( int x ){return x;}\n", f);
        std::fclose(f);
    }
    std::string out;
    CHECK(run("clang-format --style=file --dry-run --Werror " + quoted(bad), out) != 0);
    fs::remove_all(dir);
}
