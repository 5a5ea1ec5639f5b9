// brume-make-vdb: writes the OpenVDB files of the scene tests and examples/scenes/smoke.vdb.
//
//   brume-make-vdb DIR            every file below, into DIR
//   brume-make-vdb --smoke FILE   only the smoke (examples/scenes/smoke.vdb is this output)
//
// Every grid is a fixed function of its coordinates (vdb_smoke.hpp for the smoke), so the
// tests know each voxel's value. The files differ from run to run only in the UUID OpenVDB
// writes into every file header.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include "vdb_smoke.hpp"

namespace fs = std::filesystem;
using openvdb::Coord;

namespace {

openvdb::FloatGrid::Ptr float_grid(const std::string& name, float background = 0.0f) {
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(background);
    g->setName(name);
    g->setGridClass(openvdb::GRID_FOG_VOLUME);
    return g;
}

/// A float grid with the active voxels `at` set to `value`.
openvdb::FloatGrid::Ptr voxels(const std::string& name, std::initializer_list<Coord> at,
                               float value) {
    openvdb::FloatGrid::Ptr g = float_grid(name);
    auto acc = g->getAccessor();
    for (const Coord& c : at) acc.setValue(c, value);
    return g;
}

openvdb::FloatGrid::Ptr smoke() {
    openvdb::FloatGrid::Ptr g = float_grid("density");
    g->setTransform(openvdb::math::Transform::createLinearTransform(1.0 / 32.0));
    auto acc = g->getAccessor();
    for (int k = 0; k < vdb_smoke::extent[2]; ++k)
        for (int j = 0; j < vdb_smoke::extent[1]; ++j)
            for (int i = 0; i < vdb_smoke::extent[0]; ++i) {
                const float d = vdb_smoke::density(i, j, k);
                if (d > 0.0f) acc.setValue(Coord(i, j, k), d);
            }
    return g;
}

void write(const fs::path& file, const openvdb::GridPtrVec& grids) {
    openvdb::io::File out(file.string());
    out.write(grids);
    out.close();
}

void write_all(const fs::path& dir) {
    fs::create_directories(dir);
    write(dir / "smoke.vdb", {smoke()});

    // Choosing a grid: several float grids, none named "density"; one named "density"
    // among others; a single float grid beside a vector grid.
    openvdb::Vec3SGrid::Ptr velocity = openvdb::Vec3SGrid::create();
    velocity->setName("velocity");
    velocity->tree().setValue(Coord(0, 0, 0), openvdb::Vec3s(1, 0, 0));
    write(dir / "several.vdb",
          {voxels("smoke", {Coord(0, 0, 0)}, 1.0f),
           voxels("temperature", {Coord(0, 0, 0), Coord(1, 0, 0)}, 3.0f), velocity});
    write(dir / "with_density.vdb",
          {voxels("temperature", {Coord(0, 0, 0)}, 3.0f),
           voxels("density", {Coord(0, 0, 0), Coord(0, 1, 0), Coord(0, 2, 0)}, 0.5f)});
    write(dir / "one_float.vdb",
          {velocity, voxels("soot", {Coord(0, 0, 0), Coord(0, 0, 1)}, 0.75f)});

    // No float grid at all.
    openvdb::Int32Grid::Ptr flags = openvdb::Int32Grid::create(0);
    flags->setName("flags");
    flags->tree().setValue(Coord(0, 0, 0), 7);
    openvdb::DoubleGrid::Ptr heat = openvdb::DoubleGrid::create(0.0);
    heat->setName("heat");
    heat->tree().setValue(Coord(0, 0, 0), 1.0);
    write(dir / "no_float.vdb", {velocity, flags, heat});

    // A float grid without active voxels; grids too large to read.
    write(dir / "empty.vdb", {float_grid("density")});
    write(dir / "huge.vdb", {voxels("wide", {Coord(0, 0, 0), Coord(5000, 0, 0)}, 1.0f),
                             voxels("many", {Coord(0, 0, 0), Coord(1000, 1000, 1000)}, 1.0f)});

    // A level set: signed distances, not densities.
    openvdb::FloatGrid::Ptr sphere =
        openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(4.0f, openvdb::Vec3f(0), 1.0f);
    sphere->setName("surface");
    write(dir / "level_set.vdb", {sphere});

    // Index space to the dense grid: the active bounding box x in [-2, 1], y in [3, 4],
    // z in [5, 7]; inactive voxels inside it hold the background 0.25; a negative value.
    openvdb::FloatGrid::Ptr tiny = float_grid("density", 0.25f);
    tiny->tree().setValue(Coord(-2, 3, 5), 0.5f);
    tiny->tree().setValue(Coord(1, 3, 5), -1.0f);
    tiny->tree().setValue(Coord(-2, 4, 7), 2.0f);
    openvdb::FloatGrid::Ptr nan = voxels("nan", {Coord(0, 0, 0)}, 1.0f);
    nan->tree().setValue(Coord(2, 0, 0), std::numeric_limits<float>::quiet_NaN());
    write(dir / "tiny.vdb", {tiny, nan});
}

}  // namespace

int main(int argc, char** argv) {
    const std::string usage = "usage: brume-make-vdb DIR | brume-make-vdb --smoke FILE\n";
    try {
        openvdb::initialize();
        if (argc == 2 && argv[1][0] != '-') {
            write_all(argv[1]);
        } else if (argc == 3 && std::string(argv[1]) == "--smoke") {
            write(argv[2], {smoke()});
        } else {
            std::fputs(usage.c_str(), stderr);
            return 2;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brume-make-vdb: %s\n", e.what());
        return 1;
    }
    return 0;
}
