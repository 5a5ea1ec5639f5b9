// brume::gpu::texture_image: a sampled 1D, 2D or 3D texture as both GPU paths take it (GLES
// fragment_job::sampled, Vulkan compute_job::images), and the float <-> half conversions its
// R16F upload uses.
//
// Data layout: texel (x, y, z), channel c is element ((z * height + y) * width + x) *
// channels(format) + c, tightly packed (x fastest, no row padding). A 1D image has height =
// depth = 1, a 2D one depth = 1.
//
// Formats, and where their data comes from:
//   r8       unorm8: one byte per texel, read as byte / 255 (GL_R8, VK_FORMAT_R8_UNORM)
//   r16f     floats: one float per texel, rounded to half (to nearest, ties to even) on upload
//            by to_half() (GL_R16F, VK_FORMAT_R16_SFLOAT); beyond +-65504 it becomes +-inf
//   r32f     floats: one per texel (GL_R32F, VK_FORMAT_R32_SFLOAT)
//   rgb32f   floats: three per texel (GL_RGB32F; Vulkan devices rarely sample three-channel
//            formats, so there it is uploaded as R32G32B32A32_SFLOAT with alpha 1, which is
//            what GL returns for an RGB texture's alpha too)
//   rgba32f  floats: four per texel (GL_RGBA32F, VK_FORMAT_R32G32B32A32_SFLOAT)
// The other span must be empty. Each sample returns vec4(r, 0, 0, 1) for one channel.
//
// Sampling: one mip level, clamp-to-edge on every axis, normalised coordinates with texel
// centres at (i + 0.5) / size; `filter` is nearest or linear for both magnification and
// minification. texelFetch ignores the filter. Linear filtering of the 32-bit float formats is
// optional in both APIs (GLES: OES_texture_float_linear; Vulkan: the format's
// SAMPLED_IMAGE_FILTER_LINEAR feature); a device without it refuses the job
// (error::kind::unsupported) instead of silently filtering nearest. Hardware linear filtering
// quantises the interpolation weights (Vulkan reports the bits as subTexelPrecisionBits, 8 on
// most devices, 4 at the least), so it is no substitute for exact interpolation from
// texelFetch of an R32F image.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace brume::gpu {

enum class texel_format { r8, r16f, r32f, rgb32f, rgba32f };
enum class texel_filter { nearest, linear };

struct texture_image {
    int dimensions = 3;  // 1, 2 or 3
    int width = 1;
    int height = 1;  // 1 for a 1D image
    int depth = 1;   // 1 for a 1D or 2D image
    texel_format format = texel_format::r32f;
    texel_filter filter = texel_filter::nearest;
    std::span<const float> floats;         // every format but r8
    std::span<const std::uint8_t> unorm8;  // r8
};

// "r8", "r16f", ...; "nearest", "linear"; "texel_format(7)" for a value outside the enum.
std::string to_string(texel_format f);
std::string to_string(texel_filter f);
// Channels per texel in the data: 1, 3 or 4; 0 for a value outside the enum.
int channels(texel_format f) noexcept;
// True for the 32-bit float formats, whose linear filtering is optional.
bool is_float32(texel_format f) noexcept;

// IEEE 754 binary16 conversion: round to nearest, ties to even; overflow goes to inf, NaN stays
// NaN (quiet). from_half is exact.
std::uint16_t to_half(float f) noexcept;
float from_half(std::uint16_t h) noexcept;

// Empty when `t` is well formed (dimensions, sizes within `max_extent` (1D/2D sides) and
// `max_extent_3d`, a known format and filter, the data of the size the format needs);
// otherwise what is wrong, starting with `what` ("texture \"u_grid\"", "image at binding 2").
std::string texture_image_problem(const texture_image& t, std::string_view what, int max_extent,
                                  int max_extent_3d);

}  // namespace brume::gpu
