// run_tool.hpp - the tools run as a user runs them, for tests/tools/test_*.cpp: a command
// line in a shell, its exit status, stdout and stderr; a scratch directory per process.
#pragma once

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace tool_test {

struct Run {
    int status = -1;
    std::string out, err;
};

inline std::string slurp(const fs::path& p) {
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

inline fs::path scratch() {
    static const Scratch s;
    return s.dir;
}

/// Runs `shell` (a command line around the tool, which is $cli) with stdout and stderr
/// captured in files.
inline Run run_shell(const std::string& shell, const std::string& program = BRUME_CLI_PATH) {
    const fs::path out = scratch() / "stdout", err = scratch() / "stderr";
    const std::string cmd = "cli='" + program + "'; { " + shell + " ; } >'" + out.string() +
                            "' 2>'" + err.string() + "'";
    const int rc = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

inline Run run_cli(const std::string& args, const std::string& env = "") {
    return run_shell(env + " \"$cli\" " + args);
}

inline std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

inline bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

inline mode_t mode_of(const fs::path& p) {
    struct stat st {};
    REQUIRE(::stat(p.c_str(), &st) == 0);
    return st.st_mode & 07777;
}

}  // namespace tool_test

using namespace tool_test;
