// Helpers shared by the GPU runtime tests: one context per process, and the skip convention.
//
// When the runtime reports gpu::error::kind::unavailable (no Vulkan loader or driver, no EGL
// vendor or display, no device at all), the test prints "SKIPPED: <reason>" and the process
// exits with 77, which CTest shows as "Skipped" (the reason is in the test's output:
// ctest -V or Testing/Temporary/LastTest.log). Every other gpu::error propagates and fails
// the test, in particular kind::not_found: a device or platform that was asked for by name
// (BRUME_VULKAN_DEVICE, BRUME_EGL_PLATFORM) and is missing is a failure, not a skip.
#pragma once

#include <brume/gpu/gles.hpp>
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <utility>

namespace brume::gpu::test {

inline constexpr int skip_exit_code = 77;

[[noreturn]] inline void skip(const error& e) {
    std::printf("SKIPPED: %s\n", e.what());
    std::fflush(stdout);
    std::fprintf(stderr, "SKIPPED: %s\n", e.what());
    std::fflush(stderr);
    std::exit(skip_exit_code);
}

// Calls f(); an `unavailable` gpu::error from it skips the test, anything else propagates.
template <class F>
decltype(auto) or_skip(F&& f) {
    try {
        return std::forward<F>(f)();
    } catch (const error& e) {
        if (e.unavailable()) skip(e);
        throw;
    }
}

inline double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The process's session of one path, opened on first use (and timed, for the logs): the
/// skip policy is the session's (gpu::session::skipped), any other failure propagates.
inline session& session_of(gpu_path p) {
    const auto open = [](gpu_path path) {
        const auto t = std::chrono::steady_clock::now();
        session_options o;
        o.vulkan = path == gpu_path::vulkan;
        o.gles = path == gpu_path::gles;
        auto s = std::make_unique<session>(o);
        if (s->skipped(path)) skip(*s->failure(path));
        if (const error* e = s->failure(path)) throw *e;
        std::printf("%s: %s, created in %.1f ms\n", path_name(path),
                    s->device_description(path).c_str(), 1e3 * seconds_since(t));
        return s;
    };
    if (p == gpu_path::vulkan) {
        static std::unique_ptr<session> vk = open(gpu_path::vulkan);
        return *vk;
    }
    static std::unique_ptr<session> gl = open(gpu_path::gles);
    return *gl;
}

inline vulkan_context& vulkan() {
    session& s = session_of(gpu_path::vulkan);
    static const bool logged = [&] {
        std::printf("vulkan: %s, chosen %s\n", s.vulkan()->device().type.c_str(),
                    s.vulkan()->chosen_by().c_str());
        return true;
    }();
    (void)logged;
    return *s.vulkan();
}

inline gles_context& gles() {
    session& s = session_of(gpu_path::gles);
    static const bool logged = [&] {
        const gles_info& i = s.gles()->info();
        std::printf("gles: platform %s%s%s | EGL %s %s\n", i.platform.c_str(),
                    i.egl_device.empty() ? "" : " ", i.egl_device.c_str(), i.egl_vendor.c_str(),
                    i.egl_version.c_str());
        return true;
    }();
    (void)logged;
    return *s.gles();
}

}  // namespace brume::gpu::test
