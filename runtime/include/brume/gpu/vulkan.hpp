// brume::gpu::vulkan_context: run a SPIR-V compute shader on storage buffers and sampled images,
// and read the buffers back.
//
//     brume::gpu::vulkan_context vk;                   // instance + device, created once
//     std::vector<float> in(n), out(n);
//     brume::gpu::compute_job job;
//     job.spirv = words;                               // std::span<const std::uint32_t>
//     job.buffers = {brume::gpu::in(in), brume::gpu::out(out)};
//     job.push(std::uint32_t(n));                      // push constants, see below
//     brume::gpu::texture_image grid;                  // a sampled 3D image (image.hpp)
//     grid.width = grid.height = grid.depth = 32;
//     grid.format = brume::gpu::texel_format::r32f;
//     grid.floats = density;                          // 32 * 32 * 32 floats, x fastest
//     job.images = {{2, grid}};                        // binding 2: after buffers 0 and 1
//     job.groups = {(n + 255) / 256, 1, 1};
//     vk.run(job);                                     // waits; `out` now holds the result
//
// Device choice. Without a request the context takes the first discrete GPU, else the first
// integrated GPU, else a virtual GPU, else a CPU implementation (lavapipe), among the physical
// devices that have a compute queue. A request, `vulkan_options::device` or else the
// environment variable BRUME_VULKAN_DEVICE, is a decimal index into vulkan_devices() or a
// case-insensitive substring of the device name or the driver name ("llvmpipe", "nvidia").
// A request that matches nothing throws error::kind::not_found, never `unavailable`: it is a
// configuration mistake, and a test suite should fail on it rather than skip.
//
// Shader interface (the convention this runtime binds; the shader must match it):
//   * storage buffers: `layout(set = 0, binding = i) buffer ...` is job.buffers[i], for
//     i = 0..N-1, one buffer per binding (no arrays of buffers, no other sets);
//   * sampled images: `layout(set = 0, binding = b) uniform sampler1D/sampler2D/sampler3D ...`
//     is the job.images entry whose `binding` is b (a combined image sampler). An image's
//     binding must be N or more (0..N-1 are the buffers') and unique; gaps are allowed. The
//     image's `dimensions` must match the sampler's; formats and filters are in image.hpp
//     (r8 -> R8_UNORM, r16f -> R16_SFLOAT, r32f -> R32_SFLOAT, rgb32f and rgba32f ->
//     R32G32B32A32_SFLOAT). Each is a device-local, optimally tiled image with one mip level,
//     filled from a staging buffer and moved to SHADER_READ_ONLY_OPTIMAL before the dispatch;
//     its sampler clamps to the edge on every axis, uses normalised coordinates and the
//     image's filter for magnification and minification. A linear filter on a format whose
//     SAMPLED_IMAGE_FILTER_LINEAR feature the device lacks is error::kind::unsupported.
//     Compute shaders have no derivatives: sample with textureLod(s, p, 0.0) or texelFetch;
//   * the runtime checks in the SPIR-V that every binding the shader declares is one the job
//     gives, of the kind given (a storage buffer at a buffer's binding, a float combined image
//     sampler of the image's dimensions at an image's), and says which one does not match.
//     The job may give bindings the shader does not use;
//   * push constants: `layout(push_constant) uniform P { uint count; ... } p;` starts at byte
//     offset 0 and receives job.push_constants (at most 128 bytes, the smallest limit that
//     every Vulkan device guarantees; padded with zero bytes to a multiple of 4). Use std430
//     rules for the layout: a struct of 32-bit scalars in declaration order matches a C++
//     struct of the same members. A shader that declares a push-constant block larger than the
//     bytes given is refused before it runs.
//   * entry point: any name (`compute_job::entry_point`, default "main"), GLCompute model.
//
// Every buffer is host-visible memory of exactly the size given. `in` buffers are copied to the
// device before the dispatch; `out` buffers start zero-filled and are copied back after it;
// `inout` does both. run() waits for the dispatch to finish (vkWaitForFences without a time
// limit: a shader that never ends blocks run(); GPU drivers report their watchdog as
// VK_ERROR_DEVICE_LOST).
//
// SPIR-V is validated with SPIRV-Tools (for the Vulkan version in use) before it reaches the
// driver, because drivers are allowed to crash on invalid SPIR-V, and lavapipe does. Compiled
// pipelines are cached per context, keyed by the SPIR-V words, entry point, buffer count,
// image bindings and dimensions and push-constant size, so running the same shader again costs
// only buffers, images and a dispatch.
//
// Threads: one context may be used from several threads; run() calls are serialised.
#pragma once

#include <brume/gpu/device_time.hpp>
#include <brume/gpu/error.hpp>
#include <brume/gpu/image.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <ranges>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace brume::gpu {

// One physical device as the Vulkan loader reports it.
struct vulkan_device_info {
    std::uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
    std::string name;         // VkPhysicalDeviceProperties::deviceName
    std::string type;         // "discrete", "integrated", "virtual", "cpu" or "other"
    std::string driver_name;  // VkPhysicalDeviceDriverProperties::driverName, or ""
    std::string driver_info;  // ...::driverInfo, or the raw driverVersion as a number
    std::string api_version;  // the device's Vulkan version, "1.3.230"
    std::uint32_t vendor_id = 0;
    std::uint32_t device_id = 0;
    bool compute = false;  // has a queue family with VK_QUEUE_COMPUTE_BIT
    // VkPhysicalDeviceLimits::subTexelPrecisionBits: the fractional bits of a linear filter's
    // weights (4 at the least, 8 on most devices), which bound its error (image.hpp).
    std::uint32_t sub_texel_precision_bits = 0;
    // Timestamp queries on the compute queue family: its timestampValidBits (0: it has none)
    // and VkPhysicalDeviceLimits::timestampPeriod, the nanoseconds per tick.
    std::uint32_t timestamp_valid_bits = 0;
    double timestamp_period_ns = 0;
};

// All physical devices. Throws error::kind::unavailable without a loader or driver.
std::vector<vulkan_device_info> vulkan_devices();

struct vulkan_options {
    // "" (the default): use BRUME_VULKAN_DEVICE when set and non-empty, else choose
    // automatically. Otherwise a decimal index or a name substring, overriding the variable.
    std::string device;
    // Validate SPIR-V with SPIRV-Tools before handing it to the driver. Leave it on unless the
    // module is known to be valid and the ~milliseconds matter; the structural checks of the
    // interface convention (entry point, bindings, push-constant size) always run.
    bool validate_spirv = true;
    // Write a timestamp before and after each dispatch where the compute queue supports them
    // (compute_stats::dispatch_s). false: never, as on a device without timestamps.
    bool timestamps = true;
};

// One storage buffer of a compute_job: `size` bytes, filled from `upload` (zeros when null)
// and, when `download` is not null, copied back there after the dispatch.
struct buffer {
    const std::byte* upload = nullptr;
    std::byte* download = nullptr;
    std::size_t size = 0;
};

namespace detail {
template <class R>
concept byte_copyable_range = std::ranges::contiguous_range<R> && std::ranges::sized_range<R> &&
    std::is_trivially_copyable_v<std::ranges::range_value_t<R>>;

// A range whose elements can be written through and that outlives the call: an lvalue
// container or a view such as std::span<T> (an rvalue std::vector would dangle).
template <class R>
concept writable_byte_range = byte_copyable_range<R> && std::ranges::borrowed_range<R> &&
    !std::is_const_v<std::remove_reference_t<std::ranges::range_reference_t<R>>>;

template <class R>
std::size_t byte_size(R&& r) {
    return std::ranges::size(r) * sizeof(std::ranges::range_value_t<R>);
}
}  // namespace detail

// Copy `data` to the device; nothing comes back.
template <detail::byte_copyable_range R>
buffer in(const R& data) {
    return {reinterpret_cast<const std::byte*>(std::ranges::data(data)), nullptr,
            detail::byte_size(data)};
}
// A zero-filled buffer of data's size whose contents are written to `data` afterwards.
template <class R>
requires detail::writable_byte_range<R> buffer out(R&& data) {
    return {nullptr, reinterpret_cast<std::byte*>(std::ranges::data(data)),
            detail::byte_size(data)};
}
// Copy `data` to the device and the result back into it.
template <class R>
requires detail::writable_byte_range<R> buffer inout(R&& data) {
    auto* p = reinterpret_cast<std::byte*>(std::ranges::data(data));
    return {p, p, detail::byte_size(data)};
}

// A sampled image of a compute_job at `binding` of set 0 (see the interface above).
struct sampled_image {
    std::uint32_t binding = 0;
    texture_image image;
};

struct compute_job {
    std::span<const std::uint32_t> spirv;  // the module's words (host byte order)
    std::string entry_point = "main";
    std::vector<buffer> buffers;                   // buffers[i] is set 0, binding i
    std::vector<sampled_image> images;             // at their own bindings, >= buffers.size()
    std::vector<std::byte> push_constants;         // bytes at push-constant offset 0, at most 128
    std::array<std::uint32_t, 3> groups{1, 1, 1};  // vkCmdDispatch(x, y, z) workgroups

    // Sets push_constants to the bytes of `value` (a struct of uint/int/float members).
    template <class T>
    requires std::is_trivially_copyable_v<T> compute_job& push(const T& value) {
        push_constants.resize(sizeof(T));
        std::memcpy(push_constants.data(), &value, sizeof(T));
        return *this;
    }
};

// Seconds of the phases of one run(): wall clock, and the dispatch's own device time.
struct compute_stats {
    double prepare_s = 0;    // validation, pipeline (unless cached), buffers, images, upload
    double execute_s = 0;    // vkQueueSubmit until the fence signals (image copies included)
    double read_back_s = 0;  // copying `out`/`inout` buffers back, releasing resources
    bool pipeline_cached = false;
    // The dispatch alone, from timestamps written after the image uploads and after the
    // dispatch (vkCmdWriteTimestamp, BOTTOM_OF_PIPE: each waits for the commands before it),
    // the tick difference masked to timestamp_valid_bits and scaled by timestamp_period_ns.
    // NaN where the context records no timestamps (vulkan_context::timestamps()), or where
    // the difference is implausible (brume/gpu/device_time.hpp: above execute_s, or zero).
    double dispatch_s = std::numeric_limits<double>::quiet_NaN();
    // The timestamps' difference as the device gave it (NaN: none) and the verdict on it;
    // timing_method(dispatch_verdict, device_clock::vulkan_timestamp) names the method of the
    // time to use.
    double dispatch_query_s = std::numeric_limits<double>::quiet_NaN();
    device_time_verdict dispatch_verdict = device_time_verdict::absent;
};

class vulkan_context {
public:
    explicit vulkan_context(const vulkan_options& options = {});
    ~vulkan_context();
    vulkan_context(vulkan_context&&) noexcept;
    vulkan_context& operator=(vulkan_context&&) noexcept;
    vulkan_context(const vulkan_context&) = delete;
    vulkan_context& operator=(const vulkan_context&) = delete;

    const vulkan_device_info& device() const noexcept;
    // Where the choice came from: "automatic", "option" or "BRUME_VULKAN_DEVICE".
    const std::string& chosen_by() const noexcept;
    // Whether run() times its dispatch with timestamp queries: the compute queue family has
    // timestampValidBits > 0, timestampPeriod > 0, and vulkan_options::timestamps is set.
    bool timestamps() const noexcept;

    // Runs the job and waits for it. Throws gpu::error (invalid_shader as gpu::shader_error).
    // After error::kind::device_lost every later call throws device_lost again.
    compute_stats run(const compute_job& job);

private:
    struct impl;
    std::unique_ptr<impl> impl_;
};

}  // namespace brume::gpu
