// brume::io::write_file: output files are replaced whole or not at all.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <brume/io/file.hpp>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A scratch directory for one test case, removed afterwards.
struct Scratch {
    fs::path dir;
    explicit Scratch(const std::string& name)
        : dir(fs::temp_directory_path() /
              ("brume_io_test_" + std::to_string(::getpid()) + "_" + name)) {
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

int entries(const fs::path& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace

TEST_CASE("write_file creates and replaces a file and leaves no temporary behind") {
    Scratch s("replace");
    brume::io::write_file(s.dir / "a.bin", "first");
    CHECK(slurp(s.dir / "a.bin") == "first");
    brume::io::write_file(s.dir / "a.bin", "second, longer");
    CHECK(slurp(s.dir / "a.bin") == "second, longer");
    brume::io::write_file(s.dir / "a.bin", "");
    CHECK(slurp(s.dir / "a.bin").empty());
    CHECK(entries(s.dir) == 1);
}

TEST_CASE("write_file names the path when the directory does not exist") {
    Scratch s("missing");
    const fs::path p = s.dir / "no-such-dir" / "b.bin";
    try {
        brume::io::write_file(p, "x");
        FAIL("no error");
    } catch (const brume::io::error& e) {
        CHECK(std::string(e.what()).find(p.string()) != std::string::npos);
    }
    CHECK(entries(s.dir) == 0);
}
