// OpenVDB density grids: the smoke that brume-make-vdb writes reads back voxel for voxel, the
// active bounding box becomes the dense grid (background and negative values as documented),
// the grid is chosen by name or by default, examples/scenes/smoke.vdb is the tool's smoke of
// today, and every unreadable, unsuitable or ambiguous file is refused naming the file and the
// JSON path. The files are written at build time into BRUME_SCENE_VDB_DIR.
#include "scene_test.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#if BRUME_HAVE_OPENVDB
#include "vdb_smoke.hpp"
#endif

using namespace scene_test;
namespace sc = brume::scenes;
namespace io = brume::scene_io;

#if BRUME_HAVE_OPENVDB

namespace {

const fs::path vdb_dir = BRUME_SCENE_VDB_DIR;
const fs::path examples = fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes";

/// The grid medium of a scene reading `file` (relative to `dir`) with `keys` added.
std::string vdb_scene(const fs::path& file, const std::string& keys = "") {
    return minimal("", R"({"type": "grid", "file": ")" + file.string() + "\"" + keys + "}");
}

sc::density_grid load(const fs::path& file, const std::string& keys = "") {
    return std::get<sc::density_grid>(io::parse_scene(vdb_scene(file, keys), "/").medium);
}

std::string error(const fs::path& file, const std::string& keys = "") {
    return load_error_of(vdb_scene(file, keys), "/");
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("the smoke reads back the densities brume-make-vdb wrote") {
    const io::grid_data g = io::read_vdb_grid(vdb_dir / "smoke.vdb", "density");
    // The active bounding box, found here by scanning the formula.
    std::array<int, 3> lo{1 << 30, 1 << 30, 1 << 30}, hi{-1, -1, -1};
    int active = 0;
    for (int k = 0; k < vdb_smoke::extent[2]; ++k)
        for (int j = 0; j < vdb_smoke::extent[1]; ++j)
            for (int i = 0; i < vdb_smoke::extent[0]; ++i)
                if (vdb_smoke::density(i, j, k) > 0.0f) {
                    ++active;
                    const std::array<int, 3> c{i, j, k};
                    for (std::size_t a = 0; a < 3; ++a) {
                        lo[a] = std::min(lo[a], c[a]);
                        hi[a] = std::max(hi[a], c[a]);
                    }
                }
    CHECK(active > 10000);
    const std::array<int, 3> dims{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
    REQUIRE(g.dimensions == dims);
    CHECK(dims == std::array<int, 3>{42, 65, 25});  // what docs/scenes.md and smoke.json say
    REQUIRE(g.densities.size() == std::size_t(dims[0]) * dims[1] * dims[2]);

    // Voxel (i, j, k) of the dense grid, x fastest, is index-space voxel lo + (i, j, k).
    const auto at = [&](int i, int j, int k) {
        return g.densities[std::size_t(i) + std::size_t(dims[0]) * (j + std::size_t(dims[1]) * k)];
    };
    // The source puff's centre, a point inside the bend, and a corner outside every puff.
    CHECK(at(14 - lo[0], 6 - lo[1], 20 - lo[2]) == vdb_smoke::density(14, 6, 20));
    CHECK(at(14 - lo[0], 6 - lo[1], 20 - lo[2]) > 0.89f);
    CHECK(at(36 - lo[0], 52 - lo[1], 22 - lo[2]) == vdb_smoke::density(36, 52, 22));
    CHECK(at(36 - lo[0], 52 - lo[1], 22 - lo[2]) > 0.1f);
    CHECK(at(0, 0, 0) == 0.0f);
    std::size_t mismatches = 0;
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i)
                mismatches += at(i, j, k) != vdb_smoke::density(lo[0] + i, lo[1] + j, lo[2] + k);
    CHECK(mismatches == 0);
}

TEST_CASE("examples/scenes/smoke.vdb is the smoke brume-make-vdb writes") {
    const fs::path shipped = examples / "smoke.vdb";
    CHECK(fs::file_size(shipped) < 200u * 1024u);
    const std::vector<io::vdb_grid_info> grids = io::list_vdb_grids(shipped);
    REQUIRE(grids.size() == 1);
    CHECK(grids[0].name == "density");
    CHECK(grids[0].value_type == "float");
    CHECK(!grids[0].level_set);
    const io::grid_data a = io::read_vdb_grid(shipped, "density");
    const io::grid_data b = io::read_vdb_grid(vdb_dir / "smoke.vdb", "density");
    CHECK(a.dimensions == b.dimensions);
    CHECK(a.densities == b.densities);

    const sc::scene s = io::load_scene(examples / "smoke.json");
    const auto& g = std::get<sc::density_grid>(s.medium);
    CHECK(g.densities == b.densities);
    // The box keeps the voxels cubic: 1/32 of a scene unit on every axis.
    for (int axis = 0; axis < 3; ++axis)
        CHECK((g.bounds.max[axis] - g.bounds.min[axis]) / g.dimensions[std::size_t(axis)] ==
              1.0 / 32.0);
    CHECK(std::holds_alternative<sc::henyey_greenstein>(s.phase));
    CHECK(s.light.sun_light.has_value());
}

TEST_CASE("the active bounding box becomes the grid, background kept and negatives made 0") {
    // tiny.vdb: background 0.25; (-2, 3, 5) = 0.5, (1, 3, 5) = -1, (-2, 4, 7) = 2.
    const sc::density_grid g = load(vdb_dir / "tiny.vdb");
    REQUIRE(g.dimensions == std::array<int, 3>{4, 2, 3});
    std::vector<float> expected(24, 0.25f);
    expected[0] = 0.5f;                 // (-2, 3, 5): the box's first voxel
    expected[3] = 0.0f;                 // (1, 3, 5): -1 clamped
    expected[0 + 4 * (1 + 2 * 2)] = 2;  // (-2, 4, 7)
    CHECK(g.densities == expected);
    // The scene's box places it (the default box here), whatever the file's transform.
    CHECK(g.bounds.min == sc::vec3(-1));
    CHECK(g.bounds.max == sc::vec3(1));
}

TEST_CASE("the grid is the one named, else 'density', else the only float grid") {
    const sc::density_grid named = load(vdb_dir / "several.vdb", R"(, "grid": "temperature")");
    CHECK(named.dimensions == std::array<int, 3>{2, 1, 1});
    CHECK(named.densities == std::vector<float>{3.0f, 3.0f});
    const sc::density_grid density = load(vdb_dir / "with_density.vdb");
    CHECK(density.dimensions == std::array<int, 3>{1, 3, 1});
    CHECK(density.densities == std::vector<float>{0.5f, 0.5f, 0.5f});
    const sc::density_grid only = load(vdb_dir / "one_float.vdb");
    CHECK(only.dimensions == std::array<int, 3>{1, 1, 2});
    CHECK(only.densities == std::vector<float>{0.75f, 0.75f});
    // "format": "vdb" reads a file whose extension does not say it.
    const fs::path dir = scratch("vdb_format");
    fs::copy_file(vdb_dir / "with_density.vdb", dir / "grid.bin");
    CHECK(load(dir / "grid.bin", R"(, "format": "vdb")").densities == density.densities);
    // The dimensions may be restated.
    CHECK(load(vdb_dir / "tiny.vdb", R"(, "dimensions": [4, 2, 3])").dimensions ==
          std::array<int, 3>{4, 2, 3});
    const std::vector<io::vdb_grid_info> grids = io::list_vdb_grids(vdb_dir / "several.vdb");
    REQUIRE(grids.size() == 3);
    CHECK(grids[2].name == "velocity");
    CHECK(grids[2].value_type == "vec3s");
}

TEST_CASE("unreadable and unsuitable OpenVDB files are refused by file and JSON path") {
    const fs::path dir = scratch("vdb_errors");
    CHECK(error(dir / "nope.vdb") ==
          "t.json: medium.file: grid file '" + (dir / "nope.vdb").string() + "' does not exist");
    write_text(dir / "text.vdb", "not a grid, just text\n");
    CHECK(error(dir / "text.vdb") == "t.json: medium.file: " + q(dir / "text.vdb") +
                                         ": not an OpenVDB file (it does not begin with OpenVDB's "
                                         "magic number)");
    // Cut short in the header, the grid descriptor, the tree and by the last byte: OpenVDB
    // alone would read on, taking garbage for lengths.
    std::vector<unsigned char> smoke;
    {
        std::ifstream in(vdb_dir / "smoke.vdb", std::ios::binary);
        smoke.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    REQUIRE(smoke.size() > 20000);
    for (std::size_t size : {std::size_t(12), std::size_t(200), std::size_t(1000), smoke.size() / 2,
                             smoke.size() - 1}) {
        CAPTURE(size);
        write_bytes(dir / "cut.vdb",
                    std::vector<unsigned char>(smoke.begin(), smoke.begin() + long(size)));
        CHECK(error(dir / "cut.vdb") == "t.json: medium.file: " + q(dir / "cut.vdb") +
                                            ": cannot read the OpenVDB file: it ends early");
    }
    // A blosc chunk whose length field claims 8 GiB (found as the int64 before a blosc header
    // whose compressed size it repeats): OpenVDB asks new[] for it before reading. The reader's
    // process may use a few GiB (a small file: three of the largest grids and some), so the
    // request fails there, wherever the machine has the memory, and is named.
    {
        std::size_t at = 0;
        for (std::size_t k = 0; k + 24 < smoke.size() && at == 0; ++k) {
            std::int64_t claimed = 0;
            std::uint32_t blosc_compressed = 0;
            std::memcpy(&claimed, &smoke[k], 8);
            std::memcpy(&blosc_compressed, &smoke[k + 8 + 12], 4);
            if (claimed > 16 && claimed < 100000 && smoke[k + 8] == 2 &&
                blosc_compressed == claimed)
                at = k;
        }
        REQUIRE(at > 0);
        std::vector<unsigned char> claims = smoke;
        const std::int64_t eight_gib = std::int64_t(8) << 30;
        std::memcpy(&claims[at], &eight_gib, 8);
        write_bytes(dir / "claims.vdb", claims);
        const std::string e = error(dir / "claims.vdb");
        CAPTURE(e);
        CHECK(e.rfind("t.json: medium.file: " + q(dir / "claims.vdb") +
                          ": cannot read the OpenVDB file: ",
                      0) == 0);
#if !defined(__SANITIZE_ADDRESS__)  // ASan's operator new ends the reader's process instead
        CHECK(e.find(" its reader may use (a length in it claims more than the file holds: it is "
                     "damaged)") != std::string::npos);
#endif
    }
    // Unreadable: only where permissions apply (not to root).
    write_bytes(dir / "locked.vdb", {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0});
    fs::permissions(dir / "locked.vdb", fs::perms::none);
    if (!std::ifstream(dir / "locked.vdb"))
        CHECK(error(dir / "locked.vdb") == "t.json: medium.file: " + q(dir / "locked.vdb") +
                                               ": cannot be opened (Permission denied)");
    fs::permissions(dir / "locked.vdb", fs::perms::owner_all);

    const fs::path no_float = vdb_dir / "no_float.vdb";
    CHECK(error(no_float) == "t.json: medium.file: " + q(no_float) +
                                 " holds no float grid; densities come from a float grid (its "
                                 "grids: velocity (vec3s), flags (int32), heat (double))");
    const fs::path several = vdb_dir / "several.vdb";
    CHECK(error(several) ==
          "t.json: medium.grid: missing, and " + q(several) +
              " holds several float grids, none named 'density': smoke, temperature; name one, "
              "e.g. \"grid\": \"smoke\"");
    CHECK(error(several, R"(, "grid": "smok")") ==
          "t.json: medium.grid: no grid named 'smok' in " + q(several) +
              "; its grids: smoke (float), temperature (float), velocity (vec3s); did you mean "
              "'smoke'?");
    CHECK(error(several, R"(, "grid": "velocity")") ==
          "t.json: medium.grid: grid 'velocity' of " + q(several) +
              " holds vec3s values; densities come from a float grid, here: smoke, temperature");
    CHECK(error(several, R"(, "grid": 3)") ==
          "t.json: medium.grid: expected the name of a float grid of the file, got number 3");
    CHECK(error(several, R"(, "grid": "smoke", "voxel_type": "f32")") ==
          "t.json: medium.voxel_type: only for format 'raw'; an OpenVDB file gives the voxel type");

    const fs::path huge = vdb_dir / "huge.vdb";
    CHECK(error(huge, R"(, "grid": "wide")") ==
          "t.json: medium.file: " + q(huge) +
              ": grid 'wide' spans 5001 x 1 x 1 voxels (its active bounding box (0, 0, 0) to "
              "(5000, 0, 0)); each dimension may be at most 4096");
    CHECK(error(huge, R"(, "grid": "many")") ==
          "t.json: medium.file: " + q(huge) +
              ": grid 'many' spans 1001 x 1001 x 1001 = 1003003001 voxels; at most 268435456");
    const fs::path empty = vdb_dir / "empty.vdb";
    CHECK(error(empty) == "t.json: medium.file: " + q(empty) +
                              ": grid 'density' has no active voxels; a density grid needs at "
                              "least one");
    const fs::path level_set = vdb_dir / "level_set.vdb";
    CHECK(error(level_set) == "t.json: medium.file: grid 'surface' of " + q(level_set) +
                                  " is a level set (signed distances, not densities); convert it "
                                  "to a fog volume first");
    CHECK(error(level_set, R"(, "grid": "surface")")
              .rfind("t.json: medium.grid: grid 'surface'", 0) == 0);
    const fs::path tiny = vdb_dir / "tiny.vdb";
    CHECK(error(tiny, R"(, "grid": "nan")") ==
          "t.json: medium.file: " + q(tiny) +
              ": grid 'nan' holds NaN at voxel (2, 0, 0); densities must be finite");
    CHECK(error(tiny, R"(, "dimensions": [4, 2, 2])") ==
          "t.json: medium.dimensions: [4, 2, 2] disagrees with grid 'density', whose active "
          "voxels span 4 x 2 x 3");

    // Direct calls name the file too.
    CHECK(error_of<io::grid_error>([&] { (void)io::read_vdb_grid(several, "nope"); }) ==
          q(several) + ": holds no grid named 'nope'");
    CHECK(error_of<io::grid_error>([&] { (void)io::read_vdb_grid(several, "velocity"); }) ==
          q(several) + ": grid 'velocity' holds vec3s values; densities come from a float grid");
}

#else

TEST_CASE("without OpenVDB a .vdb grid is refused naming the package") {
    const fs::path dir = scratch("vdb_unsupported");
    write_bytes(dir / "g.vdb", {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0});
    CHECK(!io::vdb_supported());
    CHECK(load_error_of(minimal("", R"({"type": "grid", "file": "g.vdb"})"), dir) ==
          "t.json: medium.file: '" + (dir / "g.vdb").string() +
              "': this build reads no OpenVDB files (it was configured without OpenVDB, Debian's "
              "libopenvdb-dev); convert the grid to NRRD or raw");
}

#endif

TEST_CASE("'grid' names a grid of an OpenVDB file only") {
    const fs::path dir = scratch("vdb_grid_key");
    write_bytes(dir / "ok.nrrd", {});
    CHECK(load_error_of(minimal("", R"({"type": "grid", "file": "ok.nrrd", "grid": "density"})"),
                        dir) ==
          "t.json: medium.grid: only for format 'vdb'; it names the grid of an OpenVDB file");
    CHECK(load_error_of(minimal("", R"({"type": "grid", "data": [1], "dimensions": [1, 1, 1], )"
                                    R"("grid": "density"})"),
                        dir) == "t.json: medium.grid: only for a grid read from a file");
}
