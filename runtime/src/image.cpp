// See image.hpp: what both GPU paths check of a sampled texture, and binary16 conversion.
#include <brume/gpu/image.hpp>

#include <bit>
#include <cmath>

namespace brume::gpu {

std::string to_string(texel_format f) {
    switch (f) {
        case texel_format::r8:
            return "r8";
        case texel_format::r16f:
            return "r16f";
        case texel_format::r32f:
            return "r32f";
        case texel_format::rgb32f:
            return "rgb32f";
        case texel_format::rgba32f:
            return "rgba32f";
    }
    return "texel_format(" + std::to_string(int(f)) + ")";
}

std::string to_string(texel_filter f) {
    switch (f) {
        case texel_filter::nearest:
            return "nearest";
        case texel_filter::linear:
            return "linear";
    }
    return "texel_filter(" + std::to_string(int(f)) + ")";
}

int channels(texel_format f) noexcept {
    switch (f) {
        case texel_format::r8:
        case texel_format::r16f:
        case texel_format::r32f:
            return 1;
        case texel_format::rgb32f:
            return 3;
        case texel_format::rgba32f:
            return 4;
    }
    return 0;
}

bool is_float32(texel_format f) noexcept {
    return f == texel_format::r32f || f == texel_format::rgb32f || f == texel_format::rgba32f;
}

std::uint16_t to_half(float f) noexcept {
    const std::uint32_t x = std::bit_cast<std::uint32_t>(f);
    const auto sign = std::uint16_t((x >> 16) & 0x8000u);
    const std::uint32_t mag = x & 0x7fffffffu;
    if (mag > 0x7f800000u) return std::uint16_t(sign | 0x7e00u);  // NaN
    // 65520 = 0x477ff000 lies halfway between the largest half, 65504, and 2^16; the tie goes
    // to the even neighbour, which is the overflow to inf.
    if (mag >= 0x477ff000u) return std::uint16_t(sign | 0x7c00u);
    if (mag < 0x38800000u) {
        // Below 2^-14, the smallest normal half: a multiple of 2^-24. Scaling by 2^24 is exact,
        // and nearbyint rounds ties to even in the default rounding mode; 1024 is the smallest
        // normal's encoding.
        const float scaled = std::bit_cast<float>(mag) * 16777216.0f;
        return std::uint16_t(sign | std::uint16_t(std::nearbyint(scaled)));
    }
    const std::uint32_t exponent = (mag >> 23) - 127 + 15;  // 1..30
    const std::uint32_t mantissa = mag & 0x7fffffu;
    std::uint32_t h = (exponent << 10) | (mantissa >> 13);
    const std::uint32_t rest = mantissa & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;  // a carry moves the exponent up
    return std::uint16_t(sign | h);
}

float from_half(std::uint16_t h) noexcept {
    const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16;
    const std::uint32_t exponent = (h >> 10) & 0x1fu;
    const std::uint32_t mantissa = h & 0x3ffu;
    if (exponent == 0) {
        const float v = float(mantissa) * (1.0f / 16777216.0f);  // exact: m * 2^-24
        return sign ? -v : v;
    }
    if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mantissa << 13));
    return std::bit_cast<float>(sign | ((exponent + 112) << 23) | (mantissa << 13));
}

std::string texture_image_problem(const texture_image& t, std::string_view what, int max_extent,
                                  int max_extent_3d) {
    const std::string w(what);
    if (t.dimensions < 1 || t.dimensions > 3)
        return w + " has dimensions = " + std::to_string(t.dimensions) + "; allowed are 1, 2, 3";
    const int c = channels(t.format);
    if (c == 0)
        return w + " has format " + to_string(t.format) +
               "; allowed are r8, r16f, r32f, rgb32f, rgba32f";
    if (t.filter != texel_filter::nearest && t.filter != texel_filter::linear)
        return w + " has filter " + to_string(t.filter) + "; allowed are nearest, linear";
    const std::string size =
        std::to_string(t.width) + "x" + std::to_string(t.height) + "x" + std::to_string(t.depth);
    if (t.dimensions < 3 && t.depth != 1)
        return w + " is " + size + "; a " + std::to_string(t.dimensions) + "D image has depth 1";
    if (t.dimensions < 2 && t.height != 1) return w + " is " + size + "; a 1D image has height 1";
    const int limit = t.dimensions == 3 ? max_extent_3d : max_extent;
    for (int side : {t.width, t.height, t.depth})
        if (side < 1 || side > limit)
            return w + " is " + size + "; each side of a " + std::to_string(t.dimensions) +
                   "D image must be in 1.." + std::to_string(limit) + " here";
    const std::size_t texels = std::size_t(t.width) * std::size_t(t.height) * std::size_t(t.depth);
    const std::size_t need = texels * std::size_t(c);
    const bool bytes = t.format == texel_format::r8;
    const std::size_t have = bytes ? t.unorm8.size() : t.floats.size();
    const char* field = bytes ? "unorm8" : "floats";
    const char* other = bytes ? "floats" : "unorm8";
    if (have != need)
        return w + " (" + to_string(t.format) + ", " + size + ") has " + std::to_string(have) +
               " values in `" + field + "`; it needs " + std::to_string(need);
    if ((bytes ? t.floats.size() : t.unorm8.size()) != 0)
        return w + " (" + to_string(t.format) + ") takes its data from `" + field + "`; `" + other +
               "` must be empty";
    return {};
}

}  // namespace brume::gpu
