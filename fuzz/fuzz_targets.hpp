// fuzz_targets.hpp - the body of each fuzz target, shared by the libFuzzer targets
// (fuzz_*.cpp, scripts/fuzz) and the regression tests that replay every input a fuzzer ever
// found (fuzz/regressions/, tests/scene/test_fuzz_regressions.cpp and
// tests/tools/test_cli_fuzz_regressions.cpp). Each returns normally for an input that is read or
// refused with the module's own error; anything else is a finding.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

#if defined(BRUME_FUZZ_SCENE_IO)
#include <brume/scene_io/load.hpp>

namespace brume_fuzz {

namespace io = brume::scene_io;

/// The scene loader: the JSON text before the first NUL, the bytes after it as the grid files
/// g.raw, g.nrrd and g.vdb of the scene's folder (a seed names one).
inline void scene_input(const std::uint8_t* data, std::size_t size) {
    const auto [json, grid] = split(data, size);
    for (const char* name : {"g.raw", "g.nrrd", "g.vdb"}) write(name, grid);
    try {
        (void)io::parse_scene(json, scratch(), "fuzz.json");
    } catch (const io::load_error&) {
    }
}

/// The raw and NRRD readers: the first byte picks the reader and, for raw, the voxel type and
/// byte order; the next three the raw dimensions (1 to 64 each); the rest is the file.
inline void grid_input(const std::uint8_t* data, std::size_t size) {
    if (size < 4) return;
    const std::uint8_t how = data[0];
    const std::array<int, 3> dims{1 + data[1] % 64, 1 + data[2] % 64, 1 + data[3] % 64};
    const auto file =
        write("grid", std::string_view(reinterpret_cast<const char*>(data + 4), size - 4));
    try {
        if (how & 1) {
            (void)io::read_nrrd_grid(file);
        } else {
            const io::voxel_type t = (how >> 1) % 3 == 0   ? io::voxel_type::u8
                                     : (how >> 1) % 3 == 1 ? io::voxel_type::u16
                                                           : io::voxel_type::f32;
            (void)io::read_raw_grid(file, dims, t,
                                    (how & 8) ? io::byte_order::big : io::byte_order::little);
        }
    } catch (const io::grid_error&) {
    }
}

/// The OpenVDB reader: the grids listed, then the float grid the loader would choose read.
inline void vdb_input(const std::uint8_t* data, std::size_t size) {
    const auto file =
        write("grid.vdb", std::string_view(reinterpret_cast<const char*>(data), size));
    try {
        (void)io::read_vdb_grid(file, [](const std::vector<io::vdb_grid_info>& grids) {
            for (const io::vdb_grid_info& g : grids)
                if (g.value_type == "float" && !g.level_set) return g.name;
            return grids.empty() ? std::string("density") : grids.front().name;
        });
    } catch (const io::grid_error&) {
    }
}

}  // namespace brume_fuzz
#endif
