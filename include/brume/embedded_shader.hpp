// brume/embedded_shader.hpp - the types of the headers that brume_add_shaders generates.
//
// A generated header (docs/codegen.md, "Shaders at build time") defines, in its own
// namespace, one `brume::embedded::shader` per generated file and `all`, the array of them:
//
//     namespace my_app_shaders {
//     inline constexpr char cloud_frag_text[] = "#version 300 es\n...";
//     inline constexpr brume::embedded::uniform cloud_frag_uniforms[] = {...};
//     inline constexpr brume::embedded::shader cloud_frag = {...};
//     inline constexpr std::uint32_t cloud_spv_words[] = {0x07230203u, ...};
//     inline constexpr brume::embedded::shader cloud_spv = {...};
//     inline constexpr const brume::embedded::shader* all[] = {&cloud_frag, &cloud_spv};
//     }
//
// The interface is codegen's ShaderInterface (brume/codegen/shader_interface.hpp) as plain
// constant data: what a runtime must bind, decided by the generator, never repeated by hand.
// Nothing here depends on the generator, so a program that only runs the shaders links
// brume::brume alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace brume::embedded {

/// What kind of program text or module a shader is.
enum class kind {
    es_fragment,    ///< GLSL ES 3.00 pixel fragment shader (a full-screen triangle's fragments)
    spirv_compute,  ///< SPIR-V pixel compute module (Vulkan)
    snippet,        ///< GLSL function library (no main): pasted after the user's own header
    spirv_kernels,  ///< SPIR-V, one compute entry point per kernel (shaders/README.md layout)
};

/// A value the runtime sets, and where: `storage` is "default" (a GLSL ES default-block
/// uniform, set by name; offset 0), "buffer" (a member of a compute module's readonly
/// uniforms buffer, std430 byte offset), "block" (a std140 uniform block member) or
/// "push_constant" (byte offset in the push-constant block).
struct uniform {
    const char* name;
    const char* type;  ///< GLSL type: "float", "vec3", "int", ...
    const char* storage;
    std::uint32_t offset;
    /// "value" (a scene tweakable or user uniform), "image_width" or "image_height".
    const char* role;
    /// The value the scene gives it (up to 4 components; ints exact); zeros otherwise.
    float value[4];
};

/// A texture the shader reads: GLES texture unit or Vulkan binding in set 0.
struct sampler {
    const char* name;
    std::uint32_t dimension;  ///< 2 or 3
    std::uint32_t binding;
    std::uint32_t components;  ///< channels read (1: R, 4: RGBA)
    bool filtered;             ///< LINEAR + CLAMP_TO_EDGE when true, texelFetch otherwise
};

/// A storage buffer of a compute module (set 0).
struct buffer {
    std::uint32_t binding;
    const char* block;
    const char* array;
    /// "outputs" (one vec4 per pixel), "inputs", or "uniforms" (the uniforms' block).
    const char* holds;
    std::uint32_t stride;  ///< floats per invocation (uniforms: the block's size in floats)
};

struct shader {
    const char* name;  ///< the scene's file stem, the kernel's name, or the set's name
    const char* file;  ///< the file written next to the header, e.g. "cloud.frag"
    embedded::kind kind;
    const char* entry_point;     ///< "main" or the compute entry point
    std::string_view text;       ///< GLSL text (empty for SPIR-V)
    const std::uint32_t* words;  ///< SPIR-V words (null for GLSL)
    std::size_t word_count;
    std::uint32_t workgroup_size[3];
    const uniform* uniforms;
    std::size_t uniform_count;
    const sampler* samplers;
    std::size_t sampler_count;
    const buffer* buffers;
    std::size_t buffer_count;
    /// Push-constant block size in bytes (a pixel compute module: int width, int height).
    std::uint32_t push_constant_bytes;

    /// The uniform named `n`, or null.
    constexpr const embedded::uniform* find_uniform(std::string_view n) const {
        for (std::size_t k = 0; k < uniform_count; ++k)
            if (n == uniforms[k].name) return &uniforms[k];
        return nullptr;
    }
};

}  // namespace brume::embedded
