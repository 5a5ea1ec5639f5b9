// brume::gpu::read_spirv_interface: a minimal reader of the parts of a SPIR-V module that the
// compute runtime's interface convention is about: entry points and their workgroup sizes,
// descriptor bindings and their blocks' layout, the push-constant block's size. The runtime
// checks jobs with it; tests compare a generator's declared interface with it.
// It is no validator (SPIRV-Tools is); it only has to be safe on any input, including garbage.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace brume::gpu {

struct spirv_entry_point {
    std::uint32_t execution_model = 0;  // 5 = GLCompute, 4 = Fragment
    std::string name;
    // OpExecutionMode LocalSize x y z; all 0 when the module gives none (or uses LocalSizeId).
    std::array<std::uint32_t, 3> local_size{0, 0, 0};
};

struct spirv_binding {
    std::uint32_t set = 0;
    std::uint32_t binding = 0;
    bool has_set = false;
    bool storage_buffer = false;  // StorageBuffer class, or Uniform class + BufferBlock
    bool arrayed = false;         // an array of descriptors
    std::string what;  // "storage buffer", "uniform buffer", "combined image sampler (sampler3D)"
    // A combined image sampler (OpTypeSampledImage) and its image's OpTypeImage operands.
    bool sampled_image = false;
    std::uint32_t image_dim = 0;  // Dim: 0 = 1D, 1 = 2D, 2 = 3D, 3 = Cube, 4 = Rect, 5 = Buffer
    bool image_arrayed = false;   // sampler2DArray and the like
    bool image_multisampled = false;
    bool image_float = false;  // the sampled type is a float (sampler*, not isampler*/usampler*)
    bool image_depth = false;  // a shadow sampler (Depth = 1)
    // The block's members: byte offsets (OpMemberDecorate Offset) in member order, and the
    // ArrayStride of a runtime-array member (0 when there is none).
    std::vector<std::uint32_t> member_offsets;
    std::uint32_t runtime_array_stride = 0;
    bool non_writable = false;  // every member NonWritable (readonly)
    bool non_readable = false;  // every member NonReadable (writeonly)
};

struct spirv_interface {
    std::uint32_t version = 0;  // the header's version word, 0x00010000 for 1.0
    std::vector<spirv_entry_point> entry_points;
    std::vector<spirv_binding> bindings;
    bool has_push_constants = false;
    std::uint32_t push_constant_bytes = 0;  // a lower bound of the block's size in bytes
};

// Reads `words`; returns an explanation when the module is not even structurally SPIR-V.
std::optional<std::string> read_spirv_interface(std::span<const std::uint32_t> words,
                                                spirv_interface& out);

}  // namespace brume::gpu
