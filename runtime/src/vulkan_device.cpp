// The physical devices, the choice of one (vulkan_options::device, BRUME_VULKAN_DEVICE,
// automatic) and the context that holds it (vulkan_impl.hpp).
#include "vulkan_impl.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace brume::gpu {

namespace {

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

}  // namespace

std::vector<vulkan_device_info> vulkan_devices() {
    instance in;
    std::vector<vulkan_device_info> out;
    for (auto& d : physical_devices(in)) out.push_back(std::move(d.info));
    return out;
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

}  // namespace brume::gpu
