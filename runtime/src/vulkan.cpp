// Vulkan compute for brume::gpu. The loader is opened with dlopen and every entry point is
// fetched through vkGetInstanceProcAddr / vkGetDeviceProcAddr, so nothing here links against
// libvulkan and a machine without it gets error::kind::unavailable.
#define VK_NO_PROTOTYPES
#include <vulkan/vulkan.h>

#include <brume/gpu/vulkan.hpp>

#include "dynlib.hpp"
#include <brume/gpu/spirv_interface.hpp>

#ifdef BRUME_HAVE_SPIRV_TOOLS
#include <spirv-tools/libspirv.hpp>
#endif

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

namespace brume::gpu {

// vk_result_name() in error.cpp spells the values out; keep it honest.
static_assert(VK_ERROR_DEVICE_LOST == -4 && VK_ERROR_OUT_OF_DEVICE_MEMORY == -2 &&
              VK_ERROR_INCOMPATIBLE_DRIVER == -9 && VK_ERROR_INVALID_SHADER_NV == -1000012000);

namespace {

constexpr const char* api = "vulkan";
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t) {
    return std::chrono::duration<double>(clock_type::now() - t).count();
}

[[noreturn]] void fail(error::kind k, std::string step, std::string detail, int code = 0) {
    throw error(k, api, std::move(step), std::move(detail), code);
}

error::kind kind_of(VkResult r) {
    switch (r) {
        case VK_ERROR_OUT_OF_HOST_MEMORY:
        case VK_ERROR_OUT_OF_DEVICE_MEMORY:
        case VK_ERROR_OUT_OF_POOL_MEMORY:
        case VK_ERROR_FRAGMENTED_POOL:
            return error::kind::out_of_memory;
        case VK_ERROR_DEVICE_LOST:
            return error::kind::device_lost;
        case VK_ERROR_INVALID_SHADER_NV:
            return error::kind::invalid_shader;
        default:
            return error::kind::failed;
    }
}

// Throws unless `r` is VK_SUCCESS (or another non-negative, i.e. successful, code).
void check(VkResult r, const std::string& step, const char* call) {
    if (r >= 0) return;
    fail(kind_of(r), step, std::string(call) + " returned " + vk_result_name(r), r);
}

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// ---------------------------------------------------------------------------------------------
// The loader, opened once per process and never closed (see dynlib.hpp).
// ---------------------------------------------------------------------------------------------
struct loader {
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    std::string why;  // why it could not be loaded
};

const loader& vulkan_loader() {
    static const loader l = [] {
        loader r;
        void* lib = detail::open_library({"libvulkan.so.1", "libvulkan.so"}, r.why);
        if (lib) {
            r.get_instance_proc_addr =
                detail::symbol<PFN_vkGetInstanceProcAddr>(lib, "vkGetInstanceProcAddr");
            if (!r.get_instance_proc_addr) r.why = "the loader has no vkGetInstanceProcAddr";
        }
        return r;
    }();
    return l;
}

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

    instance() {
        const loader& l = vulkan_loader();
        if (!l.get_instance_proc_addr)
            fail(error::kind::unavailable, "load the Vulkan loader",
                 "libvulkan.so.1 could not be opened (" + l.why + ")");
        auto enumerate_version = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
            l.get_instance_proc_addr(nullptr, "vkEnumerateInstanceVersion"));
        auto create = reinterpret_cast<PFN_vkCreateInstance>(
            l.get_instance_proc_addr(nullptr, "vkCreateInstance"));
        if (!create)
            fail(error::kind::unavailable, "load the Vulkan loader",
                 "the loader has no vkCreateInstance");
        std::uint32_t loader_version = VK_API_VERSION_1_0;
        if (enumerate_version)
            check(enumerate_version(&loader_version), "query the loader version",
                  "vkEnumerateInstanceVersion");
        // Ask for what the loader offers, up to 1.3: the device's own version caps what is used.
        api_version = std::min(VK_MAKE_API_VERSION(0, VK_API_VERSION_MAJOR(loader_version),
                                                   VK_API_VERSION_MINOR(loader_version), 0),
                               VK_API_VERSION_1_3);

        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "brume";
        app.pEngineName = "brume::gpu";
        app.apiVersion = api_version;
        VkInstanceCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        info.pApplicationInfo = &app;
        VkResult r = create(&info, nullptr, &handle);
        if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
            fail(error::kind::unavailable, "create instance",
                 std::string("vkCreateInstance returned ") + vk_result_name(r) +
                     ": no Vulkan driver (ICD) could be loaded (see /usr/share/vulkan/icd.d, "
                     "VK_DRIVER_FILES, VK_ICD_FILENAMES)",
                 r);
        check(r, "create instance", "vkCreateInstance");
        // The drivers the loader opened stay mapped after vkDestroyInstance (dynlib.hpp).
        detail::keep_loaded("libvulkan_");

#define BRUME_VK_LOAD_INSTANCE(name) \
    name = reinterpret_cast<PFN_##name>(l.get_instance_proc_addr(handle, #name));
        BRUME_VK_INSTANCE_FUNCTIONS(BRUME_VK_LOAD_INSTANCE)
#undef BRUME_VK_LOAD_INSTANCE
        if (!vkDestroyInstance) {
            handle = VK_NULL_HANDLE;  // cannot even destroy it: leave it to the process
            fail(error::kind::failed, "create instance", "vkDestroyInstance is missing");
        }
#define BRUME_VK_REQUIRE(name) \
    if (!name) fail(error::kind::failed, "load instance functions", #name " is missing");
        BRUME_VK_INSTANCE_FUNCTIONS(BRUME_VK_REQUIRE)
#undef BRUME_VK_REQUIRE
        if (api_version >= VK_API_VERSION_1_1)
            vkGetPhysicalDeviceProperties2 = reinterpret_cast<PFN_vkGetPhysicalDeviceProperties2>(
                l.get_instance_proc_addr(handle, "vkGetPhysicalDeviceProperties2"));
    }
    ~instance() {
        if (handle) vkDestroyInstance(handle, nullptr);
    }
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;
};

struct physical_device {
    VkPhysicalDevice handle;
    vulkan_device_info info;
    VkPhysicalDeviceProperties properties;
    std::uint32_t compute_family;
};

std::string type_name(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        default:
            return "other";
    }
}

int preference(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return 1;
        default:
            return 0;
    }
}

std::vector<physical_device> physical_devices(const instance& in) {
    std::uint32_t n = 0;
    check(in.vkEnumeratePhysicalDevices(in.handle, &n, nullptr), "enumerate physical devices",
          "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> handles(n);
    if (n)
        check(in.vkEnumeratePhysicalDevices(in.handle, &n, handles.data()),
              "enumerate physical devices", "vkEnumeratePhysicalDevices");
    handles.resize(n);

    std::vector<physical_device> out;
    for (std::uint32_t i = 0; i < n; ++i) {
        physical_device d{handles[i], {}, {}, ~0u};
        in.vkGetPhysicalDeviceProperties(d.handle, &d.properties);
        const auto& p = d.properties;
        d.info.index = i;
        d.info.name = p.deviceName;
        d.info.type = type_name(p.deviceType);
        d.info.api_version = version_string(p.apiVersion);
        d.info.vendor_id = p.vendorID;
        d.info.device_id = p.deviceID;
        d.info.driver_info = std::to_string(p.driverVersion);
        d.info.sub_texel_precision_bits = p.limits.subTexelPrecisionBits;

        // Driver name: core in 1.2, VK_KHR_driver_properties before; both need
        // vkGetPhysicalDeviceProperties2 (instance 1.1).
        bool driver_properties = p.apiVersion >= VK_API_VERSION_1_2;
        if (!driver_properties) {
            std::uint32_t count = 0;
            in.vkEnumerateDeviceExtensionProperties(d.handle, nullptr, &count, nullptr);
            std::vector<VkExtensionProperties> ext(count);
            if (count &&
                in.vkEnumerateDeviceExtensionProperties(d.handle, nullptr, &count, ext.data()) >= 0)
                for (std::uint32_t k = 0; k < count; ++k)
                    if (std::string_view(ext[k].extensionName) ==
                        VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME)
                        driver_properties = true;
        }
        if (driver_properties && in.vkGetPhysicalDeviceProperties2 &&
            p.apiVersion >= VK_API_VERSION_1_1) {
            VkPhysicalDeviceDriverProperties driver{};
            driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
            VkPhysicalDeviceProperties2 p2{};
            p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
            p2.pNext = &driver;
            in.vkGetPhysicalDeviceProperties2(d.handle, &p2);
            d.info.driver_name = driver.driverName;
            d.info.driver_info = driver.driverInfo;
        }

        std::uint32_t families = 0;
        in.vkGetPhysicalDeviceQueueFamilyProperties(d.handle, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        in.vkGetPhysicalDeviceQueueFamilyProperties(d.handle, &families, fp.data());
        for (std::uint32_t f = 0; f < families; ++f)
            if ((fp[f].queueFlags & VK_QUEUE_COMPUTE_BIT) && fp[f].queueCount > 0) {
                d.compute_family = f;
                break;
            }
        d.info.compute = d.compute_family != ~0u;
        if (d.info.compute) {
            d.info.timestamp_valid_bits = fp[d.compute_family].timestampValidBits;
            d.info.timestamp_period_ns = double(p.limits.timestampPeriod);
        }
        out.push_back(std::move(d));
    }
    return out;
}

std::string describe(const std::vector<physical_device>& devices) {
    std::string s;
    for (const auto& d : devices) {
        s += "\n  " + std::to_string(d.info.index) + ": " + d.info.name + " (" + d.info.type;
        if (!d.info.driver_name.empty()) s += ", driver " + d.info.driver_name;
        if (!d.info.compute) s += ", no compute queue";
        s += ")";
    }
    return s.empty() ? std::string("\n  (none)") : s;
}

// Devices in order of preference: compute-capable first, then by type, then by index.
std::vector<const physical_device*> by_preference(const std::vector<physical_device>& devices) {
    std::vector<const physical_device*> order;
    for (const auto& d : devices) order.push_back(&d);
    std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) {
        return std::tuple(a->info.compute, preference(a->properties.deviceType)) >
               std::tuple(b->info.compute, preference(b->properties.deviceType));
    });
    return order;
}

const physical_device& choose(const std::vector<physical_device>& devices,
                              const std::string& request, const std::string& source) {
    const std::string step = "choose a physical device";
    if (devices.empty())
        fail(error::kind::unavailable, step, "vkEnumeratePhysicalDevices found no Vulkan device");
    auto order = by_preference(devices);
    if (request.empty()) {
        if (!order.front()->info.compute)
            fail(error::kind::unavailable, step,
                 "no Vulkan device has a compute queue:" + describe(devices));
        return *order.front();
    }
    const physical_device* found = nullptr;
    const bool is_index = std::all_of(request.begin(), request.end(),
                                      [](unsigned char c) { return std::isdigit(c); });
    if (is_index) {
        unsigned long i = request.size() > 9 ? ~0ul : std::stoul(request);
        if (i < devices.size()) found = &devices[i];
    } else {
        const std::string needle = lower(request);
        for (const auto* d : order)
            if (lower(d->info.name).find(needle) != std::string::npos ||
                lower(d->info.driver_name).find(needle) != std::string::npos) {
                found = d;
                break;
            }
    }
    if (!found)
        fail(error::kind::not_found, step,
             source + "=\"" + request + "\" matches no Vulkan device (" +
                 (is_index ? "an index" : "a case-insensitive name or driver substring") +
                 "); the devices are:" + describe(devices));
    if (!found->info.compute)
        fail(error::kind::unsupported, step,
             source + "=\"" + request + "\" chose " + found->info.name +
                 ", which has no compute queue");
    return *found;
}

std::string env(const char* name) {
    const char* v = std::getenv(name);
    return v ? std::string(v) : std::string();
}

std::string trim(std::string s) {
    auto space = [](unsigned char c) { return std::isspace(c) != 0; };
    while (!s.empty() && space(s.back())) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && space(s[b])) ++b;
    return s.substr(b);
}

// What a texture_image becomes on the device: rgb32f is widened to RGBA (alpha 1), since
// three-channel formats are rarely sampleable.
struct image_format {
    VkFormat format;
    const char* name;
    std::size_t texel_bytes;
};
image_format vk_format_of(texel_format f) {
    switch (f) {
        case texel_format::r8:
            return {VK_FORMAT_R8_UNORM, "VK_FORMAT_R8_UNORM", 1};
        case texel_format::r16f:
            return {VK_FORMAT_R16_SFLOAT, "VK_FORMAT_R16_SFLOAT", 2};
        case texel_format::r32f:
            return {VK_FORMAT_R32_SFLOAT, "VK_FORMAT_R32_SFLOAT", 4};
        case texel_format::rgb32f:
        case texel_format::rgba32f:
            break;
    }
    return {VK_FORMAT_R32G32B32A32_SFLOAT, "VK_FORMAT_R32G32B32A32_SFLOAT", 16};
}

// Writes `t`'s texels in the device format (vk_format_of) to `out`.
void write_texels(const texture_image& t, std::byte* out) {
    const std::size_t n = std::size_t(t.width) * std::size_t(t.height) * std::size_t(t.depth);
    switch (t.format) {
        case texel_format::r8:
            std::memcpy(out, t.unorm8.data(), n);
            return;
        case texel_format::r16f:
            for (std::size_t k = 0; k < n; ++k) {
                const std::uint16_t h = to_half(t.floats[k]);
                std::memcpy(out + 2 * k, &h, 2);
            }
            return;
        case texel_format::rgb32f:
            for (std::size_t k = 0; k < n; ++k) {
                const float rgba[4] = {t.floats[3 * k], t.floats[3 * k + 1], t.floats[3 * k + 2],
                                       1.0f};
                std::memcpy(out + 16 * k, rgba, 16);
            }
            return;
        case texel_format::r32f:
        case texel_format::rgba32f:
            std::memcpy(out, t.floats.data(), t.floats.size_bytes());
            return;
    }
}

std::string image_where(const sampled_image& i) {
    return "image at binding " + std::to_string(i.binding);
}

}  // namespace

std::vector<vulkan_device_info> vulkan_devices() {
    instance in;
    std::vector<vulkan_device_info> out;
    for (auto& d : physical_devices(in)) out.push_back(std::move(d.info));
    return out;
}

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

void vulkan_context::impl::validate(const compute_job& job, const std::string& step) const {
    const auto invalid = [&](std::string why) { fail(error::kind::invalid_argument, step, why); };
    if (job.buffers.size() > limits.maxPerStageDescriptorStorageBuffers)
        invalid(std::to_string(job.buffers.size()) + " storage buffers; " + info.name + " allows " +
                std::to_string(limits.maxPerStageDescriptorStorageBuffers) + " per stage");
    for (std::size_t i = 0; i < job.buffers.size(); ++i) {
        const auto& b = job.buffers[i];
        if (b.size == 0)
            invalid("buffer " + std::to_string(i) + " is empty; Vulkan buffers need a size > 0");
        if (b.size > limits.maxStorageBufferRange)
            invalid("buffer " + std::to_string(i) + " has " + std::to_string(b.size) +
                    " bytes; maxStorageBufferRange is " +
                    std::to_string(limits.maxStorageBufferRange));
    }
    const std::size_t image_limit = std::min(limits.maxPerStageDescriptorSampledImages,
                                             limits.maxPerStageDescriptorSamplers);
    if (job.images.size() > image_limit)
        invalid(std::to_string(job.images.size()) + " sampled images; " + info.name + " allows " +
                std::to_string(image_limit) + " per stage");
    for (std::size_t i = 0; i < job.images.size(); ++i) {
        const sampled_image& im = job.images[i];
        const std::string where = image_where(im);
        if (im.binding < job.buffers.size())
            invalid(where + " collides with buffers[" + std::to_string(im.binding) +
                    "]: buffers take bindings 0.." + std::to_string(job.buffers.size() - 1) +
                    ", so images need bindings " + std::to_string(job.buffers.size()) +
                    " or more");
        for (std::size_t j = 0; j < i; ++j)
            if (job.images[j].binding == im.binding)
                invalid("images[" + std::to_string(j) + "] and images[" + std::to_string(i) +
                        "] both use binding " + std::to_string(im.binding));
        const texture_image& t = im.image;
        const int side = int(std::min<std::uint32_t>(
            t.dimensions == 1 ? limits.maxImageDimension1D : limits.maxImageDimension2D, 1u << 30));
        const int side_3d = int(std::min<std::uint32_t>(limits.maxImageDimension3D, 1u << 30));
        if (auto why = texture_image_problem(t, where, side, side_3d); !why.empty()) invalid(why);
        const image_format f = vk_format_of(t.format);
        VkFormatProperties fp{};
        inst->vkGetPhysicalDeviceFormatProperties(physical, f.format, &fp);
        if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT))
            fail(error::kind::unsupported, step,
                 where + " (" + to_string(t.format) + "): " + info.name + " cannot sample " +
                     f.name + " images (no VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT)");
        if (t.filter == texel_filter::linear &&
            !(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
            fail(error::kind::unsupported, step,
                 where + " asks for linear filtering of " + to_string(t.format) + ", which " +
                     info.name + " cannot do for " + f.name +
                     " (no VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT); use nearest "
                     "and interpolate texelFetch results, or r16f or r8");
    }
    if (job.push_constants.size() > limits.maxPushConstantsSize)
        invalid(std::to_string(job.push_constants.size()) + " push-constant bytes; " + info.name +
                " allows " + std::to_string(limits.maxPushConstantsSize) +
                " (128 is the portable limit)");
    for (int d = 0; d < 3; ++d)
        if (job.groups[d] > limits.maxComputeWorkGroupCount[d])
            invalid("groups[" + std::to_string(d) + "] = " + std::to_string(job.groups[d]) +
                    " exceeds maxComputeWorkGroupCount " +
                    std::to_string(limits.maxComputeWorkGroupCount[d]));
}

const vulkan_context::impl::pipeline& vulkan_context::impl::get_pipeline(const compute_job& job,
                                                                         std::uint32_t push_bytes,
                                                                         bool& cached) {
    std::vector<std::pair<std::uint32_t, int>> images;
    for (const auto& i : job.images) images.emplace_back(i.binding, i.image.dimensions);
    key k{std::vector<std::uint32_t>(job.spirv.begin(), job.spirv.end()), job.entry_point,
          job.buffers.size(), push_bytes, std::move(images)};
    if (auto it = pipelines.find(k); it != pipelines.end()) {
        cached = true;
        return it->second;
    }
    cached = false;
    const spirv_interface iface = check_spirv(job);
    check_interface(job, iface, push_bytes);
    if (pipelines.size() >= max_cached_pipelines) clear_pipelines();
    const pipeline p = create_pipeline(job, push_bytes);
    return pipelines.emplace(std::move(k), p).first->second;
}

// The module's structure, then (with SPIRV-Tools) its full validation for the Vulkan version in
// use.
spirv_interface vulkan_context::impl::check_spirv(const compute_job& job) const {
    // Structure and interface, safe on any input.
    const std::string vstep = "validate SPIR-V";
    spirv_interface iface;
    if (auto why = read_spirv_interface(job.spirv, iface))
        throw shader_error(api, vstep, "not a SPIR-V module: " + *why, *why, {});
    if (iface.version > 0x00010600)
        throw shader_error(api, vstep,
                           "unknown SPIR-V version word " + std::to_string(iface.version), "", {});

#ifdef BRUME_HAVE_SPIRV_TOOLS
    // Full validation for the Vulkan version in use.
    if (validate_spirv) {
        spv_target_env env = SPV_ENV_VULKAN_1_0;
        if (api_version >= VK_API_VERSION_1_3)
            env = SPV_ENV_VULKAN_1_3;
        else if (api_version >= VK_API_VERSION_1_2)
            env = SPV_ENV_VULKAN_1_2;
        else if (api_version >= VK_API_VERSION_1_1)
            env = SPV_ENV_VULKAN_1_1;
        spvtools::SpirvTools tools(env);
        std::string log;
        tools.SetMessageConsumer(
            [&](spv_message_level_t, const char*, const spv_position_t& pos, const char* message) {
                log += "word " + std::to_string(pos.index) + ": " + message + "\n";
            });
        if (!tools.Validate(job.spirv.data(), job.spirv.size())) {
            std::string shown = log;
            while (!shown.empty() && shown.back() == '\n') shown.pop_back();
            throw shader_error(api, vstep, "SPIRV-Tools rejects the module:\n" + shown, log, {});
        }
    }
#endif
    return iface;
}

// The runtime's interface convention: a GLCompute entry point of the job's name, storage buffers
// and combined image samplers in set 0 where the job provides them, push constants that fit
// what the job gives.
void vulkan_context::impl::check_interface(const compute_job& job, const spirv_interface& iface,
                                           std::uint32_t push_bytes) const {
    const std::string vstep = "validate SPIR-V";
    const auto eps = iface.entry_points;
    const bool has_entry = std::any_of(eps.begin(), eps.end(), [&](const auto& e) {
        return e.execution_model == 5 /* GLCompute */ && e.name == job.entry_point;
    });
    if (!has_entry) {
        std::string list;
        for (const auto& e : eps)
            list += (list.empty() ? "" : ", ") + ("\"" + e.name + "\"") +
                    (e.execution_model == 5 ? "" : " (not GLCompute)");
        throw shader_error(api, vstep,
                           "no GLCompute entry point named \"" + job.entry_point +
                               "\"; the module has: " + (list.empty() ? "none" : list),
                           "", {});
    }
    const std::string istep = "match the shader interface";
    const auto mismatch = [&](std::string why) { fail(error::kind::invalid_argument, istep, why); };
    std::string given = std::to_string(job.buffers.size()) + " buffer(s)";
    if (!job.buffers.empty())
        given += " (bindings 0.." + std::to_string(job.buffers.size() - 1) + ")";
    if (job.images.empty()) given += " and no images";
    for (std::size_t i = 0; i < job.images.size(); ++i)
        given += std::string(i ? ", " : " and images at bindings ") +
                 std::to_string(job.images[i].binding);
    for (const auto& b : iface.bindings) {
        const std::string where =
            "set " + std::to_string(b.set) + ", binding " + std::to_string(b.binding);
        if (b.set != 0) mismatch("the shader uses " + where + "; the runtime binds set 0 only");
        if (b.binding < job.buffers.size()) {
            if (!b.storage_buffer)
                mismatch(where + " is a " + b.what + " in the shader; the job gives buffers[" +
                         std::to_string(b.binding) + "], a storage buffer, there");
            if (b.arrayed)
                mismatch(where + " is an array of buffers; the runtime binds one buffer per binding");
            continue;
        }
        const auto image = std::find_if(job.images.begin(), job.images.end(),
                                        [&](const auto& i) { return i.binding == b.binding; });
        if (image == job.images.end())
            mismatch("the shader uses " + where + " but the job has " + given +
                     "; the shader declares a " + b.what + " there");
        const int dims = image->image.dimensions;
        const std::string sampler = "sampler" + std::to_string(dims) + "D";
        if (!b.sampled_image || b.image_dim != std::uint32_t(dims - 1) || b.image_arrayed ||
            b.image_multisampled || b.image_depth || !b.image_float)
            mismatch(where + " is a " + b.what + " in the shader; the job gives a " +
                     std::to_string(dims) + "D " + to_string(image->image.format) +
                     " image there, which needs a combined image sampler (" + sampler + ")");
        if (b.arrayed)
            mismatch(where + " is an array of " + sampler +
                     "; the runtime binds one image per binding");
    }
    if (iface.has_push_constants && push_bytes < iface.push_constant_bytes)
        fail(error::kind::invalid_argument, istep,
             "the shader's push-constant block needs at least " +
                 std::to_string(iface.push_constant_bytes) + " bytes; the job gives " +
                 std::to_string(job.push_constants.size()));
}

// The shader module, descriptor set layout, pipeline layout and pipeline; on failure, whatever
// of them was made is destroyed.
vulkan_context::impl::pipeline vulkan_context::impl::create_pipeline(const compute_job& job,
                                                                     std::uint32_t push_bytes) {
    pipeline p;
    VkShaderModule module = VK_NULL_HANDLE;
    struct guard {
        impl& self;
        pipeline& p;
        VkShaderModule& module;
        bool keep = false;
        ~guard() {
            if (module) self.vkDestroyShaderModule(self.device, module, nullptr);
            if (!keep) self.destroy(p);
        }
    } g{*this, p, module};

    VkShaderModuleCreateInfo mi{};
    mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    mi.codeSize = job.spirv.size() * sizeof(std::uint32_t);
    mi.pCode = job.spirv.data();
    check(vkCreateShaderModule(device, &mi, nullptr, &module), "create shader module",
          "vkCreateShaderModule");

    std::vector<VkDescriptorSetLayoutBinding> bindings(job.buffers.size() + job.images.size());
    for (std::uint32_t i = 0; i < bindings.size(); ++i) {
        const bool buffer = i < job.buffers.size();
        bindings[i].binding = buffer ? i : job.images[i - job.buffers.size()].binding;
        bindings[i].descriptorType =
            buffer ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        bindings[i].descriptorCount = 1;
        bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    si.bindingCount = std::uint32_t(bindings.size());
    si.pBindings = bindings.data();
    check(vkCreateDescriptorSetLayout(device, &si, nullptr, &p.set_layout),
          "create descriptor set layout", "vkCreateDescriptorSetLayout");

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo li{};
    li.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    li.setLayoutCount = 1;
    li.pSetLayouts = &p.set_layout;
    li.pushConstantRangeCount = push_bytes ? 1 : 0;
    li.pPushConstantRanges = push_bytes ? &range : nullptr;
    check(vkCreatePipelineLayout(device, &li, nullptr, &p.layout), "create pipeline layout",
          "vkCreatePipelineLayout");

    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = job.entry_point.c_str();
    ci.layout = p.layout;
    check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &ci, nullptr, &p.handle),
          "create compute pipeline", "vkCreateComputePipelines");

    g.keep = true;
    return p;
}

std::uint32_t vulkan_context::impl::memory_type(std::uint32_t bits, bool read_back,
                                                VkDeviceSize size, const std::string& step) const {
    int best = -1, best_score = -1;
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if (!(bits & (1u << i))) continue;
        const VkMemoryPropertyFlags f = memory.memoryTypes[i].propertyFlags;
        if (!(f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)) continue;
        if (memory.memoryHeaps[memory.memoryTypes[i].heapIndex].size < size) continue;
        int score = (f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) ? 4 : 0;
        if (read_back && (f & VK_MEMORY_PROPERTY_HOST_CACHED_BIT)) score += 2;
        if (!read_back && (f & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) score += 1;
        if (score > best_score) {
            best = int(i);
            best_score = score;
        }
    }
    if (best < 0)
        fail(error::kind::unsupported, step,
             "no host-visible memory type can hold " + std::to_string(size) + " bytes");
    return std::uint32_t(best);
}

std::uint32_t vulkan_context::impl::image_memory_type(std::uint32_t bits, VkDeviceSize size,
                                                      const std::string& step) const {
    int best = -1, best_score = -1;
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
        if (!(bits & (1u << i))) continue;
        if (memory.memoryHeaps[memory.memoryTypes[i].heapIndex].size < size) continue;
        const int score =
            (memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) ? 1 : 0;
        if (score > best_score) {
            best = int(i);
            best_score = score;
        }
    }
    if (best < 0)
        fail(error::kind::unsupported, step,
             "no memory type can hold an image of " + std::to_string(size) + " bytes");
    return std::uint32_t(best);
}

compute_stats vulkan_context::impl::run(const compute_job& job) {
    std::lock_guard lock(mutex);
    if (lost)
        fail(error::kind::device_lost, "run",
             "the device was lost in an earlier run; create a new vulkan_context");
    compute_stats stats;
    const auto t0 = clock_type::now();
    validate(job, "check the job");
    const std::uint32_t push_bytes = std::uint32_t((job.push_constants.size() + 3) / 4 * 4);
    const pipeline& pipe = get_pipeline(job, push_bytes, stats.pipeline_cached);
    run_resources res{*this, {}, {}};
    create_buffers(job, res);
    create_images(job, res);
    const VkDescriptorSet set = bind_buffers(job, pipe, res);
    record_commands(job, pipe, set, push_bytes, res);
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    check(vkCreateFence(device, &fi, nullptr, &res.fence), "create fence", "vkCreateFence");
    stats.prepare_s = seconds_since(t0);

    const auto t1 = clock_type::now();
    submit_and_wait(res);
    stats.execute_s = seconds_since(t1);
    if (timestamp_pool) {
        stats.dispatch_query_s = dispatch_seconds();
        stats.dispatch_verdict = judge_device_time(stats.dispatch_query_s, stats.execute_s);
        if (stats.dispatch_verdict == device_time_verdict::plausible) stats.dispatch_s = stats.dispatch_query_s;
    }

    const auto t2 = clock_type::now();
    read_back(job, res);
    stats.read_back_s = seconds_since(t2);
    return stats;
}

void vulkan_context::impl::create_host_buffer(run_resources::buf& b, VkDeviceSize size,
                                              VkBufferUsageFlags usage, bool read_back,
                                              const std::string& step) {
    VkBufferCreateInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    bi.size = size;
    bi.usage = usage;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    check(vkCreateBuffer(device, &bi, nullptr, &b.buffer), step, "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memory_type(req.memoryTypeBits, read_back, req.size, step);
    b.coherent =
        memory.memoryTypes[ai.memoryTypeIndex].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    check(vkAllocateMemory(device, &ai, nullptr, &b.memory), step, "vkAllocateMemory");
    check(vkBindBufferMemory(device, b.buffer, b.memory, 0), step, "vkBindBufferMemory");
    check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), step, "vkMapMemory");
}

// A host-visible storage buffer per job buffer, mapped, holding its upload (or zeros).
void vulkan_context::impl::create_buffers(const compute_job& job, run_resources& res) {
    res.buffers.resize(job.buffers.size());
    for (std::size_t i = 0; i < job.buffers.size(); ++i) {
        const buffer& in = job.buffers[i];
        auto& b = res.buffers[i];
        const std::string step =
            "create buffer " + std::to_string(i) + " (" + std::to_string(in.size) + " bytes)";
        create_host_buffer(b, in.size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, in.download != nullptr,
                           step);
        if (in.upload)
            std::memcpy(b.mapped, in.upload, in.size);
        else
            std::memset(b.mapped, 0, in.size);
        if (!b.coherent) {
            VkMappedMemoryRange r{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, b.memory, 0,
                                  VK_WHOLE_SIZE};
            check(vkFlushMappedMemoryRanges(device, 1, &r), step, "vkFlushMappedMemoryRanges");
        }
    }
}

// Per job image: a staging buffer holding its texels in the device format, a device-local
// optimally tiled image (filled by record_commands), its view and its sampler.
void vulkan_context::impl::create_images(const compute_job& job, run_resources& res) {
    res.images.resize(job.images.size());
    for (std::size_t i = 0; i < job.images.size(); ++i) {
        const texture_image& t = job.images[i].image;
        auto& r = res.images[i];
        const image_format f = vk_format_of(t.format);
        const VkDeviceSize bytes = VkDeviceSize(t.width) * VkDeviceSize(t.height) *
                                   VkDeviceSize(t.depth) * f.texel_bytes;
        const std::string step = "create the " + image_where(job.images[i]) + " (" +
                                 to_string(t.format) + ", " + std::to_string(t.width) + "x" +
                                 std::to_string(t.height) + "x" + std::to_string(t.depth) + ")";
        create_host_buffer(r.staging, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false, step);
        write_texels(t, static_cast<std::byte*>(r.staging.mapped));
        if (!r.staging.coherent) {
            VkMappedMemoryRange mr{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr,
                                   r.staging.memory, 0, VK_WHOLE_SIZE};
            check(vkFlushMappedMemoryRanges(device, 1, &mr), step, "vkFlushMappedMemoryRanges");
        }

        const VkImageType type = t.dimensions == 1   ? VK_IMAGE_TYPE_1D
                                 : t.dimensions == 2 ? VK_IMAGE_TYPE_2D
                                                     : VK_IMAGE_TYPE_3D;
        VkImageCreateInfo ii{};
        ii.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
        ii.imageType = type;
        ii.format = f.format;
        ii.extent = {std::uint32_t(t.width), std::uint32_t(t.height), std::uint32_t(t.depth)};
        ii.mipLevels = 1;
        ii.arrayLayers = 1;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.tiling = VK_IMAGE_TILING_OPTIMAL;
        ii.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        ii.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        check(vkCreateImage(device, &ii, nullptr, &r.image), step, "vkCreateImage");
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(device, r.image, &req);
        VkMemoryAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = image_memory_type(req.memoryTypeBits, req.size, step);
        check(vkAllocateMemory(device, &ai, nullptr, &r.memory), step, "vkAllocateMemory");
        check(vkBindImageMemory(device, r.image, r.memory, 0), step, "vkBindImageMemory");

        VkImageViewCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
        vi.image = r.image;
        vi.viewType = t.dimensions == 1   ? VK_IMAGE_VIEW_TYPE_1D
                      : t.dimensions == 2 ? VK_IMAGE_VIEW_TYPE_2D
                                          : VK_IMAGE_VIEW_TYPE_3D;
        vi.format = f.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        check(vkCreateImageView(device, &vi, nullptr, &r.view), step, "vkCreateImageView");

        const VkFilter filter =
            t.filter == texel_filter::linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
        VkSamplerCreateInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
        si.magFilter = filter;
        si.minFilter = filter;
        si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
        si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        si.minLod = 0.0f;
        si.maxLod = 0.0f;  // one level
        si.unnormalizedCoordinates = VK_FALSE;
        check(vkCreateSampler(device, &si, nullptr, &r.sampler), step, "vkCreateSampler");
    }
}

// A descriptor set binding buffer i at binding i of set 0 and each image at its binding; none
// when the job has neither.
VkDescriptorSet vulkan_context::impl::bind_buffers(const compute_job& job, const pipeline& pipe,
                                                   run_resources& res) {
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (job.buffers.empty() && job.images.empty()) return set;
    std::vector<VkDescriptorPoolSize> sizes;
    if (!job.buffers.empty())
        sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, std::uint32_t(job.buffers.size())});
    if (!job.images.empty())
        sizes.push_back(
            {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, std::uint32_t(job.images.size())});
    VkDescriptorPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pi.maxSets = 1;
    pi.poolSizeCount = std::uint32_t(sizes.size());
    pi.pPoolSizes = sizes.data();
    check(vkCreateDescriptorPool(device, &pi, nullptr, &res.pool), "create descriptor pool",
          "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    ai.descriptorPool = res.pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &pipe.set_layout;
    check(vkAllocateDescriptorSets(device, &ai, &set), "allocate descriptor set",
          "vkAllocateDescriptorSets");
    std::vector<VkDescriptorBufferInfo> infos(job.buffers.size());
    std::vector<VkDescriptorImageInfo> image_infos(job.images.size());
    std::vector<VkWriteDescriptorSet> writes(job.buffers.size() + job.images.size());
    for (std::uint32_t i = 0; i < writes.size(); ++i) {
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = set;
        writes[i].descriptorCount = 1;
        if (i < infos.size()) {
            infos[i] = {res.buffers[i].buffer, 0, VK_WHOLE_SIZE};
            writes[i].dstBinding = i;
            writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            writes[i].pBufferInfo = &infos[i];
        } else {
            const std::size_t k = i - infos.size();
            image_infos[k] = {res.images[k].sampler, res.images[k].view,
                              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
            writes[i].dstBinding = job.images[k].binding;
            writes[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            writes[i].pImageInfo = &image_infos[k];
        }
    }
    vkUpdateDescriptorSets(device, std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    return set;
}

// Each image: UNDEFINED -> TRANSFER_DST_OPTIMAL, the copy from its staging buffer, then
// SHADER_READ_ONLY_OPTIMAL with the copy made visible to the compute shader.
void vulkan_context::impl::upload_images(const compute_job& job, run_resources& res) {
    for (std::size_t i = 0; i < job.images.size(); ++i) {
        const texture_image& t = job.images[i].image;
        VkImageMemoryBarrier b{};
        b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
        b.srcAccessMask = 0;
        b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = res.images[i].image;
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdPipelineBarrier(res.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                             VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {std::uint32_t(t.width), std::uint32_t(t.height),
                            std::uint32_t(t.depth)};
        vkCmdCopyBufferToImage(res.cmd, res.images[i].staging.buffer, res.images[i].image,
                               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
        vkCmdPipelineBarrier(res.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                             VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1,
                             &b);
    }
}

// The image uploads, one dispatch of the pipeline with the job's push constants (padded to
// whole words), then a barrier that makes its writes visible to the host.
void vulkan_context::impl::record_commands(const compute_job& job, const pipeline& pipe,
                                           VkDescriptorSet set, std::uint32_t push_bytes,
                                           run_resources& res) {
    const std::string rec = "record commands";
    VkCommandBufferAllocateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ci.commandPool = pool;
    ci.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ci.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device, &ci, &res.cmd), rec, "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(res.cmd, &begin), rec, "vkBeginCommandBuffer");
    upload_images(job, res);
    vkCmdBindPipeline(res.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.handle);
    if (set)
        vkCmdBindDescriptorSets(res.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.layout, 0, 1, &set, 0,
                                nullptr);
    if (push_bytes) {
        std::vector<std::byte> padded(push_bytes);
        std::copy(job.push_constants.begin(), job.push_constants.end(), padded.begin());
        vkCmdPushConstants(res.cmd, pipe.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes,
                           padded.data());
    }
    if (timestamp_pool) {
        // After the uploads (BOTTOM_OF_PIPE waits for every command before it) and after the
        // dispatch: the interval is the dispatch.
        vkCmdResetQueryPool(res.cmd, timestamp_pool, 0, 2);
        vkCmdWriteTimestamp(res.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamp_pool, 0);
    }
    vkCmdDispatch(res.cmd, job.groups[0], job.groups[1], job.groups[2]);
    if (timestamp_pool)
        vkCmdWriteTimestamp(res.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamp_pool, 1);
    // Make the shader's writes visible to the host reads below.
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT,
                            VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(res.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                         0, 1, &barrier, 0, nullptr, 0, nullptr);
    check(vkEndCommandBuffer(res.cmd), rec, "vkEndCommandBuffer");
}

// Submits the commands and waits for their fence. The host's writes to the mapped buffers are
// visible to the device through vkQueueSubmit's implicit host-write ordering guarantee.
void vulkan_context::impl::submit_and_wait(run_resources& res) {
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &res.cmd;
    VkResult r = vkQueueSubmit(queue, 1, &submit, res.fence);
    if (r == VK_ERROR_DEVICE_LOST) lost = true;
    check(r, "submit the dispatch", "vkQueueSubmit");
    r = vkWaitForFences(device, 1, &res.fence, VK_TRUE, UINT64_MAX);
    if (r == VK_ERROR_DEVICE_LOST) lost = true;
    check(r, "wait for the dispatch", "vkWaitForFences");
}

// Copies each buffer that has a download target back to the host.
void vulkan_context::impl::read_back(const compute_job& job, const run_resources& res) {
    for (std::size_t i = 0; i < job.buffers.size(); ++i) {
        const buffer& out = job.buffers[i];
        if (!out.download) continue;
        auto& b = res.buffers[i];
        if (!b.coherent) {
            VkMappedMemoryRange mr{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, b.memory, 0,
                                   VK_WHOLE_SIZE};
            check(vkInvalidateMappedMemoryRanges(device, 1, &mr),
                  "read back buffer " + std::to_string(i), "vkInvalidateMappedMemoryRanges");
        }
        std::memcpy(out.download, b.mapped, out.size);
    }
}

vulkan_context::vulkan_context(const vulkan_options& options) : impl_(std::make_unique<impl>()) {
    impl& s = *impl_;
    s.validate_spirv = options.validate_spirv;
    s.inst = std::make_unique<instance>();
    const auto devices = physical_devices(*s.inst);

    std::string request = trim(options.device);
    s.chosen_by = "option";
    if (request.empty()) {
        request = trim(env("BRUME_VULKAN_DEVICE"));
        s.chosen_by = request.empty() ? "automatic" : "BRUME_VULKAN_DEVICE";
    }
    const physical_device& d =
        choose(devices, request, s.chosen_by == "option" ? "vulkan_options::device" : s.chosen_by);
    s.physical = d.handle;
    s.info = d.info;
    s.limits = d.properties.limits;
    s.family = d.compute_family;
    s.api_version = std::min(s.inst->api_version, d.properties.apiVersion);
    s.inst->vkGetPhysicalDeviceMemoryProperties(s.physical, &s.memory);
    s.create_device();
    if (options.timestamps && s.info.timestamp_valid_bits > 0 && s.info.timestamp_period_ns > 0)
        s.create_timestamp_pool();
}

vulkan_context::~vulkan_context() = default;
vulkan_context::vulkan_context(vulkan_context&&) noexcept = default;
vulkan_context& vulkan_context::operator=(vulkan_context&&) noexcept = default;

const vulkan_device_info& vulkan_context::device() const noexcept { return impl_->info; }
const std::string& vulkan_context::chosen_by() const noexcept { return impl_->chosen_by; }
bool vulkan_context::timestamps() const noexcept { return impl_->timestamp_pool != VK_NULL_HANDLE; }

compute_stats vulkan_context::run(const compute_job& job) {
    if (!impl_) fail(error::kind::invalid_argument, "run", "the context was moved from");
    return impl_->run(job);
}

}  // namespace brume::gpu
