// Hostile and careless scene files: no crash, no hang, no unbounded read, no file from outside
// the scene's folder, and every message short and naming the JSON path (docs/security.md).
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "scene_test.hpp"

namespace io = brume::scene_io;
namespace sc = brume::scenes;
using namespace scene_test;

namespace {

std::string load_file_error(const fs::path& file, io::load_options o = {}) {
    return error_of<io::load_error>([&] { (void)io::load_scene(file, o); });
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

std::string grid_scene(const std::string& file, const std::string& extra = "") {
    return minimal("", R"({"type": "grid", "file": )" + file +
                           R"(, "format": "raw", "voxel_type": "u8", "dimensions": [2, 1, 1])" +
                           extra + "}");
}

}  // namespace

TEST_CASE("JSON nested without end is refused at a depth limit, naming the path, not a crash") {
    for (const char* open : {"[", "{\"a\":"}) {
        CAPTURE(open);
        std::string deep = R"({"brume_scene": 1, "medium": )";
        std::string close;
        for (int k = 0; k < 100000; ++k) {
            deep += open;
            close += open[0] == '[' ? "]" : "}";
        }
        const std::string e = load_error_of(deep + "0" + close + "}");
        CHECK(contains(e, "t.json: medium"));
        CHECK(contains(e, "nested deeper than " + std::to_string(io::max_json_depth) + " levels"));
        CHECK(e.size() < 400);
    }
    // Within the limit the loader's own error comes instead.
    CHECK(contains(load_error_of(minimal(R"(, "image": [[[[1]]]])")),
                   "t.json: image: expected an object"));
}

TEST_CASE("a message quotes at most a short, escaped prefix of any input value") {
    const std::string huge(1 << 20, 'x');
    const std::string e = load_error_of(minimal("", R"({"type": ")" + huge + R"("})"));
    CHECK(contains(e, "t.json: medium.type: 'xxxx"));
    CHECK(contains(e, "'... (1048576 bytes) is not one of: "));
    CHECK(e.size() < 300);
    // A NUL and a control character are shown, not cut or sent to the terminal.
    const std::string nul =
        load_error_of(minimal("", R"({"type": "homo\u0000geneous\u001b[31m"})"));
    CHECK(contains(nul, R"('homo\0geneous\x1b[31m' is not one of)"));
    // A long unknown key and a long array are cut too.
    CHECK(load_error_of(minimal(", \"" + huge + "\": 1")).size() < 400);
    std::string array = "[";
    for (int k = 0; k < 100000; ++k) array += "1,";
    array += "1]";
    const std::string a = load_error_of(minimal(R"(, "camera": {"eye": )" + array + "}"));
    CHECK(contains(a, "camera.eye: expected an array of 3 numbers, got array [1,1,"));
    CHECK(contains(a, "(100001 elements)"));
    CHECK(a.size() < 300);
    CHECK(io::quote("abc") == "'abc'");
    CHECK(io::quote("a\xff"
                    "b") == "'a\\xffb'");                            // not UTF-8
    CHECK(io::quote("\xc3\xa9t\xc3\xa9") == "'\xc3\xa9t\xc3\xa9'");  // UTF-8 kept
    CHECK(io::quote("abcdef", 3) == "'abc'... (6 bytes)");
}

TEST_CASE("parse errors and numbers beyond double name their JSON path, line and column") {
    const std::string big =
        load_error_of(minimal(",\n  \"image\": {\"width\": 8, \"height\": 1e999}"));
    CHECK(contains(big, "t.json: image.height: line 2, column "));
    CHECK(contains(big, "the number '1e999' does not fit a double"));
    const std::string bg = load_error_of(minimal(R"(, "background": [0, 0, -2e400])"));
    CHECK(contains(bg, "t.json: background[2]: line 1, column"));
    const std::string syntax =
        load_error_of("{\"brume_scene\": 1,\n \"medium\": {\"type\": homogeneous}}");
    CHECK(contains(syntax, "t.json: medium.type: line 2, column"));
    CHECK(contains(syntax, "not valid JSON"));
    // Too small for a double: refused, not read as 0.
    const std::string tiny =
        load_error_of(minimal("", R"({"type": "homogeneous", "sigma_a": 1e-400})"));
    CHECK(contains(tiny, "t.json: medium.sigma_a: the number '1e-400' is too small for a double"));
    CHECK(load_error_of(minimal("", R"({"type": "homogeneous", "sigma_a": 0e-400})")).empty());
}

TEST_CASE("a duplicate key is refused, naming it, instead of the last one winning") {
    const std::string e =
        load_error_of(minimal("", R"({"type": "homogeneous", "sigma_a": -5, "sigma_a": 0.1})"));
    CHECK(contains(e, "t.json: medium.sigma_a: duplicate key"));
    CHECK(contains(
        load_error_of(R"({"brume_scene": 1, "brume_scene": 1, "medium": {"type": "homogeneous"}})"),
        "t.json: brume_scene: duplicate key"));
}

TEST_CASE("the version is an integer and may be written 1.0, as every integer of the schema") {
    CHECK(load_error_of(R"({"brume_scene": 1.0, "medium": {"type": "homogeneous"}})").empty());
    CHECK(contains(load_error_of(R"({"brume_scene": 1.5, "medium": {"type": "homogeneous"}})"),
                   "t.json: brume_scene: expected an integer"));
    CHECK(contains(load_error_of(R"({"brume_scene": 2, "medium": {"type": "homogeneous"}})"),
                   "version 2 is not supported"));
}

TEST_CASE("only regular files are read: a device, a FIFO or a directory is refused by name") {
    const fs::path dir = scratch("hostile_files");
    // /dev/zero as a raw grid: refused by its kind before a byte is read.
    const std::string zero = load_error_of(grid_scene(R"("/dev/zero")"), "/");
    CHECK(contains(
        zero,
        "t.json: medium.file: '/dev/zero': is a character device; only a regular file is read"));
    // A FIFO: opened without waiting for a writer.
    REQUIRE(::mkfifo((dir / "fifo.raw").c_str(), 0600) == 0);
    CHECK(contains(load_error_of(grid_scene(R"("fifo.raw")"), dir), "is a FIFO (named pipe)"));
    // A directory.
    fs::create_directories(dir / "folder.raw");
    CHECK(contains(load_error_of(grid_scene(R"("folder.raw")"), dir), "is a directory"));
    // The scene file itself.
    CHECK(
        contains(load_file_error("/dev/zero"), "/dev/zero: the scene file is a character device"));
    CHECK(contains(load_file_error(dir), "the scene file is a directory"));
    CHECK(contains(load_file_error(dir / "fifo.raw"), "the scene file is a FIFO"));
    // A raw grid of the wrong size: refused by its size, before it is read.
    write_bytes(dir / "g.raw", std::vector<unsigned char>(3, 0));
    CHECK(contains(load_error_of(grid_scene(R"("g.raw")"), dir),
                   "holds 3 bytes, but 2 x 1 x 1 voxels of u8 need 2"));
    // A scene file beyond the size limit.
    {
        std::ofstream big(dir / "big.json", std::ios::binary);
        big.seekp(std::streamoff(io::max_scene_file_bytes));
        big.put(' ');
    }
    CHECK(contains(load_file_error(dir / "big.json"),
                   "more than the " + std::to_string(io::max_scene_file_bytes) + " allowed"));
}

TEST_CASE("grid files must lie in the scene's folder unless the caller allows any path") {
    const fs::path root = scratch("grid_paths");
    const fs::path scenes = root / "scenes", outside = root / "outside";
    fs::create_directories(scenes / "sub");
    fs::create_directories(outside);
    write_bytes(outside / "g.raw", {0, 255});
    write_bytes(scenes / "sub" / "g.raw", {0, 255});
    fs::create_symlink(outside / "g.raw", scenes / "link.raw");
    auto scene_file = [&](const std::string& file) {
        const fs::path p = scenes / "s.json";
        write_text(p, grid_scene("\"" + file + "\""));
        return p;
    };
    // Inside: the folder and below.
    CHECK(load_file_error(scene_file("sub/g.raw")).empty());
    CHECK(load_file_error(scene_file("./sub/../sub/g.raw")).empty());
    // Outside: by "..", by an absolute path, through a symbolic link.
    for (const std::string& f :
         {std::string("../outside/g.raw"), (outside / "g.raw").string(), std::string("link.raw"),
          std::string("../../../../../../etc/hostname")}) {
        CAPTURE(f);
        const std::string e = load_file_error(scene_file(f));
        CHECK(contains(e, "medium.file: grid file"));
        CHECK(contains(e, "outside the scene's folder"));
        CHECK(contains(e, "--allow-any-grid-path"));
    }
    // Allowed explicitly.
    io::load_options any;
    any.allow_any_grid_path = true;
    CHECK(load_file_error(scene_file("../outside/g.raw"), any).empty());
    CHECK(load_file_error(scene_file("link.raw"), any).empty());
}

TEST_CASE(
    "values that would overflow float in the render are refused at validation, naming the key") {
    struct bad {
        std::string json, path;
    };
    const bad cases[] = {
        {minimal("", R"({"type": "homogeneous", "sigma_a": 3e38, "sigma_s": 3e38})"),
         "medium.sigma_a"},
        {minimal("", R"({"type": "homogeneous", "sigma_s": 1e300})"), "medium.sigma_s"},
        {minimal(R"(, "light": {"sun": {"intensity": 1e300}})"), "light.sun.intensity"},
        {minimal(R"(, "light": {"ambient": [0, 1e300, 0]})"), "light.ambient[1]"},
        {minimal(R"(, "background": [1e300, 0, 0])"), "background[0]"},
        {minimal("",
                 R"({"type": "homogeneous", "box": {"min": [-1e30, -1, -1], "max": [1, 1, 1]}})"),
         "medium.box.min[0]"},
        // Blamed on the eye itself, not on camera.up ("must not be parallel").
        {minimal(R"(, "camera": {"eye": [0, 0, 1e160]})"), "camera.eye[2]"},
    };
    for (const bad& c : cases) {
        CAPTURE(c.json);
        const std::string e = load_error_of(c.json);
        CHECK(contains(e, "t.json: " + c.path + ": must be at most "));
        CHECK(contains(e, "rendered in float"));
    }
    // The largest allowed values load.
    CHECK(load_error_of(minimal("", R"({"type": "homogeneous", "sigma_a": 1e25, "sigma_s": 1e25})"))
              .empty());
    CHECK(load_error_of(minimal(R"(, "camera": {"eye": [0, 0, 1e9]})")).empty());
}

TEST_CASE(
    "a grid file beyond its size limit, and a NRRD header without an end, are refused before they "
    "are read") {
    const fs::path dir = scratch("hostile_sizes");
    {  // sparse: its size is what counts, and nothing is read
        std::ofstream big(dir / "big.raw", std::ios::binary);
        big.seekp(std::streamoff(io::max_grid_file_bytes));
        big.put('\0');
    }
    const std::string e = load_error_of(grid_scene(R"("big.raw")"), dir);
    CHECK(contains(e, "t.json: medium.file: "));
    CHECK(contains(e, "more than the " + std::to_string(io::max_grid_file_bytes) + " allowed"));
    // A header that never ends within its first 1 MiB.
    std::string header = "NRRD0004\n";
    while (header.size() < (std::size_t(1) << 20) + 100)
        header += "# a comment that goes on and on\n";
    write_text(dir / "endless.nrrd", header);
    CHECK(
        contains(load_error_of(minimal("", R"({"type": "grid", "file": "endless.nrrd"})"), dir),
                 "the header has no blank line before the data (within its first 1048576 bytes)"));
}

// Wall-clock bounds: labelled `timing` (cmake/BrumeTesting.cmake), so the test presets and CI
// leave them out; on an idle machine each takes milliseconds.
TEST_CASE("a device or FIFO as a grid or scene file and a too-large grid file are refused at once" *
          doctest::test_suite("timing")) {
    const fs::path dir = scratch("hostile_timing");
    REQUIRE(::mkfifo((dir / "fifo.raw").c_str(), 0600) == 0);
    {  // sparse: its size is what counts, and nothing is read
        std::ofstream big(dir / "big.raw", std::ios::binary);
        big.seekp(std::streamoff(io::max_grid_file_bytes));
        big.put('\0');
    }
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(contains(load_error_of(grid_scene(R"("/dev/zero")"), "/"), "is a character device"));
    CHECK(contains(load_error_of(grid_scene(R"("fifo.raw")"), dir), "is a FIFO (named pipe)"));
    CHECK(contains(load_file_error("/dev/zero"), "the scene file is a character device"));
    CHECK(contains(load_error_of(grid_scene(R"("big.raw")"), dir), "allowed"));
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
}
