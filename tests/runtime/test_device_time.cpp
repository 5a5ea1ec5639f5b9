// brume/gpu/device_time.hpp: a device-reported time is used only where the wall time around the
// same work allows it; otherwise the wall time is, and the method says why.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include <brume/gpu/device_time.hpp>

namespace gpu = brume::gpu;
using gpu::device_time_verdict;

TEST_CASE("a device time within the wall time around it is plausible") {
    CHECK(gpu::judge_device_time(0.010, 0.012) == device_time_verdict::plausible);
    CHECK(gpu::judge_device_time(0.012, 0.012) == device_time_verdict::plausible);
    // The clocks' ticks: a little above the wall time is allowed, 1 % and 10 us.
    CHECK(gpu::judge_device_time(0.012 * 1.009, 0.012) == device_time_verdict::plausible);
    CHECK(gpu::judge_device_time(0.0, 1e-5) ==
          device_time_verdict::plausible);  // too short to tell
}

TEST_CASE("an implausible device time falls back to the wall time, and the method says why") {
    const double nan = std::numeric_limits<double>::quiet_NaN(),
                 inf = std::numeric_limits<double>::infinity();
    // llvmpipe's lost query begin: the monotonic clock since boot for a 116 ms draw.
    CHECK(gpu::judge_device_time(841.3095, 0.1165) == device_time_verdict::above_wall);
    CHECK(gpu::judge_device_time(0.012 * 1.02, 0.012) == device_time_verdict::above_wall);
    CHECK(gpu::judge_device_time(0.0, 0.0201) == device_time_verdict::zero);
    CHECK(gpu::judge_device_time(0.0, gpu::min_measurable_wall_s) == device_time_verdict::zero);
    CHECK(gpu::judge_device_time(-1e-3, 0.01) == device_time_verdict::not_finite);
    CHECK(gpu::judge_device_time(inf, 0.01) == device_time_verdict::not_finite);
    CHECK(gpu::judge_device_time(nan, 0.01) == device_time_verdict::absent);

    using gpu::device_clock;
    CHECK(std::string(gpu::timing_method(device_time_verdict::plausible,
                                         device_clock::vulkan_timestamp)) == "timestamp");
    CHECK(std::string(gpu::timing_method(device_time_verdict::plausible,
                                         device_clock::gles_timer_query)) == "timer_query");
    CHECK(std::string(gpu::timing_method(device_time_verdict::absent,
                                         device_clock::gles_timer_query)) == "wall");
    CHECK(std::string(gpu::timing_method(device_time_verdict::above_wall,
                                         device_clock::gles_timer_query)) ==
          "wall (timer_query implausible: above the wall time)");
    CHECK(std::string(
              gpu::timing_method(device_time_verdict::zero, device_clock::vulkan_timestamp)) ==
          "wall (timestamp implausible: zero)");
}
