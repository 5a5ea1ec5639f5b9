// OpenVDB density grids: the one source file that includes OpenVDB's headers (they are slow to
// compile, and the header-only library stays free of them). Built without OpenVDB
// (BRUME_HAVE_OPENVDB unset), every entry point refuses the file with a message naming the
// package.
#include <brume/scene_io/load.hpp>

#include <sstream>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>

#if BRUME_HAVE_OPENVDB
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#endif

namespace brume::scene_io {

namespace {

std::string quoted(const std::filesystem::path& p) { return quote_path(p); }

}  // namespace

#if BRUME_HAVE_OPENVDB

namespace {

/// The grids of `file`, read whole. The stream throws at the first short read: OpenVDB itself
/// reads on past the end of a truncated file, taking garbage for lengths.
openvdb::GridPtrVecPtr read_grids(const std::filesystem::path& file) {
    // A regular file of bounded size, read whole before OpenVDB sees it (input_file: never a
    // FIFO, device or directory).
    std::istringstream in(input_file(file, max_grid_file_bytes).read_all(), std::ios::binary);
    unsigned char bytes[8] = {};
    in.read(reinterpret_cast<char*>(bytes), 8);
    std::uint64_t magic = 0;  // OPENVDB_MAGIC, written as a little-endian 64-bit integer
    for (int k = 7; k >= 0; --k) magic = (magic << 8) | bytes[k];
    if (in.gcount() != 8 || magic != std::uint64_t(openvdb::OPENVDB_MAGIC))
        throw grid_error(quoted(file) +
                         ": not an OpenVDB file (it does not begin with OpenVDB's magic number)");
    in.seekg(0);
    static const bool initialised = [] {
        openvdb::initialize();  // registers the grid types; once per process
        return true;
    }();
    (void)initialised;
    try {
        in.exceptions(std::ios::failbit | std::ios::badbit | std::ios::eofbit);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        return stream.getGrids();
    } catch (const std::ios_base::failure&) {
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: it ends early");
    } catch (const std::exception& e) {  // openvdb::Exception and what it lets through
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: " + e.what());
    }
}

std::vector<vdb_grid_info> infos(const openvdb::GridPtrVec& grids) {
    std::vector<vdb_grid_info> out;
    for (const openvdb::GridBase::Ptr& g : grids)
        out.push_back({g->getName(), g->valueType(), g->getGridClass() == openvdb::GRID_LEVEL_SET});
    return out;
}

std::string coord(const openvdb::Coord& c) {
    return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
           std::to_string(c.z()) + ")";
}

grid_data to_dense(const std::filesystem::path& file, const openvdb::GridBase& base) {
    const std::string where = quoted(file) + ": grid " + quote(base.getName()) + " ";
    const openvdb::FloatGrid* grid = dynamic_cast<const openvdb::FloatGrid*>(&base);
    if (!grid)
        throw grid_error(where + "holds " + base.valueType() +
                         " values; densities come from a float grid");
    if (grid->getGridClass() == openvdb::GRID_LEVEL_SET)
        throw grid_error(where +
                         "is a level set (signed distances, not densities); convert it to a fog "
                         "volume first");
    if (grid->tree().activeVoxelCount() == 0)
        throw grid_error(where + "has no active voxels; a density grid needs at least one");

    // Active tiles count with their whole extent. The extent is computed in 64 bits: a grid's
    // coordinates may span more than an int.
    const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
    grid_data g;
    std::int64_t count = 1;
    std::string size;
    bool too_wide = false;
    for (int a = 0; a < 3; ++a) {
        const std::int64_t n = std::int64_t(bbox.max()[a]) - bbox.min()[a] + 1;
        too_wide = too_wide || n > scenes::max_grid_dimension;
        count = too_wide ? count : count * n;
        size += (a ? " x " : "") + std::to_string(n);
        g.dimensions[std::size_t(a)] = int(std::min<std::int64_t>(n, INT32_MAX));
    }
    if (too_wide)
        throw grid_error(where + "spans " + size + " voxels (its active bounding box " +
                         coord(bbox.min()) + " to " + coord(bbox.max()) +
                         "); each dimension may be at most " +
                         std::to_string(scenes::max_grid_dimension));
    if (count > scenes::max_grid_voxels)
        throw grid_error(where + "spans " + size + " = " + std::to_string(count) +
                         " voxels; at most " + std::to_string(scenes::max_grid_voxels));

    // Every voxel of the box, active or not (an inactive one holds the background or its
    // tile's value), x fastest: OpenVDB's LayoutXYZ.
    g.densities.assign(std::size_t(count), 0.0f);
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(bbox, g.densities.data());
    openvdb::tools::copyToDense(*grid, dense);
    for (std::size_t k = 0; k < g.densities.size(); ++k) {
        float& v = g.densities[k];
        if (!std::isfinite(v))
            throw grid_error(where + "holds " + (std::isnan(v) ? "NaN" : "an infinity") +
                             " at voxel " + coord(bbox.min() + dense.offsetToLocalCoord(k)) +
                             "; densities must be finite");
        v = std::max(v, 0.0f);  // a negative density (a simulation's undershoot) is none
    }
    return g;
}

}  // namespace

bool vdb_supported() noexcept { return true; }

std::vector<vdb_grid_info> list_vdb_grids(const std::filesystem::path& file) {
    return infos(*read_grids(file));
}

grid_data read_vdb_grid(const std::filesystem::path& file, const vdb_grid_chooser& choose) {
    const openvdb::GridPtrVecPtr grids = read_grids(file);
    const std::string name = choose(infos(*grids));
    for (const openvdb::GridBase::Ptr& g : *grids)
        if (g->getName() == name) return to_dense(file, *g);
    throw grid_error(quoted(file) + ": holds no grid named " + quote(name));
}

grid_data read_vdb_grid(const std::filesystem::path& file, const std::string& grid_name) {
    return read_vdb_grid(file, [&](const std::vector<vdb_grid_info>&) { return grid_name; });
}

#else

namespace {

[[noreturn]] void unsupported(const std::filesystem::path& file) {
    throw grid_error(quoted(file) +
                     ": this build reads no OpenVDB files (it was configured without OpenVDB, "
                     "Debian's libopenvdb-dev); convert the grid to NRRD or raw");
}

}  // namespace

bool vdb_supported() noexcept { return false; }

std::vector<vdb_grid_info> list_vdb_grids(const std::filesystem::path& file) { unsupported(file); }

grid_data read_vdb_grid(const std::filesystem::path& file, const vdb_grid_chooser&) {
    unsupported(file);
}

grid_data read_vdb_grid(const std::filesystem::path& file, const std::string&) {
    unsupported(file);
}

#endif

}  // namespace brume::scene_io
