// The smoke of examples/scenes/smoke.vdb, in OpenVDB index space: a rising plume of puffs that
// leans toward +x and widens as it rises, each puff a·(1 − d²/r²)³ within its radius r. Only
// +, −, × and ÷ (no exp, no sin), so the tool that writes the grid (brume_make_vdb.cpp) and the
// test that reads it back compute the same floats, folded at compile time or not.
#pragma once

#include <array>

namespace vdb_smoke {

struct puff {
    double x, y, z;  // centre, in voxels
    double r;        // radius, in voxels
    double a;        // density at the centre
};

inline constexpr std::array<puff, 11> puffs = {{
    {14, 6, 20, 5.0, 0.9},  // the source, near the floor
    {15, 12, 20, 6.0, 0.8},
    {17, 19, 21, 7.0, 0.7},
    {20, 27, 20, 8.0, 0.6},
    {24, 35, 19, 9.0, 0.5},
    {29, 43, 20, 10.0, 0.42},
    {34, 50, 22, 11.0, 0.34},  // the plume bends over
    {40, 55, 21, 11.5, 0.26},
    {27, 30, 27, 4.0, 0.35},  // wisps off the column
    {21, 44, 12, 5.0, 0.25},
    {44, 50, 14, 6.0, 0.2},
}};

/// The index-space box [0, extent) that holds every puff; its active voxels are those with a
/// density > 0.
inline constexpr std::array<int, 3> extent = {56, 68, 40};

/// The density of voxel (i, j, k).
inline float density(int i, int j, int k) {
    double sum = 0.0;
    for (const puff& p : puffs) {
        const double dx = i - p.x, dy = j - p.y, dz = k - p.z;
        const double q = (dx * dx + dy * dy + dz * dz) / (p.r * p.r);
        if (q < 1.0) {
            const double t = 1.0 - q;
            sum += p.a * t * t * t;
        }
    }
    return float(sum);
}

}  // namespace vdb_smoke
