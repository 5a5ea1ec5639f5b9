// Density grids from files: raw u8 / u16 / f32 in both byte orders read back what was
// written, NRRD headers are parsed and every unsupported or malformed one is refused by name,
// and a scene's grid file is found relative to the scene and checked against its dimensions.
#include "scene_test.hpp"

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

using namespace scene_test;
namespace sc = brume::scenes;
namespace io = brume::scene_io;

namespace {

/// `v` as `n` bytes in `order`.
void put(std::vector<unsigned char>& out, std::uint32_t v, std::size_t n, io::byte_order order) {
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t shift = 8 * (order == io::byte_order::little ? k : n - 1 - k);
        out.push_back(static_cast<unsigned char>((v >> shift) & 0xffu));
    }
}

/// 2 x 3 x 2 voxels whose stored values differ in every byte, and the densities they mean.
struct sample {
    std::vector<std::uint32_t> stored;
    std::vector<float> densities;
};

sample make_sample(io::voxel_type t) {
    sample s;
    for (std::uint32_t k = 0; k < 12; ++k) {
        if (t == io::voxel_type::u8) {
            const std::uint32_t v = k * 23u;  // 0 .. 253
            s.stored.push_back(v);
            s.densities.push_back(float(v) / 255.0f);
        } else if (t == io::voxel_type::u16) {
            const std::uint32_t v = 0x0102u * k + 0x3040u * (k % 3);  // high and low bytes differ
            s.stored.push_back(v);
            s.densities.push_back(float(v) / 65535.0f);
        } else {
            const float f = 0.125f * float(k) + 1.0e-3f;  // not a byte palindrome
            s.stored.push_back(std::bit_cast<std::uint32_t>(f));
            s.densities.push_back(f);
        }
    }
    return s;
}

std::vector<unsigned char> encode(const sample& s, io::voxel_type t, io::byte_order order) {
    std::vector<unsigned char> bytes;
    for (std::uint32_t v : s.stored) put(bytes, v, io::voxel_bytes(t), order);
    return bytes;
}

std::vector<unsigned char> nrrd(const std::string& header, const std::vector<unsigned char>& data) {
    std::vector<unsigned char> out(header.begin(), header.end());
    out.insert(out.end(), data.begin(), data.end());
    return out;
}

const char* name_of(io::voxel_type t) {
    return t == io::voxel_type::u8 ? "u8" : t == io::voxel_type::u16 ? "u16" : "f32";
}

}  // namespace

TEST_CASE("raw u8, u16 and f32 grids read back in both byte orders") {
    const fs::path dir = scratch("raw_round_trip");
    for (io::voxel_type t : {io::voxel_type::u8, io::voxel_type::u16, io::voxel_type::f32})
        for (io::byte_order order : {io::byte_order::little, io::byte_order::big}) {
            CAPTURE(name_of(t));
            CAPTURE(order == io::byte_order::little);
            const sample s = make_sample(t);
            const fs::path file = dir / "g.raw";
            write_bytes(file, encode(s, t, order));
            CHECK(io::read_raw_grid(file, {2, 3, 2}, t, order) == s.densities);
            // Read in the other byte order, a multi-byte grid differs: the order is honoured.
            if (t != io::voxel_type::u8) {
                const io::byte_order other =
                    order == io::byte_order::little ? io::byte_order::big : io::byte_order::little;
                CHECK(io::read_raw_grid(file, {2, 3, 2}, t, other) != s.densities);
            }
            // The same file through a scene, relative to the scene's folder.
            const std::string json = minimal(
                "", std::string(R"({"type": "grid", "file": "g.raw", "dimensions": [2, 3, 2],
                    "voxel_type": ")") +
                        name_of(t) + R"(", "byte_order": ")" +
                        (order == io::byte_order::little ? "little" : "big") + R"("})");
            const sc::scene scene = io::parse_scene(json, dir);
            const auto& g = std::get<sc::density_grid>(scene.medium);
            CHECK(g.dimensions == std::array<int, 3>{2, 3, 2});
            CHECK(g.densities == s.densities);
        }
}

TEST_CASE("NRRD grids of every supported type and endianness read back") {
    const fs::path dir = scratch("nrrd_round_trip");
    for (io::voxel_type t : {io::voxel_type::u8, io::voxel_type::u16, io::voxel_type::f32})
        for (io::byte_order order : {io::byte_order::little, io::byte_order::big}) {
            CAPTURE(name_of(t));
            const sample s = make_sample(t);
            const std::string type = t == io::voxel_type::u8    ? "uchar"
                                     : t == io::voxel_type::u16 ? "uint16"
                                                                : "float";
            const std::string endian = order == io::byte_order::little ? "little" : "big";
            const fs::path file = dir / "g.nrrd";
            write_bytes(file, nrrd("NRRD0004\n# comment\ntype: " + type +
                                       "\ndimension: 3\nsizes: 2 3 2\nspacing: 1 1 1\nendian: " +
                                       endian + "\nencoding: raw\nkey:=value\n\n",
                                   encode(s, t, order)));
            const io::grid_data g = io::read_nrrd_grid(file);
            CHECK(g.dimensions == std::array<int, 3>{2, 3, 2});
            CHECK(g.densities == s.densities);
        }
}

TEST_CASE("bad NRRD headers are refused by name") {
    const fs::path dir = scratch("nrrd_bad");
    const fs::path file = dir / "bad.nrrd";
    const std::vector<unsigned char> data(8, 1);
    auto error = [&](const std::string& header, const std::vector<unsigned char>& body) {
        write_bytes(file, nrrd(header, body));
        return error_of<io::grid_error>([&] { (void)io::read_nrrd_grid(file); });
    };
    const std::string where = "'" + file.string() + "': ";
    const std::string tail = "dimension: 3\nsizes: 2 2 2\nencoding: raw\n\n";
    CHECK(error("NRRD0004\ntype: uint8\n" + tail, data) == "");
    CHECK(error("PNG\ntype: uint8\n" + tail, data) ==
          where + "not a NRRD file (the first line must be NRRD0001 to NRRD0005)");
    CHECK(error("NRRD0004\ntype: double\n" + tail, data) ==
          where + "type 'double' is not supported; allowed: uint8 (uchar), uint16 (ushort), float");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 2\nencoding: raw\n\n", data) ==
          where + "dimension 2 is not supported; only 3");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n", data) ==
          where + "encoding 'gzip' is not supported; only raw");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n", data) ==
          where + "sizes '2 2' must be 3 integers in [1, 4096]");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2 2\nencoding: raw\n\n", data) ==
          where + "sizes '2 2 2 2' must be 3 integers");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n\n", data) ==
          where + "the header has no 'encoding' field");
    CHECK(error("NRRD0004\ntype: uint16\n" + tail, std::vector<unsigned char>(16, 1)) ==
          where + "the header has no 'endian' field");
    CHECK(error("NRRD0004\ntype: uint8\ndata file: x.raw\n" + tail, {}) ==
          where +
              "detached data files ('data file') are not supported; attach the data to the header");
    CHECK(error("NRRD0004\ntype: uint8\nbyte skip: 4\n" + tail, data) ==
          where + "'byte skip: 4' is not supported; only 0");
    CHECK(error("NRRD0004\ntype: uint8\n" + tail, std::vector<unsigned char>(7, 1)) ==
          where + "holds 7 bytes of data, but sizes 2 2 2 of u8 need 8");
    CHECK(error("NRRD0004\ntype uint8\n" + tail, data) ==
          where + "malformed header line 'type uint8'");
    CHECK(error("NRRD0004\ntype: uint8\ndimension: 3", {}) ==
          where + "the header has no blank line before the data (within its first 1048576 bytes)");
}

TEST_CASE("a scene's grid file errors name the JSON path and the file") {
    const fs::path dir = scratch("grid_scene_errors");
    write_bytes(dir / "g.raw", std::vector<unsigned char>(7, 0));
    write_bytes(
        dir / "g.nrrd",
        nrrd("NRRD0004\ntype: int\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n", {0, 0, 0, 0}));
    write_bytes(
        dir / "ok.nrrd",
        nrrd("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 1 1\nencoding: raw\n\n", {0, 255}));
    auto grid = [&](const std::string& keys) {
        return load_error_of(minimal("", R"({"type": "grid", )" + keys + "}"), dir);
    };
    CHECK(grid(R"("file": "missing.raw", "dimensions": [2, 2, 2], "voxel_type": "u8")") ==
          "t.json: medium.file: grid file '" + (dir / "missing.raw").string() + "' does not exist");
    CHECK(grid(R"("file": "g.raw", "dimensions": [2, 2, 2], "voxel_type": "u8")") ==
          "t.json: medium.file: '" + (dir / "g.raw").string() +
              "': holds 7 bytes, but 2 x 2 x 2 voxels of u8 need 8");
    CHECK(grid(R"("file": "g.raw", "voxel_type": "u8")") ==
          "t.json: medium.dimensions: missing; a raw grid file needs its dimensions");
    CHECK(grid(R"("file": "g.raw", "dimensions": [7, 1, 1])") ==
          "t.json: medium.voxel_type: missing; one of: u8, u16, f32");
    CHECK(grid(R"("file": "g.raw", "dimensions": [7, 1, 1], "voxel_type": "i8")") ==
          "t.json: medium.voxel_type: 'i8' is not one of: u8, u16, f32; did you mean 'u8'?");
    CHECK(grid(R"("file": "g.nrrd")") ==
          "t.json: medium.file: '" + (dir / "g.nrrd").string() +
              "': type 'int' is not supported; allowed: uint8 (uchar), uint16 (ushort), float");
    CHECK(grid(R"("file": "ok.nrrd", "dimensions": [1, 2, 1])") ==
          "t.json: medium.dimensions: [1, 2, 1] disagrees with the NRRD sizes 2 1 1");
    CHECK(grid(R"("file": "ok.nrrd", "voxel_type": "u8")") ==
          "t.json: medium.voxel_type: only for format 'raw'; a NRRD header gives it");
    CHECK(grid(R"("file": "g.raw", "format": "vdb")")
              .rfind("t.json: medium.file: '" + (dir / "g.raw").string() + "': ", 0) == 0);
    CHECK(grid(R"("file": "g.raw", "format": "dvb")") ==
          "t.json: medium.format: 'dvb' is not one of: raw, nrrd, vdb; did you mean 'vdb'?");
    CHECK(grid(R"("file": "g.bin")") ==
          "t.json: medium.format: missing, and the extension of 'g.bin' does not tell it; give "
          "\"format\": \"raw\", \"nrrd\" or \"vdb\"");
    CHECK(grid(R"("data": [1, 2], "file": "g.raw")") ==
          "t.json: medium: give either 'data' or 'file', not both");
    CHECK(grid(R"("dimensions": [1, 1, 1])") == "t.json: medium: a grid needs 'data' or 'file'");
    CHECK(grid(R"("data": [1, 2])") ==
          "t.json: medium.dimensions: missing; a grid with 'data' needs its dimensions");
    CHECK(grid(R"("data": [1, 2, 3], "dimensions": [2, 1, 1])") ==
          "t.json: medium.data: must hold nx*ny*nz = 2 densities, got 3");
    CHECK(grid(R"("data": [1, -2], "dimensions": [2, 1, 1])") ==
          "t.json: medium.data[1]: densities must be finite and >= 0, got -2 at voxel (1, 0, 0)");
    CHECK(
        grid(R"("data": [1, 1e39], "dimensions": [2, 1, 1])") ==
        "t.json: medium.data[1]: densities are floats, at most 3.4028234663852886e+38, got 1e+39");
    CHECK(grid(R"("data": [1, "x"], "dimensions": [2, 1, 1])") ==
          "t.json: medium.data[1]: expected a number, got string \"x\"");
    CHECK(grid(R"("data": [1, 2], "dimensions": [2, 0, 1])") ==
          "t.json: medium.dimensions[1]: must be an integer in [1, 4096], got 0");

    // A format given explicitly overrides the extension; NRRD dimensions may be restated.
    write_bytes(dir / "g.bin", {0, 51});
    const sc::scene s = io::parse_scene(
        minimal(
            "",
            R"({"type": "grid", "file": "g.bin", "format": "raw", "voxel_type": "u8", "dimensions": [2, 1, 1]})"),
        dir);
    CHECK(std::get<sc::density_grid>(s.medium).densities == std::vector<float>{0.0f, 0.2f});
    const sc::scene n = io::parse_scene(
        minimal("", R"({"type": "grid", "file": "ok.nrrd", "dimensions": [2, 1, 1]})"), dir);
    CHECK(std::get<sc::density_grid>(n.medium).densities == std::vector<float>{0.0f, 1.0f});
    // An absolute path is taken as it is.
    const sc::scene a = io::parse_scene(
        minimal("", R"({"type": "grid", "file": ")" + (dir / "ok.nrrd").string() + R"("})"), "/");
    CHECK(std::get<sc::density_grid>(a.medium).dimensions == std::array<int, 3>{2, 1, 1});
}
