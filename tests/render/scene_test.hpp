// Shared by the scene render tests: the example scenes and the two GPU backends as doctest
// template parameters (the double instantiation is brume::render::double_pixels).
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
