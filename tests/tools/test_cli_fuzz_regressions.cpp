// The command-line fuzz target's seeds and findings (fuzz/seeds/cli/, fuzz/regressions/cli/)
// replayed through its body (fuzz/fuzz_cli_target.hpp) under the test suite's sanitizers.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <doctest/doctest.h>

#include "fuzz_cli_target.hpp"  // fuzz/

namespace {

namespace fs = std::filesystem;

int replay(const std::string& folder) {
    const fs::path dir = fs::path(BRUME_SOURCE_DIR) / "fuzz" / folder;
    if (!fs::is_directory(dir)) return 0;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::ostringstream sink;
    std::streambuf* const err = std::cerr.rdbuf(sink.rdbuf());
    for (const fs::path& p : files) {
        CAPTURE(p.string());
        std::ifstream in(p, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        const std::string b = s.str();
        CHECK_NOTHROW(
            brume_fuzz::cli_input(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()));
    }
    std::cerr.rdbuf(err);
    return int(files.size());
}

}  // namespace

TEST_CASE(
    "the command-line fuzz seeds and every input a fuzzer found parse or are refused, never "
    "crash") {
    CHECK(replay("seeds/cli") >= 3);
    replay("regressions/cli");
}
