// One place that opens brume's GPU paths (brume/gpu/session.hpp).
#include <brume/gpu/session.hpp>

#include <cstdio>

namespace brume::gpu {

const char* path_name(gpu_path p) { return p == gpu_path::vulkan ? "vulkan" : "gles"; }

session::session(const session_options& o) : options_(o) {
    if (o.vulkan) {
        try {
            vulkan_options vo;
            vo.device = o.vulkan_device;
            vo.timestamps = o.device_clocks;
            vk_ = std::make_unique<vulkan_context>(vo);
        } catch (const error& e) {
            vk_error_ = e;
        }
    }
    if (o.gles) {
        try {
            gles_options go;
            go.platform = o.egl_platform;
            go.timer_queries = o.device_clocks;
            gl_ = std::make_unique<gles_context>(go);
        } catch (const error& e) {
            gl_error_ = e;
        }
    }
}

session::~session() = default;

const error* session::failure(gpu_path p) const noexcept {
    const std::optional<error>& e = p == gpu_path::vulkan ? vk_error_ : gl_error_;
    return e ? &*e : nullptr;
}

bool session::skipped(gpu_path p) const noexcept {
    const error* e = failure(p);
    return e && e->unavailable();
}

std::string session::device_name(gpu_path p) const {
    if (p == gpu_path::vulkan) return vk_ ? vk_->device().name : std::string();
    return gl_ ? gl_->info().renderer : std::string();
}

std::string session::device_description(gpu_path p) const {
    if (p == gpu_path::vulkan) {
        if (!vk_) return {};
        const vulkan_device_info& d = vk_->device();
        std::string s = d.name;
        if (!d.driver_name.empty()) s += " [" + d.driver_name + " " + d.driver_info + "]";
        return s + ", Vulkan " + d.api_version;
    }
    if (!gl_) return {};
    const gles_info& i = gl_->info();
    return i.renderer + " [" + i.version + ", EGL " + i.platform + "]";
}

std::string session::timing_method(gpu_path p) const {
    if (p == gpu_path::vulkan) {
        if (!vk_) return {};
        if (vk_->timestamps()) {
            char ns[32];
            std::snprintf(ns, sizeof ns, "%.3g", double(vk_->device().timestamp_period_ns));
            return std::string("timestamp queries around the dispatch (resolution ") + ns + " ns)";
        }
        return std::string("wall time from vkQueueSubmit to its fence (") +
               (options_.device_clocks ? "the device has no timestamp queries)"
                                       : "timestamp queries not used)");
    }
    if (!gl_) return {};
    if (gl_->info().timer_query) return "GL_TIME_ELAPSED_EXT timer queries around the draw";
    return std::string("wall time from the draw call until glFinish returns (") +
           (options_.device_clocks ? "no EXT_disjoint_timer_query)" : "timer queries not used)");
}

}  // namespace brume::gpu
