// Shared by the scene render tests: the example scenes, the double instantiation and the two
// GPU backends as doctest template parameters.
#pragma once

#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "gpu_test.hpp"

namespace scene_test {

namespace sc = brume::scenes;
using brume::render::image;
using brume::render::scene_program;

inline sc::scene example(const std::string& name) {
    return brume::scene_io::load_scene(std::filesystem::path(BRUME_SOURCE_DIR) / "examples" /
                                       "scenes" / (name + ".json"));
}

/// A scene's grid in double, read exactly (voxel 0 of a one-voxel grid without one).
struct double_grid {
    std::vector<double> voxels;
    brume::dense_grid_view<double> view;
    explicit double_grid(const sc::scene& s) {
        const auto* g = std::get_if<sc::density_grid>(&s.medium);
        voxels = g ? std::vector<double>(g->densities.begin(), g->densities.end())
                   : std::vector<double>{0.0};
        view = {voxels.data(), g ? g->dimensions[0] : 1, g ? g->dimensions[1] : 1,
                g ? g->dimensions[2] : 1};
    }
    double operator()(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) const {
        return brume::sample_grid_exact<double>(view, p, lo, hi, view.nx, view.ny, view.nz);
    }
};

struct vulkan {
    static constexpr const char* name = "vulkan";
    static image run(const scene_program& p, const sc::scene& s) {
        return run_scene_vulkan(brume::gpu::test::vulkan(), p, s);
    }
};
struct gles {
    static constexpr const char* name = "gles";
    static image run(const scene_program& p, const sc::scene& s) {
        return run_scene_gles(brume::gpu::test::gles(), p, s);
    }
};

}  // namespace scene_test

TYPE_TO_STRING(scene_test::vulkan);
TYPE_TO_STRING(scene_test::gles);
