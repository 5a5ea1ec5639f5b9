// A compute job on the Vulkan path: its checks against the device's limits and the SPIR-V
// interface, its pipeline (cached), buffers, images, commands, submission and read-back
// (vulkan_impl.hpp).
#include "vulkan_impl.hpp"

#ifdef BRUME_HAVE_SPIRV_TOOLS
#include <spirv-tools/libspirv.hpp>
#endif

#include <algorithm>
#include <cstring>

namespace brume::gpu {

namespace {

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
    const std::size_t image_limit =
        std::min(limits.maxPerStageDescriptorSampledImages, limits.maxPerStageDescriptorSamplers);
    if (job.images.size() > image_limit)
        invalid(std::to_string(job.images.size()) + " sampled images; " + info.name + " allows " +
                std::to_string(image_limit) + " per stage");
    for (std::size_t i = 0; i < job.images.size(); ++i) {
        const sampled_image& im = job.images[i];
        const std::string where = image_where(im);
        if (im.binding < job.buffers.size())
            invalid(where + " collides with buffers[" + std::to_string(im.binding) +
                    "]: buffers take bindings 0.." + std::to_string(job.buffers.size() - 1) +
                    ", so images need bindings " + std::to_string(job.buffers.size()) + " or more");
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
                mismatch(where +
                         " is an array of buffers; the runtime binds one buffer per binding");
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
        if (stats.dispatch_verdict == device_time_verdict::plausible)
            stats.dispatch_s = stats.dispatch_query_s;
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
        const VkDeviceSize bytes =
            VkDeviceSize(t.width) * VkDeviceSize(t.height) * VkDeviceSize(t.depth) * f.texel_bytes;
        const std::string step = "create the " + image_where(job.images[i]) + " (" +
                                 to_string(t.format) + ", " + std::to_string(t.width) + "x" +
                                 std::to_string(t.height) + "x" + std::to_string(t.depth) + ")";
        create_host_buffer(r.staging, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false, step);
        write_texels(t, static_cast<std::byte*>(r.staging.mapped));
        if (!r.staging.coherent) {
            VkMappedMemoryRange mr{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, r.staging.memory,
                                   0, VK_WHOLE_SIZE};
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

compute_stats vulkan_context::run(const compute_job& job) {
    if (!impl_) fail(error::kind::invalid_argument, "run", "the context was moved from");
    return impl_->run(job);
}

}  // namespace brume::gpu
