// Internal to brume::gpu's Vulkan path (runtime/src/vulkan_*.cpp), split as the GLES path is:
//   vulkan_loader.cpp  the loader (dlopen, never linked), the instance and its entry points,
//                      the error helpers
//   vulkan_device.cpp  the physical devices, the choice of one (vulkan_options::device,
//                      BRUME_VULKAN_DEVICE, automatic), the context and its device
//   vulkan_jobs.cpp    a compute job: its checks, pipeline, buffers, images and submission
// Every entry point is fetched through vkGetInstanceProcAddr / vkGetDeviceProcAddr, so nothing
// links against libvulkan and a machine without it gets error::kind::unavailable.
#pragma once

#define VK_NO_PROTOTYPES
#include <vulkan/vulkan.h>

#include <brume/gpu/error.hpp>
#include <brume/gpu/spirv_interface.hpp>
#include <brume/gpu/vulkan.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace brume::gpu::vk_internal {

inline constexpr const char* api = "vulkan";
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t);
[[noreturn]] void fail(error::kind k, std::string step, std::string detail, int code = 0);
error::kind kind_of(VkResult r);
// Throws unless `r` is VK_SUCCESS (or another non-negative, i.e. successful, code).
void check(VkResult r, const std::string& step, const char* call);
std::string version_string(std::uint32_t v);
std::string lower(std::string s);

// ---------------------------------------------------------------------------------------------
// The loader, opened once per process and never closed (see dynlib.hpp).
// ---------------------------------------------------------------------------------------------
struct loader {
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    std::string why;  // why it could not be loaded
};

const loader& vulkan_loader();

#define BRUME_VK_INSTANCE_FUNCTIONS(X)          \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkGetPhysicalDeviceFormatProperties)      \
    X(vkEnumerateDeviceExtensionProperties)     \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)

#define BRUME_VK_DEVICE_FUNCTIONS(X)  \
    X(vkDestroyDevice)                \
    X(vkGetDeviceQueue)               \
    X(vkDeviceWaitIdle)               \
    X(vkCreateBuffer)                 \
    X(vkDestroyBuffer)                \
    X(vkGetBufferMemoryRequirements)  \
    X(vkAllocateMemory)               \
    X(vkFreeMemory)                   \
    X(vkBindBufferMemory)             \
    X(vkMapMemory)                    \
    X(vkUnmapMemory)                  \
    X(vkFlushMappedMemoryRanges)      \
    X(vkInvalidateMappedMemoryRanges) \
    X(vkCreateShaderModule)           \
    X(vkDestroyShaderModule)          \
    X(vkCreateDescriptorSetLayout)    \
    X(vkDestroyDescriptorSetLayout)   \
    X(vkCreatePipelineLayout)         \
    X(vkDestroyPipelineLayout)        \
    X(vkCreateComputePipelines)       \
    X(vkDestroyPipeline)              \
    X(vkCreateDescriptorPool)         \
    X(vkDestroyDescriptorPool)        \
    X(vkAllocateDescriptorSets)       \
    X(vkUpdateDescriptorSets)         \
    X(vkCreateCommandPool)            \
    X(vkDestroyCommandPool)           \
    X(vkAllocateCommandBuffers)       \
    X(vkFreeCommandBuffers)           \
    X(vkBeginCommandBuffer)           \
    X(vkEndCommandBuffer)             \
    X(vkCmdBindPipeline)              \
    X(vkCmdBindDescriptorSets)        \
    X(vkCmdPushConstants)             \
    X(vkCmdDispatch)                  \
    X(vkCmdPipelineBarrier)           \
    X(vkCmdCopyBufferToImage)         \
    X(vkCreateImage)                  \
    X(vkDestroyImage)                 \
    X(vkGetImageMemoryRequirements)   \
    X(vkBindImageMemory)              \
    X(vkCreateImageView)              \
    X(vkDestroyImageView)             \
    X(vkCreateSampler)                \
    X(vkDestroySampler)               \
    X(vkCreateFence)                  \
    X(vkDestroyFence)                 \
    X(vkWaitForFences)                \
    X(vkQueueSubmit)                  \
    X(vkCreateQueryPool)              \
    X(vkDestroyQueryPool)             \
    X(vkCmdResetQueryPool)            \
    X(vkCmdWriteTimestamp)            \
    X(vkGetQueryPoolResults)

#define BRUME_VK_MEMBER(name) PFN_##name name = nullptr;

// An instance and its entry points. Destroys the instance when it goes.
struct instance {
    VkInstance handle = VK_NULL_HANDLE;
    std::uint32_t api_version = VK_API_VERSION_1_0;
    BRUME_VK_INSTANCE_FUNCTIONS(BRUME_VK_MEMBER)
    PFN_vkGetPhysicalDeviceProperties2 vkGetPhysicalDeviceProperties2 = nullptr;

    instance();
    ~instance();
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;
};

struct physical_device {
    VkPhysicalDevice handle;
    vulkan_device_info info;
    VkPhysicalDeviceProperties properties;
    std::uint32_t compute_family;
};

}  // namespace brume::gpu::vk_internal

namespace brume::gpu {

using namespace vk_internal;

// ---------------------------------------------------------------------------------------------
// The context
// ---------------------------------------------------------------------------------------------
struct vulkan_context::impl {
    std::unique_ptr<instance> inst;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    vulkan_device_info info;
    std::string chosen_by;
    VkPhysicalDeviceLimits limits{};
    VkPhysicalDeviceMemoryProperties memory{};
    std::uint32_t api_version = VK_API_VERSION_1_0;  // min(instance, device)
    std::uint32_t family = 0;
    bool validate_spirv = true;

    VkDevice device = VK_NULL_HANDLE;
    BRUME_VK_DEVICE_FUNCTIONS(BRUME_VK_MEMBER)
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    // Two timestamps around each dispatch (runs are serialised); null without timestamps.
    VkQueryPool timestamp_pool = VK_NULL_HANDLE;

    struct pipeline {
        VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
        VkPipelineLayout layout = VK_NULL_HANDLE;
        VkPipeline handle = VK_NULL_HANDLE;
    };
    // SPIR-V, entry point, buffer count, push-constant bytes, (binding, dimensions) per image.
    using key = std::tuple<std::vector<std::uint32_t>, std::string, std::size_t, std::uint32_t,
                           std::vector<std::pair<std::uint32_t, int>>>;
    std::map<key, pipeline> pipelines;
    static constexpr std::size_t max_cached_pipelines = 64;

    std::mutex mutex;
    bool lost = false;

    impl() = default;
    impl(const impl&) = delete;
    impl& operator=(const impl&) = delete;
    ~impl() {
        if (device) {
            vkDeviceWaitIdle(device);
            clear_pipelines();
            if (timestamp_pool) vkDestroyQueryPool(device, timestamp_pool, nullptr);
            if (pool) vkDestroyCommandPool(device, pool, nullptr);
            vkDestroyDevice(device, nullptr);
        }
    }

    void destroy(pipeline& p) {
        if (p.handle) vkDestroyPipeline(device, p.handle, nullptr);
        if (p.layout) vkDestroyPipelineLayout(device, p.layout, nullptr);
        if (p.set_layout) vkDestroyDescriptorSetLayout(device, p.set_layout, nullptr);
        p = {};
    }
    void clear_pipelines() {
        for (auto& [k, p] : pipelines) destroy(p);
        pipelines.clear();
    }

    void create_timestamp_pool() {
        VkQueryPoolCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = 2;
        check(vkCreateQueryPool(device, &qi, nullptr, &timestamp_pool), "create timestamp queries",
              "vkCreateQueryPool");
    }
    // Device seconds between the two timestamps of the last run.
    double dispatch_seconds() {
        std::uint64_t t[2] = {0, 0};
        check(vkGetQueryPoolResults(device, timestamp_pool, 0, 2, sizeof t, t, sizeof t[0],
                                    VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
              "read the timestamps", "vkGetQueryPoolResults");
        const std::uint32_t bits = info.timestamp_valid_bits;
        const std::uint64_t mask = bits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << bits) - 1;
        return double((t[1] - t[0]) & mask) * info.timestamp_period_ns * 1e-9;
    }

    void create_device() {
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo q{};
        q.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        q.queueFamilyIndex = family;
        q.queueCount = 1;
        q.pQueuePriorities = &priority;
        VkDeviceCreateInfo dci{};
        dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &q;
        check(inst->vkCreateDevice(physical, &dci, nullptr, &device), "create device",
              "vkCreateDevice");
#define BRUME_VK_LOAD_DEVICE(name) \
    name = reinterpret_cast<PFN_##name>(inst->vkGetDeviceProcAddr(device, #name));
        BRUME_VK_DEVICE_FUNCTIONS(BRUME_VK_LOAD_DEVICE)
#undef BRUME_VK_LOAD_DEVICE
        if (!vkDestroyDevice || !vkDeviceWaitIdle) {
            // Nothing can release the device: leave it to the process.
            device = VK_NULL_HANDLE;
            fail(error::kind::failed, "load device functions", "vkDestroyDevice is missing");
        }
#define BRUME_VK_REQUIRE(name) \
    if (!name) fail(error::kind::failed, "load device functions", #name " is missing");
        BRUME_VK_DEVICE_FUNCTIONS(BRUME_VK_REQUIRE)
#undef BRUME_VK_REQUIRE
        vkGetDeviceQueue(device, family, 0, &queue);

        VkCommandPoolCreateInfo pi{};
        pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pi.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
        pi.queueFamilyIndex = family;
        check(vkCreateCommandPool(device, &pi, nullptr, &pool), "create command pool",
              "vkCreateCommandPool");
    }

    void validate(const compute_job& job, const std::string& step) const;
    // A cached pipeline, or one made by the steps below, in order.
    const pipeline& get_pipeline(const compute_job& job, std::uint32_t push_bytes, bool& cached);
    spirv_interface check_spirv(const compute_job& job) const;
    void check_interface(const compute_job& job, const spirv_interface& iface,
                         std::uint32_t push_bytes) const;
    pipeline create_pipeline(const compute_job& job, std::uint32_t push_bytes);

    // What one run creates, released when the run ends, whatever happens.
    struct run_resources {
        impl& self;
        struct buf {
            VkBuffer buffer = VK_NULL_HANDLE;
            VkDeviceMemory memory = VK_NULL_HANDLE;
            void* mapped = nullptr;
            bool coherent = true;
        };
        std::vector<buf> buffers;
        struct img {
            buf staging;
            VkImage image = VK_NULL_HANDLE;
            VkDeviceMemory memory = VK_NULL_HANDLE;
            VkImageView view = VK_NULL_HANDLE;
            VkSampler sampler = VK_NULL_HANDLE;
        };
        std::vector<img> images;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        ~run_resources() {
            VkDevice d = self.device;
            if (fence) self.vkDestroyFence(d, fence, nullptr);
            if (cmd) self.vkFreeCommandBuffers(d, self.pool, 1, &cmd);
            if (pool) self.vkDestroyDescriptorPool(d, pool, nullptr);
            auto release = [&](buf& b) {
                if (b.mapped) self.vkUnmapMemory(d, b.memory);
                if (b.buffer) self.vkDestroyBuffer(d, b.buffer, nullptr);
                if (b.memory) self.vkFreeMemory(d, b.memory, nullptr);
            };
            for (auto& b : buffers) release(b);
            for (auto& i : images) {
                if (i.sampler) self.vkDestroySampler(d, i.sampler, nullptr);
                if (i.view) self.vkDestroyImageView(d, i.view, nullptr);
                if (i.image) self.vkDestroyImage(d, i.image, nullptr);
                if (i.memory) self.vkFreeMemory(d, i.memory, nullptr);
                release(i.staging);
            }
        }
    };
    // Steps of run(), in order.
    void create_buffers(const compute_job& job, run_resources& res);
    void create_images(const compute_job& job, run_resources& res);
    // A host-visible memory type for a buffer (cached when read back, else coherent).
    std::uint32_t memory_type(std::uint32_t bits, bool read_back, VkDeviceSize size,
                              const std::string& step) const;
    // A memory type for an image, device-local when there is one.
    std::uint32_t image_memory_type(std::uint32_t bits, VkDeviceSize size,
                                    const std::string& step) const;
    // A mapped host-visible buffer of `size` bytes with `usage`.
    void create_host_buffer(run_resources::buf& b, VkDeviceSize size, VkBufferUsageFlags usage,
                            bool read_back, const std::string& step);
    VkDescriptorSet bind_buffers(const compute_job& job, const pipeline& pipe, run_resources& res);
    void record_commands(const compute_job& job, const pipeline& pipe, VkDescriptorSet set,
                         std::uint32_t push_bytes, run_resources& res);
    void upload_images(const compute_job& job, run_resources& res);
    void submit_and_wait(run_resources& res);
    void read_back(const compute_job& job, const run_resources& res);
    compute_stats run(const compute_job& job);
};

}  // namespace brume::gpu
