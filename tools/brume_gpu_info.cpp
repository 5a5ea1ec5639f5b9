// brume-gpu-info: what the GPU runtime finds on this machine and how long setting it up takes.
// Honours BRUME_VULKAN_DEVICE and BRUME_EGL_PLATFORM like every other user of brume::gpu.
// Exit code: 1 when something failed, 77 when neither API is available (no loader, driver or
// display), 0 otherwise.
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include <chrono>
#include <cstdio>

namespace gpu = brume::gpu;

namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

int main() {
    int unavailable = 0, failed = 0;
    auto report = [&](const gpu::error& e) {
        std::printf("  %s: %s\n", std::string(gpu::to_string(e.error_kind())).c_str(), e.what());
        (e.unavailable() ? unavailable : failed)++;
    };

    std::printf("Vulkan\n");
    try {
        for (const auto& d : gpu::vulkan_devices())
            std::printf("  device %u: %s (%s, Vulkan %s, driver \"%s\" \"%s\"%s)\n", d.index,
                        d.name.c_str(), d.type.c_str(), d.api_version.c_str(),
                        d.driver_name.c_str(), d.driver_info.c_str(),
                        d.compute ? "" : ", no compute queue");
        const auto t = std::chrono::steady_clock::now();
        gpu::vulkan_context vk;
        std::printf("  chosen (%s): device %u, %s; instance + device in %.1f ms\n",
                    vk.chosen_by().c_str(), vk.device().index, vk.device().name.c_str(),
                    ms_since(t));
    } catch (const gpu::error& e) {
        report(e);
    }

    std::printf("EGL + OpenGL ES\n");
    try {
        const auto t = std::chrono::steady_clock::now();
        gpu::gles_context gl;
        const auto& i = gl.info();
        std::printf("  platform %s%s%s, EGL %s (%s)\n", i.platform.c_str(),
                    i.egl_device.empty() ? "" : ", device ", i.egl_device.c_str(),
                    i.egl_version.c_str(), i.egl_vendor.c_str());
        std::printf("  GL_RENDERER %s\n  GL_VERSION %s\n  GL_SHADING_LANGUAGE_VERSION %s\n",
                    i.renderer.c_str(), i.version.c_str(), i.glsl_version.c_str());
        std::printf("  RGBA32F rendering: %s; display + context in %.1f ms\n",
                    i.color_buffer_float ? "yes" : "no", ms_since(t));
    } catch (const gpu::error& e) {
        report(e);
    }
    return failed ? 1 : unavailable == 2 ? 77 : 0;
}
