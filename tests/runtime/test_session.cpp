// gpu::session: the one place the programs and tests open their GPU paths. What it opens,
// what it says of the device and its clock, and its skip policy (no driver: a skip; a device
// named that does not exist: an error, never a skip).
#include <doctest/doctest.h>

#include "gpu_test.hpp"

namespace gpu = brume::gpu;

TEST_CASE("a session opens the paths asked for, once, and names the device and its clock") {
    gpu::session_options o;
    o.gles = false;
    gpu::session s(o);
    CHECK_FALSE(s.asked(gpu::gpu_path::gles));
    CHECK_FALSE(s.open(gpu::gpu_path::gles));
    CHECK(s.gles() == nullptr);
    CHECK(s.failure(gpu::gpu_path::gles) == nullptr);  // not asked for: no failure
    CHECK_FALSE(s.skipped(gpu::gpu_path::gles));
    if (s.skipped(gpu::gpu_path::vulkan)) gpu::test::skip(*s.failure(gpu::gpu_path::vulkan));
    REQUIRE(s.open(gpu::gpu_path::vulkan));
    CHECK(s.failure(gpu::gpu_path::vulkan) == nullptr);
    CHECK(s.device_name(gpu::gpu_path::vulkan) == s.vulkan()->device().name);
    CHECK(s.device_description(gpu::gpu_path::vulkan).find(", Vulkan ") != std::string::npos);
    const std::string clock = s.timing_method(gpu::gpu_path::vulkan);
    CHECK(clock.find(s.vulkan()->timestamps() ? "timestamp queries" : "wall time") == 0);

    gpu::session_options wall = o;
    wall.device_clocks = false;
    gpu::session w(wall);
    REQUIRE(w.open(gpu::gpu_path::vulkan));
    CHECK_FALSE(w.vulkan()->timestamps());
    CHECK(w.timing_method(gpu::gpu_path::vulkan) ==
          "wall time from vkQueueSubmit to its fence (timestamp queries not used)");
}

TEST_CASE("a device named that does not exist is the session's failure, never a skip") {
    gpu::session_options o;
    o.gles = false;
    o.vulkan_device = "no such device, brume test";
    gpu::session s(o);
    REQUIRE(s.failure(gpu::gpu_path::vulkan) != nullptr);
    CHECK_FALSE(s.open(gpu::gpu_path::vulkan));
    const gpu::error& e = *s.failure(gpu::gpu_path::vulkan);
    if (e.unavailable()) gpu::test::skip(e);  // no Vulkan at all: nothing to name
    CHECK(e.error_kind() == gpu::error::kind::not_found);
    CHECK_FALSE(s.skipped(gpu::gpu_path::vulkan));
    CHECK(std::string(e.what()).find("no such device, brume test") != std::string::npos);
}

TEST_CASE("a session's GLES path names its renderer and its clock") {
    gpu::session_options o;
    o.vulkan = false;
    gpu::session s(o);
    if (s.skipped(gpu::gpu_path::gles)) gpu::test::skip(*s.failure(gpu::gpu_path::gles));
    REQUIRE(s.open(gpu::gpu_path::gles));
    CHECK(s.device_name(gpu::gpu_path::gles) == s.gles()->info().renderer);
    CHECK(s.device_description(gpu::gpu_path::gles).find(", EGL ") != std::string::npos);
    CHECK(s.timing_method(gpu::gpu_path::gles)
              .find(s.gles()->info().timer_query ? "GL_TIME_ELAPSED_EXT" : "wall time") == 0);
}
