// brume/kernels.hpp - every public kernel's description (brume/kernel.hpp), in library order.
//
// Each header lists its kernels (`phase_kernels`, ...); this is their concatenation, the one
// list that the generator's registry, the interpreter tests, the conformance check,
// shaders/README.md and the numerics measurement iterate. A new kernel goes into its header's
// list; a new header adds its list here.
#pragma once

#include "camera.hpp"
#include "emission.hpp"
#include "fog.hpp"
#include "geometry.hpp"
#include "grid.hpp"
#include "homogeneous.hpp"
#include "kernel.hpp"
#include "march.hpp"
#include "medium.hpp"
#include "noise.hpp"
#include "phase.hpp"
#include "transmittance.hpp"

namespace brume {

using all_kernels =
    kernel::concat<transmittance_kernels, phase_kernels, medium_kernels, emission_kernels,
                   geometry_kernels, grid_kernels, fog_kernels, homogeneous_kernels, march_kernels,
                   noise_kernels, camera_kernels>;

namespace kernel {

/// The names of all_kernels, in order.
inline std::vector<std::string> names() {
    std::vector<std::string> v;
    all_kernels::for_each([&]<class K>() { v.emplace_back(K::name); });
    return v;
}

}  // namespace kernel

}  // namespace brume
