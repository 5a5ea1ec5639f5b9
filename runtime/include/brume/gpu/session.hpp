// brume/gpu/session.hpp - the GPU paths a program uses, opened once, in one place: which of
// Vulkan and GLES to open (and with which device, platform and clocks), the skip policy (a
// machine without a driver or device skips a path; anything else is an error the caller
// sees), the device's name and how its times are taken. `brume report`, `brume check`,
// `brume report --kernels`, `brume render`, brume-scenes and the tests all open
// their contexts through it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

namespace brume::gpu {

enum class gpu_path { vulkan, gles };

const char* path_name(gpu_path p);  // "vulkan", "gles"

struct session_options {
    bool vulkan = true;  ///< open the Vulkan path
    bool gles = true;    ///< open the GLES path
    /// "" (the default): BRUME_VULKAN_DEVICE when set, else automatic; else an index or a name
    /// substring (vulkan_options::device).
    std::string vulkan_device;
    /// "" (the default): BRUME_EGL_PLATFORM when set, else auto (gles_options::platform).
    std::string egl_platform;
    /// Time with the device's own clocks where it has them (Vulkan timestamps, GLES
    /// EXT_disjoint_timer_query); false: wall time only.
    bool device_clocks = true;
};

/// The contexts of one program, each opened at most once, when the session is made. A path
/// that was not asked for, or failed to open, has no context; failure() says why.
class session {
public:
    explicit session(const session_options& o = {});
    ~session();
    session(const session&) = delete;
    session& operator=(const session&) = delete;

    const session_options& options() const noexcept { return options_; }

    /// The open context, or nullptr (not asked for, or it failed to open).
    vulkan_context* vulkan() noexcept { return vk_.get(); }
    gles_context* gles() noexcept { return gl_.get(); }
    bool open(gpu_path p) const noexcept {
        return p == gpu_path::vulkan ? vk_ != nullptr : gl_ != nullptr;
    }
    bool asked(gpu_path p) const noexcept {
        return p == gpu_path::vulkan ? options_.vulkan : options_.gles;
    }

    /// Why a path asked for did not open: nullptr when it is open or was not asked for.
    const error* failure(gpu_path p) const noexcept;
    /// The skip policy: the path was asked for and the machine lacks it (no loader, driver,
    /// EGL vendor or device): a skip, never a failure. Any other failure (a device named that
    /// does not exist, a driver error) is not a skip.
    bool skipped(gpu_path p) const noexcept;

    /// The device in a few words: "llvmpipe (LLVM 15.0.6, 256 bits)".
    std::string device_name(gpu_path p) const;
    /// The device, its driver and API version: "llvmpipe (...) [llvmpipe Mesa 22.3.6], Vulkan
    /// 1.3.230" / "llvmpipe (...) [OpenGL ES 3.2 Mesa 22.3.6, EGL surfaceless]".
    std::string device_description(gpu_path p) const;
    /// How a job's time is taken on this path: the device clock where there is one (and it is
    /// used), else the wall time around the finished submission, with the reason.
    std::string timing_method(gpu_path p) const;

private:
    session_options options_;
    std::unique_ptr<vulkan_context> vk_;
    std::unique_ptr<gles_context> gl_;
    std::optional<error> vk_error_, gl_error_;
};

}  // namespace brume::gpu
