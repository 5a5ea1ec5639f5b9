// brume/codegen/shader_interface.hpp - what a runtime must bind to run an emitted shader, as a
// value returned with the GLSL (emit.hpp) and the SPIR-V (generate.hpp).
//
// The emitters decide every name, binding, offset, stride and the workgroup size once and
// record them here; the conformance check and the renderer read this value to fill the
// runtime's jobs, and tests compare it with what the SPIR-V declares. Nobody edits shader
// text or repeats a layout constant.
//
// Offsets are in floats within one invocation's record (buffers) or one pixel's texels
// (textures, render targets): every value the entry reads or writes is a float slot, a vecN
// taking N consecutive slots; an int or uint input is stored as a float holding its value,
// an int, uint or bool output is written as float (bool as 1.0 / 0.0).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ir.hpp"

namespace brume::codegen {

struct ShaderInterface {
    enum class Stage { compute, fragment };
    Stage stage = Stage::compute;
    std::string entry_point = "main";  ///< the GLSL function; SPIR-V names it at compilation
    /// local_size_x, _y, _z (compute); {1, 1, 1} for a fragment shader.
    std::array<std::uint32_t, 3> workgroup_size{1, 1, 1};

    /// One of the entry's parameters or outputs and its first float slot.
    struct Field {
        std::string name;          ///< the kernel's parameter / output name ("result" first)
        Shape shape;               ///< its type in the kernel
        std::uint32_t offset = 0;  ///< first float slot
    };
    std::vector<Field> inputs;        ///< per invocation, in parameter order
    std::vector<Field> outputs;       ///< per invocation: the return value, then out parameters
    std::uint32_t input_floats = 0;   ///< float slots of the inputs per invocation
    std::uint32_t output_floats = 0;  ///< float slots of the outputs per invocation

    /// A std430 storage buffer `layout(set, binding) buffer <block> { <element> <array>[]; }`.
    struct Buffer {
        std::uint32_t set = 0;
        std::uint32_t binding = 0;
        std::string block;   ///< "BrumeInput"
        std::string array;   ///< "brume_in"
        Shape element;       ///< float, or vec4 for pixels
        bool read = false;   ///< the shader reads it (`readonly` when !write)
        bool write = false;  ///< the shader writes it (`writeonly` when !read)
        /// inputs / outputs: per-invocation records; uniforms: the module uniforms, once,
        /// as members named by `uniforms` at their byte offsets (a pixel compute shader).
        enum class Holds { inputs, outputs, uniforms } holds = Holds::inputs;
        std::uint32_t stride = 0;  ///< floats per invocation: its record's length (uniforms:
                                   ///< the block's size in floats, a multiple of 4)
    };
    std::vector<Buffer> buffers;

    /// What a value the runtime sets means.
    enum class Role {
        value,         ///< a module uniform (a scene parameter)
        image_width,   ///< a pixel entry's image width in pixels (int)
        image_height,  ///< a pixel entry's image height in pixels (int)
    };
    /// A push-constant member at byte `offset` of the block at push-constant offset 0.
    struct PushConstant {
        std::string name;
        Shape shape;
        std::uint32_t offset = 0;  ///< bytes, std430
        Role role = Role::value;
    };
    std::vector<PushConstant> push_constants;
    std::uint32_t push_constant_bytes = 0;  ///< size of the push-constant block

    /// A uniform: a member of a std140 uniform block (Vulkan, `uniform_block_binding`), a
    /// member of the readonly storage buffer of Holds::uniforms (a pixel compute shader; std430
    /// byte `offset`), or a default-block `uniform` set by name (GLSL ES), with `offset` 0.
    struct Uniform {
        std::string name;
        Shape shape;
        std::uint32_t offset = 0;  ///< bytes in the block (std140)
        Role role = Role::value;
    };
    std::vector<Uniform> uniforms;
    bool uniform_block = false;  ///< the uniforms are one block at set 0, uniform_block_binding
    std::uint32_t uniform_block_binding = 0;
    std::string uniform_block_name;

    /// An RGBA32F input texture `uniform highp sampler2D <sampler>` read with texelFetch at
    /// the fragment's pixel: channel c holds input slot 4 * index + c.
    struct Texture {
        std::string sampler;
        std::uint32_t first_slot = 0;  ///< input slot of channel 0
    };
    std::vector<Texture> textures;

    /// A texture the kernel reads (a module sampler it reaches, codegen::sampler3d): in GLSL ES
    /// `uniform highp sampler2D/sampler3D <name>` on texture unit `binding` (set by name with
    /// glUniform1i; units after the input textures), in Vulkan GLSL
    /// `layout(set = 0, binding) uniform sampler3D <name>` (a combined image sampler, after
    /// the storage buffers and the uniform block). Texel coordinates are (x, y, z) with x
    /// fastest in the uploaded data; normalised coordinates put texel i's centre at (i + ½)/n.
    struct Sampler {
        std::string name;
        std::uint32_t dimension = 3;   ///< 2 or 3
        std::uint32_t binding = 0;     ///< Vulkan: binding in set 0; GLES: texture unit
        std::uint32_t components = 1;  ///< channels the kernel reads (1: R, 4: RGBA)
        /// The kernel samples it filtered (textureLod): bind with LINEAR min and mag filters
        /// and CLAMP_TO_EDGE, in a filterable format (R8, R16F; R32F needs
        /// OES_texture_float_linear on GLES). False: texelFetch only (any format, R32F exact).
        bool filtered = false;
    };
    std::vector<Sampler> samplers;

    /// An RGBA32F render target `layout(location) out vec4 <name>`: channel c holds output
    /// slot first_slot + c (unused channels are 0.0).
    struct Target {
        std::uint32_t location = 0;
        std::string name;
        std::uint32_t first_slot = 0;  ///< output slot of channel 0
    };
    std::vector<Target> targets;

    /// Workgroups that cover `n` invocations along `axis` (ceil(n / workgroup_size[axis])).
    std::uint32_t groups_for(std::uint64_t n, int axis = 0) const;
    /// The buffer at `binding` of set 0, or null.
    const Buffer* buffer_at(std::uint32_t binding) const;
    /// The push constant / uniform with role `r`, or null.
    const PushConstant* push_constant(Role r) const;
    const Uniform* uniform(Role r) const;
};

/// GLSL source and its interface.
struct EmittedShader {
    std::string glsl;
    ShaderInterface interface;
};

}  // namespace brume::codegen
