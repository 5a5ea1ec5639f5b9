// brume/gpu/device_time.hpp - whether a time the device reported can stand for the work.
//
// A GPU's own clock (Vulkan timestamps around a dispatch, a GLES GL_TIME_ELAPSED_EXT query
// around a draw) is the better measure of a shader's cost, but a driver can answer nonsense
// without flagging it: Mesa's llvmpipe answers a time-elapsed query whose begin no rasterizer
// thread recorded with the end timestamp itself (its result is end − UINT64_MAX, that is the
// monotonic clock since boot), and GL_GPU_DISJOINT_EXT stays false. The host's wall clock
// around the same work encloses it, so it bounds any honest device time from above, and work
// that took measurable wall time cannot have taken no device time. A device time that breaks
// either bound is not used: the wall time is, and the method says why.
#pragma once

namespace brume::gpu {

enum class device_time_verdict {
    plausible,   // used
    absent,      // no query was made (NaN): the wall time, as on a device without queries
    not_finite,  // negative, infinite
    above_wall,  // longer than the wall time measured around the same work
    zero,        // zero for work whose wall time was at least min_measurable_wall_s
};

/// Slack of the upper bound: the device's clock and the host's steady clock are different
/// counters, each rounded to its tick, so an honest device time may pass the wall time by a
/// few ticks. A device time above wall_s · (1 + above_wall_relative) + above_wall_absolute_s
/// is refused.
inline constexpr double above_wall_relative = 0.01;
inline constexpr double above_wall_absolute_s = 10e-6;
/// Wall time from which a device time of zero (or less) is implausible: any dispatch or draw
/// that costs this much host time covers at least one device tick.
inline constexpr double min_measurable_wall_s = 50e-6;

/// The verdict on device_s (NaN: no query) for work that took wall_s by the host's clock.
device_time_verdict judge_device_time(double device_s, double wall_s) noexcept;

/// The device clocks brume reads.
enum class device_clock {
    vulkan_timestamp,  // two vkCmdWriteTimestamp around the dispatch: method "timestamp"
    gles_timer_query,  // GL_TIME_ELAPSED_EXT around the draw: method "timer_query"
};

/// How the time chosen for this verdict was measured: "timestamp" or "timer_query" when
/// plausible; "wall" when absent; otherwise "wall (timestamp implausible: above the wall
/// time)" and the like, naming the clock and the bound it broke. The strings are static.
const char* timing_method(device_time_verdict v, device_clock clock) noexcept;

}  // namespace brume::gpu
