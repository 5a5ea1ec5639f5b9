// Helpers of the scene tests: scratch files and the text of an expected error.
#pragma once

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <brume/scene_io/load.hpp>

namespace scene_test {

namespace fs = std::filesystem;

/// A scratch folder of its own for each test case (named by `name`), emptied first.
inline fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(BRUME_SCENE_TEST_OUT) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline void write_bytes(const fs::path& file, const std::vector<unsigned char>& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

inline void write_text(const fs::path& file, const std::string& text) {
    write_bytes(file, std::vector<unsigned char>(text.begin(), text.end()));
}

/// The message of the exception `f` throws, or "" when it throws none.
template <class E>
std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "";
}

/// The load_error message of parsing `json` (relative files from `dir`), "" when it loads.
inline std::string load_error_of(const std::string& json,
                                 const fs::path& dir = fs::current_path()) {
    return error_of<brume::scene_io::load_error>(
        [&] { (void)brume::scene_io::parse_scene(json, dir, "t.json"); });
}

/// A minimal valid scene with `extra` members added to the top-level object (", ..." text).
inline std::string minimal(const std::string& extra = "",
                           const std::string& medium = R"({"type": "homogeneous"})") {
    return R"({"brume_scene": 1, "medium": )" + medium + extra + "}";
}

}  // namespace scene_test
