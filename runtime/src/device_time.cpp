#include "brume/gpu/device_time.hpp"

#include <cmath>

namespace brume::gpu {

device_time_verdict judge_device_time(double device_s, double wall_s) noexcept {
    if (std::isnan(device_s)) return device_time_verdict::absent;
    if (!std::isfinite(device_s) || device_s < 0) return device_time_verdict::not_finite;
    if (device_s > wall_s * (1 + above_wall_relative) + above_wall_absolute_s)
        return device_time_verdict::above_wall;
    if (device_s == 0 && wall_s >= min_measurable_wall_s) return device_time_verdict::zero;
    return device_time_verdict::plausible;
}

const char* timing_method(device_time_verdict v, device_clock clock) noexcept {
    const bool vk = clock == device_clock::vulkan_timestamp;
    switch (v) {
        case device_time_verdict::plausible:
            return vk ? "timestamp" : "timer_query";
        case device_time_verdict::absent:
            return "wall";
        case device_time_verdict::not_finite:
            return vk ? "wall (timestamp implausible: negative or not finite)"
                      : "wall (timer_query implausible: negative or not finite)";
        case device_time_verdict::above_wall:
            return vk ? "wall (timestamp implausible: above the wall time)"
                      : "wall (timer_query implausible: above the wall time)";
        case device_time_verdict::zero:
            return vk ? "wall (timestamp implausible: zero)"
                      : "wall (timer_query implausible: zero)";
    }
    return "wall";
}

}  // namespace brume::gpu
