// Uses brume through its installed package, as another project would: the headers natively,
// and the shaders brume_add_shaders generated at this project's build time (CMakeLists.txt),
// run on GLES with this file's own EGL + GLES 3 code and on Vulkan with its own Vulkan compute
// code, the embedded interface telling each what to bind.
//
// Checks (exit 1 on any failure; else 77, the checks of an API reported SKIPPED, when no EGL/
// GLES 3 context with float render targets opens or no Vulkan driver offers a device; else 0):
//   1. brume::hg_phase against its closed form;
//   2. the consumer's own kernel (ring_media.hpp: its density and pixel) natively and through
//      the embedded ring_pixel.frag (GLES) and ring_pixel.spv (Vulkan) agree: PSNR >= 90 dB,
//      and a render of a density 2 % denser fails that bound (the comparison can tell them
//      apart);
//   3. the example scene's embedded noise.frag and noise.spv agree with `brume render
//      --backend native` of the same scene file (written at build time): PSNR >= 90 dB.
// 90 dB is the bound brume's own GPU-versus-native scene tests use (docs/scenes.md): float
// renders of the same template on llvmpipe agree to 140-150 dB, while any change of a formula
// or a constant costs far more than the 10^-4.5 relative RMS error it allows.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <brume/brume.hpp>

#include "consumer_shaders.hpp"
#include "ring_media.hpp"

namespace {

constexpr double psnr_bound_db = 90.0;

struct image {
    int width = 0, height = 0;
    std::vector<float> rgba;  // row 0 first
};

/// PSNR of the RGB channels of `got` against `ref`, peak the largest reference value.
double psnr_rgb(const image& ref, const image& got, double* max_abs = nullptr,
                double* ref_peak = nullptr) {
    double peak = 0, se = 0, worst = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < ref.rgba.size(); ++k) {
        if (k % 4 == 3) continue;
        peak = std::max(peak, double(ref.rgba[k]));
        const double d = double(got.rgba[k]) - double(ref.rgba[k]);
        se += d * d;
        worst = std::max(worst, std::fabs(d));
        ++n;
    }
    if (max_abs) *max_abs = worst;
    if (ref_peak) *ref_peak = peak;
    if (se == 0) return INFINITY;
    return 10.0 * std::log10(peak * peak / (se / double(n)));
}

// ---- A minimal EGL surfaceless + GLES 3 context ----------------------------------------------

struct gles {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string why;  // empty when open

    gles() {
        auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!get_platform_display) {
            why = "no eglGetPlatformDisplayEXT";
            return;
        }
        display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
            why = "no surfaceless EGL display";
            return;
        }
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                         EGL_OPENGL_ES3_BIT, EGL_NONE};
        EGLConfig config;
        EGLint count = 0;
        if (!eglBindAPI(EGL_OPENGL_ES_API) ||
            !eglChooseConfig(display, config_attribs, &config, 1, &count) || count < 1) {
            why = "no EGL config for OpenGL ES 3";
            return;
        }
        const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
        context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
        if (context == EGL_NO_CONTEXT ||
            !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            why = "cannot create or bind an OpenGL ES 3 context";
            return;
        }
        const char* ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
        if (!ext || !std::strstr(ext, "GL_EXT_color_buffer_float"))
            why = "no EXT_color_buffer_float";
    }
    ~gles() {
        if (display != EGL_NO_DISPLAY) {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
            eglTerminate(display);
        }
    }
};

GLuint compile(GLenum stage, const char* text, const char* what) {
    GLuint s = glCreateShader(stage);
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        std::fprintf(stderr, "%s does not compile:\n%s\n", what, log);
        return 0;
    }
    return s;
}

/// Draws the embedded pixel fragment shader `sh` over a width x height RGBA32F target with a
/// full-screen triangle, every uniform set from the interface: the image size by its role,
/// the others from the values the header carries. Returns false (with a message) on failure.
bool run_fragment(const brume::embedded::shader& sh, int width, int height, image& out) {
    if (sh.kind != brume::embedded::kind::es_fragment || sh.sampler_count != 0) {
        std::fprintf(stderr, "%s: expected a GLSL ES fragment shader without textures\n", sh.file);
        return false;
    }
    static const char* vertex =
        "#version 300 es\n"
        "void main() {\n"
        "    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
        "    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);\n"
        "}\n";
    const std::string fragment(sh.text);
    GLuint vs = compile(GL_VERTEX_SHADER, vertex, "the vertex shader");
    GLuint fs = compile(GL_FRAGMENT_SHADER, fragment.c_str(), sh.file);
    if (!vs || !fs) return false;
    GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetProgramInfoLog(prog, sizeof log, nullptr, log);
        std::fprintf(stderr, "%s does not link:\n%s\n", sh.file, log);
        return false;
    }
    glUseProgram(prog);
    for (std::size_t k = 0; k < sh.uniform_count; ++k) {
        const brume::embedded::uniform& u = sh.uniforms[k];
        const GLint at = glGetUniformLocation(prog, u.name);
        if (at < 0) {
            std::fprintf(stderr, "%s: uniform %s of the interface is not active\n", sh.file,
                         u.name);
            return false;
        }
        const std::string role = u.role, type = u.type;
        if (role == "image_width")
            glUniform1i(at, width);
        else if (role == "image_height")
            glUniform1i(at, height);
        else if (type == "int")
            glUniform1i(at, int(u.value[0]));
        else if (type == "float")
            glUniform1f(at, u.value[0]);
        else if (type == "vec3")
            glUniform3fv(at, 1, u.value);
        else {
            std::fprintf(stderr, "%s: uniform %s of type %s is not handled here\n", sh.file, u.name,
                         u.type);
            return false;
        }
    }
    GLuint tex = 0, fbo = 0, vao = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, width, height);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        std::fprintf(stderr, "RGBA32F framebuffer incomplete\n");
        return false;
    }
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glViewport(0, 0, width, height);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    out.width = width;
    out.height = height;
    out.rgba.assign(std::size_t(width) * height * 4, 0.0f);
    // Row gl_FragCoord.y = 0.5 first: the kernel's row 0 (emit_pixel_es_fragment_shader).
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out.rgba.data());
    const GLenum err = glGetError();
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
    glDeleteProgram(prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    if (err != GL_NO_ERROR) {
        std::fprintf(stderr, "%s: GL error 0x%x\n", sh.file, unsigned(err));
        return false;
    }
    return true;
}

/// The radiance of a little-endian PFM (bottom row first) as an image, row 0 first.
bool read_pfm(const char* path, image& img) {
    std::ifstream in(path, std::ios::binary);
    std::string type;
    double scale = 0;
    if (!(in >> type >> img.width >> img.height >> scale) || type != "PF" || scale >= 0)
        return false;
    in.get();
    img.rgba.assign(std::size_t(img.width) * img.height * 4, 0.0f);
    for (int row = img.height - 1; row >= 0; --row)
        for (int x = 0; x < img.width; ++x) {
            float rgb[3];
            if (!in.read(reinterpret_cast<char*>(rgb), sizeof rgb)) return false;
            std::copy(rgb, rgb + 3, &img.rgba[(std::size_t(row) * img.width + x) * 4]);
        }
    return true;
}

// ---- A minimal Vulkan compute device ---------------------------------------------------------

/// The first Vulkan device with a compute queue (lavapipe on a machine without a GPU).
/// `unavailable` says there is no driver or no device (the checks are skipped); any other
/// failure to open is an error, named in `why`.
struct vulkan {
    VkInstance instance = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    std::string name, why;
    bool unavailable = false;

    vulkan() {
        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "brume_consumer";
        app.apiVersion = VK_API_VERSION_1_0;
        VkInstanceCreateInfo ici{};
        ici.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        ici.pApplicationInfo = &app;
        if (const VkResult r = vkCreateInstance(&ici, nullptr, &instance); r != VK_SUCCESS) {
            instance = VK_NULL_HANDLE;
            unavailable = r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED;
            why = "vkCreateInstance: VkResult " + std::to_string(int(r)) +
                  (unavailable ? " (no Vulkan driver)" : "");
            return;
        }
        std::uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        vkEnumeratePhysicalDevices(instance, &n, devices.data());
        for (VkPhysicalDevice d : devices) {
            std::uint32_t qn = 0;
            vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, nullptr);
            std::vector<VkQueueFamilyProperties> families(qn);
            vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, families.data());
            for (std::uint32_t k = 0; k < qn && !physical; ++k)
                if (families[k].queueFlags & VK_QUEUE_COMPUTE_BIT) {
                    physical = d;
                    family = k;
                }
            if (physical) break;
        }
        if (!physical) {
            unavailable = true;
            why = n ? "no Vulkan device with a compute queue" : "no Vulkan device";
            return;
        }
        VkPhysicalDeviceProperties props{};
        vkGetPhysicalDeviceProperties(physical, &props);
        name = props.deviceName;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qci{};
        qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qci.queueFamilyIndex = family;
        qci.queueCount = 1;
        qci.pQueuePriorities = &priority;
        VkDeviceCreateInfo dci{};
        dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qci;
        if (const VkResult r = vkCreateDevice(physical, &dci, nullptr, &device); r != VK_SUCCESS) {
            device = VK_NULL_HANDLE;
            why = "vkCreateDevice on " + name + ": VkResult " + std::to_string(int(r));
            return;
        }
        vkGetDeviceQueue(device, family, 0, &queue);
    }
    ~vulkan() {
        if (device) vkDestroyDevice(device, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
    }
    vulkan(const vulkan&) = delete;
    vulkan& operator=(const vulkan&) = delete;
};

/// Runs the embedded pixel compute module `sh` over width x height invocations: its output
/// buffer (one vec4 per pixel, row 0 first) at the binding the interface names, its push
/// constants (the image size by role) at the offsets it gives. False (with a message) on failure.
bool run_compute(const vulkan& vk, const brume::embedded::shader& sh, int width, int height,
                 image& out) {
    if (sh.kind != brume::embedded::kind::spirv_compute || sh.sampler_count != 0 ||
        sh.buffer_count != 1 || std::string(sh.buffers[0].holds) != "outputs" ||
        sh.buffers[0].stride != 4) {
        std::fprintf(stderr,
                     "%s: expected a SPIR-V pixel compute module with one vec4 output "
                     "buffer and no textures\n",
                     sh.file);
        return false;
    }
    std::vector<unsigned char> push(sh.push_constant_bytes);
    for (std::size_t k = 0; k < sh.uniform_count; ++k) {
        const brume::embedded::uniform& u = sh.uniforms[k];
        const std::string role = u.role, type = u.type;
        std::uint32_t bytes = 0;
        unsigned char value[16] = {};
        if (role == "image_width" || role == "image_height" || type == "int") {
            const std::int32_t v = role == "image_width"    ? width
                                   : role == "image_height" ? height
                                                            : int(u.value[0]);
            std::memcpy(value, &v, bytes = 4);
        } else if (type == "float" || type == "vec3") {
            std::memcpy(value, u.value, bytes = type == "float" ? 4 : 12);
        }
        if (std::string(u.storage) != "push_constant" || bytes == 0 ||
            u.offset + bytes > push.size()) {
            std::fprintf(stderr, "%s: uniform %s (%s, %s) is not handled here\n", sh.file, u.name,
                         u.type, u.storage);
            return false;
        }
        std::memcpy(push.data() + u.offset, value, bytes);
    }

    // Every handle, destroyed in reverse order however the function returns.
    struct handles {
        VkDevice d;
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkShaderModule module = VK_NULL_HANDLE;
        VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
        VkPipelineLayout layout = VK_NULL_HANDLE;
        VkPipeline pipeline = VK_NULL_HANDLE;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        VkCommandPool commands = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        ~handles() {
            if (fence) vkDestroyFence(d, fence, nullptr);
            if (commands) vkDestroyCommandPool(d, commands, nullptr);
            if (pool) vkDestroyDescriptorPool(d, pool, nullptr);
            if (pipeline) vkDestroyPipeline(d, pipeline, nullptr);
            if (layout) vkDestroyPipelineLayout(d, layout, nullptr);
            if (set_layout) vkDestroyDescriptorSetLayout(d, set_layout, nullptr);
            if (module) vkDestroyShaderModule(d, module, nullptr);
            if (buffer) vkDestroyBuffer(d, buffer, nullptr);
            if (memory) vkFreeMemory(d, memory, nullptr);
        }
    } h{vk.device};
    auto ok = [&](VkResult r, const char* what) {
        if (r != VK_SUCCESS)
            std::fprintf(stderr, "%s: %s failed (VkResult %d)\n", sh.file, what, int(r));
        return r == VK_SUCCESS;
    };

    // The output buffer, host-visible so that it is read back by mapping it.
    const VkDeviceSize bytes = VkDeviceSize(width) * height * 4 * sizeof(float);
    VkBufferCreateInfo bci{};
    bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    bci.size = bytes;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (!ok(vkCreateBuffer(vk.device, &bci, nullptr, &h.buffer), "vkCreateBuffer")) return false;
    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(vk.device, h.buffer, &req);
    VkPhysicalDeviceMemoryProperties mem{};
    vkGetPhysicalDeviceMemoryProperties(vk.physical, &mem);
    const VkMemoryPropertyFlags host =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryAllocateInfo mai{};
    mai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = mem.memoryTypeCount;
    for (std::uint32_t k = 0; k < mem.memoryTypeCount && mai.memoryTypeIndex == mem.memoryTypeCount;
         ++k)
        if ((req.memoryTypeBits & (1u << k)) && (mem.memoryTypes[k].propertyFlags & host) == host)
            mai.memoryTypeIndex = k;
    if (mai.memoryTypeIndex == mem.memoryTypeCount) {
        std::fprintf(stderr, "%s: no host-visible, coherent memory for the output buffer\n",
                     sh.file);
        return false;
    }
    if (!ok(vkAllocateMemory(vk.device, &mai, nullptr, &h.memory), "vkAllocateMemory") ||
        !ok(vkBindBufferMemory(vk.device, h.buffer, h.memory, 0), "vkBindBufferMemory"))
        return false;

    // The pipeline: the module, one storage buffer, the push constants.
    VkShaderModuleCreateInfo smi{};
    smi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    smi.codeSize = sh.word_count * sizeof(std::uint32_t);
    smi.pCode = sh.words;
    if (!ok(vkCreateShaderModule(vk.device, &smi, nullptr, &h.module), "vkCreateShaderModule"))
        return false;
    VkDescriptorSetLayoutBinding binding{};
    binding.binding = sh.buffers[0].binding;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    binding.descriptorCount = 1;
    binding.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    VkDescriptorSetLayoutCreateInfo dsl{};
    dsl.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    dsl.bindingCount = 1;
    dsl.pBindings = &binding;
    if (!ok(vkCreateDescriptorSetLayout(vk.device, &dsl, nullptr, &h.set_layout),
            "vkCreateDescriptorSetLayout"))
        return false;
    const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, std::uint32_t(push.size())};
    VkPipelineLayoutCreateInfo pli{};
    pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &h.set_layout;
    pli.pushConstantRangeCount = push.empty() ? 0 : 1;
    pli.pPushConstantRanges = &range;
    if (!ok(vkCreatePipelineLayout(vk.device, &pli, nullptr, &h.layout), "vkCreatePipelineLayout"))
        return false;
    VkComputePipelineCreateInfo cpi{};
    cpi.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    cpi.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    cpi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    cpi.stage.module = h.module;
    cpi.stage.pName = sh.entry_point;
    cpi.layout = h.layout;
    if (!ok(vkCreateComputePipelines(vk.device, VK_NULL_HANDLE, 1, &cpi, nullptr, &h.pipeline),
            "vkCreateComputePipelines"))
        return false;

    // The descriptor set pointing at the buffer.
    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpi{};
    dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dpi.maxSets = 1;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = &size;
    if (!ok(vkCreateDescriptorPool(vk.device, &dpi, nullptr, &h.pool), "vkCreateDescriptorPool"))
        return false;
    VkDescriptorSetAllocateInfo dsa{};
    dsa.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    dsa.descriptorPool = h.pool;
    dsa.descriptorSetCount = 1;
    dsa.pSetLayouts = &h.set_layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (!ok(vkAllocateDescriptorSets(vk.device, &dsa, &set), "vkAllocateDescriptorSets"))
        return false;
    const VkDescriptorBufferInfo dbi{h.buffer, 0, bytes};
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = set;
    write.dstBinding = binding.binding;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    write.pBufferInfo = &dbi;
    vkUpdateDescriptorSets(vk.device, 1, &write, 0, nullptr);

    // One dispatch covering the image in the module's workgroups, then wait for it.
    VkCommandPoolCreateInfo cpci{};
    cpci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    cpci.queueFamilyIndex = vk.family;
    if (!ok(vkCreateCommandPool(vk.device, &cpci, nullptr, &h.commands), "vkCreateCommandPool"))
        return false;
    VkCommandBufferAllocateInfo cba{};
    cba.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cba.commandPool = h.commands;
    cba.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cba.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    if (!ok(vkAllocateCommandBuffers(vk.device, &cba, &cmd), "vkAllocateCommandBuffers"))
        return false;
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    if (!ok(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer")) return false;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, h.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, h.layout, 0, 1, &set, 0, nullptr);
    if (!push.empty())
        vkCmdPushConstants(cmd, h.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                           std::uint32_t(push.size()), push.data());
    const std::uint32_t gx = std::max(1u, sh.workgroup_size[0]),
                        gy = std::max(1u, sh.workgroup_size[1]);
    vkCmdDispatch(cmd, (std::uint32_t(width) + gx - 1) / gx, (std::uint32_t(height) + gy - 1) / gy,
                  1);
    // The shader's writes made visible to the host's read of the mapped memory.
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0,
                         1, &barrier, 0, nullptr, 0, nullptr);
    if (!ok(vkEndCommandBuffer(cmd), "vkEndCommandBuffer")) return false;
    VkFenceCreateInfo fci{};
    fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    if (!ok(vkCreateFence(vk.device, &fci, nullptr, &h.fence), "vkCreateFence")) return false;
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    if (!ok(vkQueueSubmit(vk.queue, 1, &submit, h.fence), "vkQueueSubmit") ||
        !ok(vkWaitForFences(vk.device, 1, &h.fence, VK_TRUE, 60'000'000'000ull), "vkWaitForFences"))
        return false;
    void* mapped = nullptr;
    if (!ok(vkMapMemory(vk.device, h.memory, 0, bytes, 0, &mapped), "vkMapMemory")) return false;
    out.width = width;
    out.height = height;
    out.rgba.assign(std::size_t(width) * height * 4, 0.0f);
    std::memcpy(out.rgba.data(), mapped, std::size_t(bytes));
    vkUnmapMemory(vk.device, h.memory);
    return true;
}

template <class Density>
image ring_native(int width, int height, Density density) {
    image img{width, height, std::vector<float>(std::size_t(width) * height * 4)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec4 v = consumer::ring_pixel<float>(x, y, width, height, density);
            std::copy(&v.x, &v.x + 4, &img.rgba[(std::size_t(y) * width + x) * 4]);
        }
    return img;
}

}  // namespace

int main() {
    int failures = 0;
    const float p = brume::hg_phase(0.5f, 0.8f);  // cos_theta = 0.5, g = 0.8
    const double expected = 0.0372112027522959;   // (1 - g²) / (4π (1 + g² - 2g cosθ)^1.5)
    std::printf("brume::hg_phase(0.5f, 0.8f) = %.9g (expected %.9g)\n", double(p), expected);
    if (!(std::fabs(double(p) - expected) <= 1e-6 * expected)) ++failures;

    // The embedded interface is the generator's: the ring's SPIR-V module is a pixel compute
    // module writing one vec4 per pixel at binding 0.
    const brume::embedded::shader& spv = consumer_shaders::ring_pixel_spv;
    const bool spv_ok = spv.word_count > 5 && spv.words[0] == 0x07230203u &&
                        spv.buffer_count == 1 && std::string(spv.buffers[0].holds) == "outputs" &&
                        spv.push_constant_bytes == 8;
    std::printf("ring_pixel.spv: %zu words, %s\n", spv.word_count, spv_ok ? "ok" : "UNEXPECTED");
    if (!spv_ok) ++failures;

    // The consumer's own density natively, and a 2 % denser one that the GPUs must not match;
    // the example scene natively (brume render, at build time).
    const int w = 64, h = 48;
    const image native =
        ring_native(w, h, [](const glm::vec3& q) { return consumer::ring_density<float>(q); });
    const image denser = ring_native(
        w, h, [](const glm::vec3& q) { return 1.02f * consumer::ring_density<float>(q); });
    image scene_native;
    if (!read_pfm(CONSUMER_SCENE_NATIVE_PFM, scene_native)) {
        std::fprintf(stderr, "cannot read %s\n", CONSUMER_SCENE_NATIVE_PFM);
        return 1;
    }
    const brume::embedded::uniform* sw = consumer_shaders::noise_frag.find_uniform("brume_width");
    if (!sw || int(sw->value[0]) != scene_native.width) {
        std::fprintf(stderr, "noise.frag: the header's image width differs from the render's\n");
        return 1;
    }

    auto check_ring = [&](const char* api, const char* file, bool ran, const image& gpu) {
        if (!ran) {
            ++failures;
            return;
        }
        double max_abs = 0, peak = 0;
        const double ring_db = psnr_rgb(native, gpu, &max_abs, &peak);
        const double denser_db = psnr_rgb(denser, gpu);
        std::printf(
            "%s (own density): %s vs native %.1f dB (max abs %.3g, peak %.3g), "
            "vs a 2%% denser native render %.1f dB; bound %.0f dB\n",
            file, api, ring_db, max_abs, peak, denser_db, psnr_bound_db);
        if (!(ring_db >= psnr_bound_db)) ++failures;
        if (!(denser_db < psnr_bound_db)) ++failures;
        if (!(peak > 0.05)) ++failures;  // an empty image would agree trivially
    };
    auto check_scene = [&](const char* api, const char* file, bool ran, const image& gpu) {
        if (!ran) {
            ++failures;
            return;
        }
        double max_abs = 0;
        const double scene_db = psnr_rgb(scene_native, gpu, &max_abs);
        std::printf(
            "noise scene: embedded %s on %s vs brume render --backend native %.1f dB "
            "(max abs %.3g); bound %.0f dB\n",
            file, api, scene_db, max_abs, psnr_bound_db);
        if (!(scene_db >= psnr_bound_db)) ++failures;
    };

    // The GLSL ES fragment shaders on GLES.
    int skipped = 0;
    {
        gles gl;
        if (!gl.why.empty()) {
            std::printf("SKIPPED: the GLES checks need EGL surfaceless + GLES 3 (%s)\n",
                        gl.why.c_str());
            ++skipped;
        } else {
            image gpu;
            check_ring("GLES", "ring_pixel.frag",
                       run_fragment(consumer_shaders::ring_pixel_frag, w, h, gpu), gpu);
            const bool ran = run_fragment(consumer_shaders::noise_frag, scene_native.width,
                                          scene_native.height, gpu);
            check_scene("GLES", "noise.frag", ran, gpu);
        }
    }

    // The SPIR-V compute modules on Vulkan.
    {
        vulkan vk;
        if (vk.unavailable) {
            std::printf("SKIPPED: the Vulkan checks need a Vulkan driver (%s)\n", vk.why.c_str());
            ++skipped;
        } else if (!vk.why.empty()) {
            std::fprintf(stderr, "Vulkan: %s\n", vk.why.c_str());
            ++failures;
        } else {
            std::printf("Vulkan device: %s\n", vk.name.c_str());
            image gpu;
            check_ring("Vulkan", "ring_pixel.spv",
                       run_compute(vk, consumer_shaders::ring_pixel_spv, w, h, gpu), gpu);
            const bool ran = run_compute(vk, consumer_shaders::noise_spv, scene_native.width,
                                         scene_native.height, gpu);
            check_scene("Vulkan", "noise.spv", ran, gpu);
        }
    }

    std::printf("%s\n", failures ? "FAILED" : skipped ? "passed, with checks SKIPPED" : "passed");
    return failures ? 1 : skipped ? 77 : 0;
}
