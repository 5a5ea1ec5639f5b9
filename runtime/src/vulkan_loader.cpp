// The Vulkan loader, opened with dlopen once per process and never closed (dynlib.hpp), the
// instance and its entry points, and the error helpers of the Vulkan path (vulkan_impl.hpp).
#include "vulkan_impl.hpp"

#include "dynlib.hpp"

#include <algorithm>
#include <cctype>

namespace brume::gpu {

// vk_result_name() in error.cpp spells the values out; keep it honest.
static_assert(VK_ERROR_DEVICE_LOST == -4 && VK_ERROR_OUT_OF_DEVICE_MEMORY == -2 &&
              VK_ERROR_INCOMPATIBLE_DRIVER == -9 && VK_ERROR_INVALID_SHADER_NV == -1000012000);

namespace vk_internal {

double seconds_since(clock_type::time_point t) {
    return std::chrono::duration<double>(clock_type::now() - t).count();
}

void fail(error::kind k, std::string step, std::string detail, int code) {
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

instance::instance() {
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

instance::~instance() {
    if (handle) vkDestroyInstance(handle, nullptr);
}

}  // namespace vk_internal

}  // namespace brume::gpu
