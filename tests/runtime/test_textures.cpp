// Sampled 1D/2D/3D textures (brume/gpu/image.hpp) on both GPU paths: exact texelFetch, hardware
// linear filtering against trilinear interpolation computed here, clamp-to-edge, LUT fetches,
// and the refusals of malformed jobs. The Vulkan shaders are tests/runtime/tex_*.comp.
#include <doctest/doctest.h>

#include "gpu_test.hpp"

#include <brume/gpu/spirv_interface.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "spirv/tex_fetch_3d.spv.h"
#include "spirv/tex_luts.spv.h"
#include "spirv/tex_sample_3d.spv.h"

namespace gpu = brume::gpu;
using gpu::test::gles;
using gpu::test::vulkan;

namespace {

bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// An unorm8 texel reads as byte / 255 to within one float ulp: the APIs define the value as
// c / (2^8 - 1) but not its rounding, and llvmpipe multiplies by 1/255.
bool is_unorm8(float got, std::uint8_t byte) {
    const float want = float(byte) / 255.0f;
    return got == want || got == std::nextafter(want, 2.0f) || got == std::nextafter(want, -1.0f);
}

template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

// Floats that are easy to get wrong: signed zero, extremes, subnormals, non-dyadic fractions.
float special(std::size_t i) {
    static const float v[] = {-0.0f,           1.0f / 3.0f, 3.4028235e38f, -3.4028235e38f,
                              1.17549435e-38f, 1e-40f,      16777217.0f,   0.1f,
                              -2.5e-20f,       3.14159265f, 7.0f,          -1234.5678f};
    return v[i % (sizeof v / sizeof v[0])];
}

// The sampler's value at normalised coordinates `p` of a one-channel image with `n` texels per
// axis: texel centres at (i + 0.5) / n, clamp-to-edge, linear weights in double. Also the
// range (max - min) of the texels it mixes, which the filtering error scales with.
struct filtered {
    double value, range;
};
filtered trilinear(const std::vector<double>& v, std::array<int, 3> n, std::array<double, 3> p) {
    int i0[3], i1[3];
    double a[3];
    for (int k = 0; k < 3; ++k) {
        const double x = p[std::size_t(k)] * n[std::size_t(k)] - 0.5;
        const double f = std::floor(x);
        a[k] = x - f;
        i0[k] = std::clamp(int(f), 0, n[std::size_t(k)] - 1);
        i1[k] = std::clamp(int(f) + 1, 0, n[std::size_t(k)] - 1);
    }
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int c = 0; c < 8; ++c) {
        const int x = c & 1 ? i1[0] : i0[0], y = c & 2 ? i1[1] : i0[1], z = c & 4 ? i1[2] : i0[2];
        const double t =
            v[(std::size_t(z) * std::size_t(n[1]) + std::size_t(y)) * std::size_t(n[0]) +
              std::size_t(x)];
        const double w =
            (c & 1 ? a[0] : 1 - a[0]) * (c & 2 ? a[1] : 1 - a[1]) * (c & 4 ? a[2] : 1 - a[2]);
        sum += w * t;
        if (w > 0) lo = std::min(lo, t), hi = std::max(hi, t);
    }
    return {sum, hi - lo};
}

// The bound on |hardware linear filter - trilinear| used below. Hardware filtering computes the
// weight of each axis in fixed point with b bits below the texel (Vulkan's
// subTexelPrecisionBits: 8 on llvmpipe and most GPUs; GL has no query, so 8 is assumed there),
// so each weight is off by at most 2^-b, and since the values being mixed along one axis are
// within the range R of the texels involved, each of the three axes adds at most 2^-b * R.
// Each of the three interpolation stages may also round its result to the format's own
// precision q (unorm8 filters in 8-bit fixed point on llvmpipe: q = 1/255; half: one ulp of
// the largest value); the float coordinate arithmetic adds far less than either.
double filter_bound(double range, double q, int sub_texel_bits = 8) {
    return 3.0 * std::ldexp(range, -sub_texel_bits) + 3.0 * q;
}

// A 3D test volume: smooth enough to be realistic, uneven enough that a wrong axis order, a
// half-texel shift or a repeat wrap shows: v(x, y, z) in [0, 1].
double volume(int x, int y, int z) {
    return 0.5 + 0.3 * std::sin(0.9 * x + 0.2 * y * y) * std::cos(0.7 * z) + 0.02 * x - 0.015 * z;
}

// Probe points strictly inside, between texel centres, at fractions that 8-bit weights cannot
// represent exactly.
std::vector<std::array<float, 4>> probe_points(int count) {
    std::vector<std::array<float, 4>> p;
    for (int i = 0; i < count; ++i)
        p.push_back({float(std::fmod(0.05 + 0.6180339887 * i, 0.9)) + 0.05f,
                     float(std::fmod(0.11 + 0.4142135623 * i, 0.9)) + 0.05f,
                     float(std::fmod(0.23 + 0.7320508075 * i, 0.9)) + 0.05f, 0.0f});
    return p;
}

// ---- GLES shaders ----
// Pixel (x, y) of a W x (H*D) target fetches voxel (x, y % H, y / H).
const char* gles_fetch_3d = R"(#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
uniform highp sampler3D u_grid;
uniform int u_height;
layout(location = 0) out vec4 colour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    colour = texelFetch(u_grid, ivec3(p.x, p.y % u_height, p.y / u_height), 0);
}
)";

// Pixel x samples the grid at the point stored in texel x of u_points (an RGBA32F texture).
const char* gles_sample_3d = R"(#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
uniform highp sampler2D u_points;
uniform highp sampler3D u_grid;
layout(location = 0) out vec4 colour;
void main() {
    vec3 p = texelFetch(u_points, ivec2(gl_FragCoord.xy), 0).xyz;
    colour = texture(u_grid, p);
}
)";

// A 1D LUT (a height-1 sampler2D) and a 2D LUT: pixel (x, 0) fetches lut1 texel x, pixel
// (x, 1) fetches lut2 texel (x % W2, x / W2).
const char* gles_luts = R"(#version 300 es
precision highp float;
precision highp int;
uniform highp sampler2D u_lut1;
uniform highp sampler2D u_lut2;
uniform int u_w2;
layout(location = 0) out vec4 colour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    colour = p.y == 0 ? texelFetch(u_lut1, ivec2(p.x, 0), 0)
                      : texelFetch(u_lut2, ivec2(p.x % u_w2, p.x / u_w2), 0);
}
)";

gpu::texture_image grid_image(int w, int h, int d, gpu::texel_format f, gpu::texel_filter filter,
                              std::span<const float> floats,
                              std::span<const std::uint8_t> bytes = {}) {
    gpu::texture_image t;
    t.dimensions = 3;
    t.width = w;
    t.height = h;
    t.depth = d;
    t.format = f;
    t.filter = filter;
    t.floats = floats;
    t.unorm8 = bytes;
    return t;
}

}  // namespace

TEST_CASE("to_half rounds to nearest even and from_half inverts it on every half") {
    int mismatches = 0;
    for (std::uint32_t h = 0; h < 0x10000u; ++h) {
        const float f = gpu::from_half(std::uint16_t(h));
        const bool nan = ((h >> 10) & 0x1fu) == 0x1fu && (h & 0x3ffu);
        if (nan) {
            mismatches += !std::isnan(f) || !std::isnan(gpu::from_half(gpu::to_half(f)));
            continue;
        }
        mismatches += gpu::to_half(f) != h;
    }
    CHECK(mismatches == 0);
    CHECK(gpu::from_half(0x3c00) == 1.0f);
    CHECK(gpu::from_half(0x7bff) == 65504.0f);
    CHECK(gpu::from_half(0x0001) == std::ldexp(1.0f, -24));
    CHECK(std::signbit(gpu::from_half(0x8000)));
    // Ties: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10 and goes to the even 1; 1 + 3 * 2^-11
    // goes up to the even 1 + 2^-9.
    CHECK(gpu::to_half(1.0f + std::ldexp(1.0f, -11)) == 0x3c00);
    CHECK(gpu::to_half(1.0f + 3 * std::ldexp(1.0f, -11)) == 0x3c02);
    CHECK(gpu::to_half(1.0f + std::ldexp(1.0f, -11) + std::ldexp(1.0f, -20)) == 0x3c01);
    CHECK(gpu::to_half(65519.0f) == 0x7bff);
    CHECK(gpu::to_half(65520.0f) == 0x7c00);  // the tie rounds to even: inf
    CHECK(gpu::to_half(-1e10f) == 0xfc00);
    CHECK(gpu::to_half(std::ldexp(1.0f, -25)) == 0x0000);  // a tie between 0 and 2^-24
    CHECK(gpu::to_half(std::ldexp(3.0f, -26)) == 0x0001);
    CHECK(gpu::to_half(std::ldexp(1023.5f, -24)) == 0x0400);  // up into the normals
}

TEST_CASE("texture_image_problem names what is wrong and what is allowed") {
    std::vector<float> f(24);
    auto t = grid_image(4, 3, 2, gpu::texel_format::r32f, gpu::texel_filter::nearest, f);
    CHECK(gpu::texture_image_problem(t, "x", 16, 16).empty());
    auto problem = [&](gpu::texture_image u) { return gpu::texture_image_problem(u, "x", 16, 8); };
    auto u = t;
    u.dimensions = 4;
    CHECK(problem(u) == "x has dimensions = 4; allowed are 1, 2, 3");
    u = t;
    u.format = gpu::texel_format(9);
    CHECK(problem(u) ==
          "x has format texel_format(9); allowed are r8, r16f, r32f, rgb32f, rgba32f");
    u = t;
    u.filter = gpu::texel_filter(5);
    CHECK(problem(u) == "x has filter texel_filter(5); allowed are nearest, linear");
    u = t;
    u.dimensions = 2;
    CHECK(problem(u) == "x is 4x3x2; a 2D image has depth 1");
    u = t;
    u.depth = 9;
    CHECK(problem(u) == "x is 4x3x9; each side of a 3D image must be in 1..8 here");
    u = t;
    u.format = gpu::texel_format::rgba32f;
    CHECK(problem(u) == "x (rgba32f, 4x3x2) has 24 values in `floats`; it needs 96");
    u = t;
    u.format = gpu::texel_format::r8;
    CHECK(problem(u) == "x (r8, 4x3x2) has 0 values in `unorm8`; it needs 24");
    std::vector<std::uint8_t> b(24);
    u.unorm8 = b;
    CHECK(problem(u) == "x (r8) takes its data from `unorm8`; `floats` must be empty");
}

// ---------------------------------------------------------------------------------------------
// GLES
// ---------------------------------------------------------------------------------------------
TEST_CASE("gles texelFetch of 3D r32f, r16f and r8 textures returns the uploaded texels") {
    gpu::gles_context& gl = gles();
    const int w = 7, h = 5, d = 3;  // three different sides: a swapped axis shows
    const std::size_t n = std::size_t(w) * h * d;
    std::vector<float> f(n);
    std::vector<std::uint8_t> bytes(n);
    for (std::size_t k = 0; k < n; ++k) {
        f[k] = special(k) * (k % 2 ? 1.0f : -1.0f);
        bytes[k] = std::uint8_t((k * 37 + 11) % 256);
    }
    struct format_case {
        gpu::texel_format format;
        std::span<const float> floats;
        std::span<const std::uint8_t> bytes;
    };
    for (const format_case& c :
         {format_case{gpu::texel_format::r32f, f, {}}, format_case{gpu::texel_format::r16f, f, {}},
          format_case{gpu::texel_format::r8, {}, bytes}}) {
        gpu::fragment_job job;
        job.source = gles_fetch_3d;
        job.width = w;
        job.height = h * d;
        job.sampled = {{"u_grid", grid_image(w, h, d, c.format, gpu::texel_filter::linear, c.floats,
                                             c.bytes)}};
        if (c.format == gpu::texel_format::r32f) job.sampled[0].image.filter = {};
        job.uniforms = {{"u_height", h}};
        const auto rgba = gl.run(job);
        int bad = 0;
        for (int z = 0; z < d; ++z)
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const std::size_t k =
                        (std::size_t(z) * h + std::size_t(y)) * w + std::size_t(x);
                    const std::size_t p =
                        ((std::size_t(z) * h + std::size_t(y)) * w + std::size_t(x)) * 4;
                    float want = f[k];
                    if (c.format == gpu::texel_format::r16f)
                        want = gpu::from_half(gpu::to_half(f[k]));
                    bool ok = rgba[p + 1] == 0.0f && rgba[p + 2] == 0.0f && rgba[p + 3] == 1.0f;
                    if (c.format == gpu::texel_format::r8)
                        ok = ok && is_unorm8(rgba[p], bytes[k]);
                    else
                        ok = ok && (same_bits(rgba[p], want) ||
                                    (std::isnan(want) && std::isnan(rgba[p])));
                    if (!ok && bad++ < 4)
                        FAIL_CHECK(gpu::to_string(c.format), " voxel (", x, ", ", y, ", ", z,
                                   "): ", rgba[p], " ", rgba[p + 1], " ", rgba[p + 2], " ",
                                   rgba[p + 3], ", uploaded ", f[k], " / ", int(bytes[k]));
                }
        CHECK_MESSAGE(bad == 0, gpu::to_string(c.format));
    }
}

namespace {

// Runs gles_sample_3d at `points` on a w x h x d grid; returns the red channels.
std::vector<float> gles_sample(const gpu::texture_image& grid,
                               const std::vector<std::array<float, 4>>& points,
                               const gpu::gles_options* options = nullptr) {
    std::vector<float> p;
    for (const auto& q : points) p.insert(p.end(), q.begin(), q.end());
    gpu::fragment_job job;
    job.source = gles_sample_3d;
    job.width = int(points.size());
    job.height = 1;
    job.textures = {{"u_points", job.width, 1, p}};
    job.sampled = {{"u_grid", grid}};
    std::vector<float> rgba;
    if (options) {
        gpu::gles_context other(*options);
        rgba = other.run(job);
    } else {
        rgba = gles().run(job);
    }
    std::vector<float> red;
    for (std::size_t i = 0; i < points.size(); ++i) red.push_back(rgba[i * 4]);
    return red;
}

// The R8 and R16F copies of volume() on a w x h x d grid, and the values they hold.
struct test_grid {
    int w, h, d;
    std::vector<std::uint8_t> bytes;
    std::vector<float> floats;    // volume() itself, uploaded as r16f (halved) or r32f
    std::vector<double> as_r8;    // what the r8 texture holds
    std::vector<double> as_r16f;  // what the r16f texture holds
    std::vector<double> as_r32f;
    explicit test_grid(int w_, int h_, int d_) : w(w_), h(h_), d(d_) {
        for (int z = 0; z < d; ++z)
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const double v = volume(x, y, z);
                    bytes.push_back(std::uint8_t(std::lround(v * 255)));
                    floats.push_back(float(v));
                    as_r8.push_back(bytes.back() / 255.0);
                    as_r16f.push_back(gpu::from_half(gpu::to_half(floats.back())));
                    as_r32f.push_back(floats.back());
                }
    }
    std::array<int, 3> n() const { return {w, h, d}; }
};

}  // namespace

TEST_CASE("gles linear filtering of r8 and r16f 3D textures is trilinear within the bound") {
    const test_grid g(9, 6, 5);
    const auto points = probe_points(200);
    for (auto format : {gpu::texel_format::r8, gpu::texel_format::r16f}) {
        const bool r8 = format == gpu::texel_format::r8;
        const auto got =
            gles_sample(grid_image(g.w, g.h, g.d, format, gpu::texel_filter::linear,
                                   r8 ? std::span<const float>{} : std::span<const float>(g.floats),
                                   r8 ? std::span<const std::uint8_t>(g.bytes)
                                      : std::span<const std::uint8_t>{}),
                        points);
        // q: one unorm8 step; for half, one ulp at the values' magnitude (< 1: 2^-11).
        const double q = r8 ? 1.0 / 255 : std::ldexp(1.0, -11);
        double worst = 0, worst_ratio = 0, nearest_worst = 0;
        int bad = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::array<double, 3> p{points[i][0], points[i][1], points[i][2]};
            const filtered want = trilinear(r8 ? g.as_r8 : g.as_r16f, g.n(), p);
            const double err = std::abs(got[i] - want.value), bound = filter_bound(want.range, q);
            worst = std::max(worst, err);
            worst_ratio = std::max(worst_ratio, err / bound);
            if (err > bound && bad++ < 4)
                FAIL_CHECK(gpu::to_string(format), " at (", p[0], ", ", p[1], ", ", p[2],
                           "): ", got[i], " vs trilinear ", want.value, ", error ", err,
                           " > bound ", bound);
            // A nearest lookup would be far off at these points: the test can tell them apart.
            const filtered centre = trilinear(
                r8 ? g.as_r8 : g.as_r16f, g.n(),
                {(std::floor(p[0] * g.w) + 0.5) / g.w, (std::floor(p[1] * g.h) + 0.5) / g.h,
                 (std::floor(p[2] * g.d) + 0.5) / g.d});
            nearest_worst = std::max(nearest_worst, std::abs(centre.value - want.value));
        }
        CHECK(bad == 0);
        CHECK(nearest_worst > 10 * worst);
        std::printf(
            "gles %s linear: worst |filtered - trilinear| %.3g (%.2f of the bound) over "
            "%zu points; nearest would be %.3g off\n",
            gpu::to_string(format).c_str(), worst, worst_ratio, points.size(), nearest_worst);
    }
}

TEST_CASE("gles linear filtering of r32f needs OES_texture_float_linear and is refused without") {
    const test_grid g(4, 4, 4);
    const auto points = probe_points(50);
    const auto image =
        grid_image(g.w, g.h, g.d, gpu::texel_format::r32f, gpu::texel_filter::linear, g.floats);
    const gpu::gles_options core_only{.platform = "", .allow_float_linear = false};
    const std::string msg = message_of([&] { gles_sample(image, points, &core_only); });
    CHECK(msg.find("sampled texture \"u_grid\" asks for linear filtering of r32f") !=
          std::string::npos);
    CHECK(msg.find("use nearest and interpolate texelFetch results") != std::string::npos);
    try {
        gles_sample(image, points, &core_only);
    } catch (const gpu::error& e) {
        CHECK(e.error_kind() == gpu::error::kind::unsupported);
    }
    std::printf("gles OES_texture_float_linear: %s\n", gles().info().float_linear ? "yes" : "no");
    if (!gles().info().float_linear) {
        CHECK_THROWS_WITH_AS(gles_sample(image, points),
                             doctest::Contains("OES_texture_float_linear is missing"), gpu::error);
        return;
    }
    // With the extension the filter works, within the same bound as r8 and r16f.
    const auto got = gles_sample(image, points);
    int bad = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const filtered want =
            trilinear(g.as_r32f, g.n(), {points[i][0], points[i][1], points[i][2]});
        bad += std::abs(got[i] - want.value) > filter_bound(want.range, 1e-6);
    }
    CHECK(bad == 0);
}

TEST_CASE("gles clamp-to-edge holds outside [0, 1] on every axis of a 3D texture") {
    // Each face of the grid differs from the opposite one, so a repeat or mirror wrap would show.
    const test_grid g(5, 4, 3);
    std::vector<std::array<float, 4>> points;
    std::vector<std::array<int, 3>> edge;  // the texel the point must read
    const float outside[] = {-0.7f, -0.01f, 1.01f, 1.9f};
    const auto inside = probe_points(6);
    for (int axis = 0; axis < 3; ++axis)
        for (float o : outside)
            for (const auto& q : inside) {
                auto p = q;
                p[std::size_t(axis)] = o;
                points.push_back(p);
                std::array<int, 3> t{};
                for (int k = 0; k < 3; ++k) {
                    const int n = g.n()[std::size_t(k)];
                    t[std::size_t(k)] =
                        std::clamp(int(std::floor(p[std::size_t(k)] * n)), 0, n - 1);
                }
                edge.push_back(t);
            }
    for (auto filter : {gpu::texel_filter::nearest, gpu::texel_filter::linear}) {
        const auto got = gles_sample(
            grid_image(g.w, g.h, g.d, gpu::texel_format::r8, filter, {}, g.bytes), points);
        int bad = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::array<double, 3> p{points[i][0], points[i][1], points[i][2]};
            // Nearest reads the clamped texel exactly; linear equals the trilinear value with
            // the outside axis clamped, within the filter bound.
            const std::uint8_t texel =
                g.bytes[(std::size_t(edge[i][2]) * g.h + std::size_t(edge[i][1])) * g.w +
                        std::size_t(edge[i][0])];
            double want = texel / 255.0;
            bool ok = is_unorm8(got[i], texel);
            if (filter == gpu::texel_filter::linear) {
                const filtered f = trilinear(g.as_r8, g.n(), p);
                want = f.value;
                ok = std::abs(got[i] - want) <= filter_bound(f.range, 1.0 / 255);
            }
            if (!ok && bad++ < 4)
                FAIL_CHECK(gpu::to_string(filter), " at (", p[0], ", ", p[1], ", ", p[2],
                           "): ", got[i], ", clamped to the edge ", want);
        }
        CHECK_MESSAGE(bad == 0, gpu::to_string(filter));
    }
    // Outside on one axis by more than half a texel, linear filtering reads only the edge
    // plane: two points with different outside coordinates agree exactly.
    const auto a = gles_sample(
        grid_image(g.w, g.h, g.d, gpu::texel_format::r8, gpu::texel_filter::linear, {}, g.bytes),
        {{-0.5f, 0.4f, 0.6f, 0},
         {-3.0f, 0.4f, 0.6f, 0},
         {1.2f, 0.4f, 0.6f, 0},
         {7.0f, 0.4f, 0.6f, 0}});
    CHECK(a[0] == a[1]);
    CHECK(a[2] == a[3]);
    CHECK(a[0] != a[2]);
}

TEST_CASE("gles 1D and 2D rgba32f and rgb32f LUT fetches are exact") {
    gpu::gles_context& gl = gles();
    for (auto format : {gpu::texel_format::rgba32f, gpu::texel_format::rgb32f}) {
        const int c = gpu::channels(format);
        const int n1 = 33, w2 = 6, h2 = 5;  // 1D: 33 texels; 2D: 6 x 5 = 30
        std::vector<float> lut1(std::size_t(n1 * c)), lut2(std::size_t(w2 * h2 * c));
        for (std::size_t k = 0; k < lut1.size(); ++k) lut1[k] = special(k + 3) * float(k % 5);
        for (std::size_t k = 0; k < lut2.size(); ++k) lut2[k] = special(k) + float(k);
        gpu::texture_image one;
        one.dimensions = 1;
        one.width = n1;
        one.format = format;
        one.filter = gpu::texel_filter::nearest;
        one.floats = lut1;
        gpu::texture_image two = one;
        two.dimensions = 2;
        two.width = w2;
        two.height = h2;
        two.floats = lut2;
        gpu::fragment_job job;
        job.source = gles_luts;
        job.width = n1;
        job.height = 2;
        job.sampled = {{"u_lut1", one}, {"u_lut2", two}};
        job.uniforms = {{"u_w2", w2}};
        const auto rgba = gl.run(job);
        int bad = 0;
        for (int row = 0; row < 2; ++row)
            for (int x = 0; x < (row ? w2 * h2 : n1); ++x)
                for (int k = 0; k < 4; ++k) {
                    const float got =
                        rgba[(std::size_t(row) * n1 + std::size_t(x)) * 4 + std::size_t(k)];
                    const auto& lut = row ? lut2 : lut1;
                    const float want = k < c ? lut[std::size_t(x * c + k)] : 1.0f;
                    if (!same_bits(got, want) && bad++ < 4)
                        FAIL_CHECK(gpu::to_string(format), " lut", row + 1, " texel ", x,
                                   " channel ", k, ": ", got, " != ", want);
                }
        CHECK_MESSAGE(bad == 0, gpu::to_string(format));
    }
}

TEST_CASE("gles refuses sampled textures that do not match the job or the shader") {
    gpu::gles_context& gl = gles();
    const test_grid g(4, 3, 2);
    auto job = [&] {
        gpu::fragment_job j;
        j.source = gles_fetch_3d;
        j.width = g.w;
        j.height = g.h * g.d;
        j.sampled = {{"u_grid", grid_image(g.w, g.h, g.d, gpu::texel_format::r32f,
                                           gpu::texel_filter::nearest, g.floats)}};
        j.uniforms = {{"u_height", g.h}};
        return j;
    };
    auto refused = [&](const gpu::fragment_job& j, const char* needle) {
        try {
            gl.run(j);
            FAIL("accepted; expected an error containing ", needle);
        } catch (const gpu::error& e) {
            MESSAGE(std::string(e.what()));
            CHECK(e.error_kind() == gpu::error::kind::invalid_argument);
            CHECK(std::string(e.what()).find(needle) != std::string::npos);
        }
    };
    CHECK(gl.run(job())[0] == g.floats[0]);

    auto j = job();
    j.sampled[0].image.depth = 3;
    refused(j, "sampled texture \"u_grid\" (r32f, 4x3x3) has 24 values in `floats`; it needs 36");
    j = job();
    j.sampled[0].image.format = gpu::texel_format(17);
    refused(j, "has format texel_format(17); allowed are r8, r16f, r32f, rgb32f, rgba32f");
    j = job();
    j.sampled[0].image.filter = gpu::texel_filter(3);
    refused(j, "has filter texel_filter(3); allowed are nearest, linear");
    j = job();
    j.sampled[0].image.format = gpu::texel_format::r8;
    refused(j, "(r8, 4x3x2) has 0 values in `unorm8`; it needs 24");
    j = job();
    j.sampled[0].image.dimensions = 2;
    j.sampled[0].image.depth = 1;
    j.sampled[0].image.floats = std::span(g.floats).first(12);
    refused(j,
            "\"u_grid\" is a sampler3D in the shader, not the sampler2D the job's texture needs");
    j = job();
    j.sampled.push_back(j.sampled[0]);
    refused(j, "two textures are bound to the sampler \"u_grid\"");
    j = job();
    j.sampled[0].sampler = "u_gird";
    refused(j, "no active sampler named \"u_gird\"");
    // The shader declares a sampler the job lacks: strict mode demands every active sampler.
    j = job();
    j.sampled.clear();
    refused(j, "no value or texture for the active uniform(s) u_grid");
    j.strict = false;  // ...then it reads a unit without a texture: (0, 0, 0, 1)
    const auto none = gl.run(j);
    CHECK(none[0] == 0.0f);
    CHECK(none[3] == 1.0f);
}

// ---------------------------------------------------------------------------------------------
// Vulkan
// ---------------------------------------------------------------------------------------------
namespace {

template <std::size_t N>
std::span<const std::uint32_t> words(const std::uint32_t (&a)[N]) {
    return {a, N};
}

// tex_sample_3d.comp at `points`; the red channels.
std::vector<float> vk_sample(const gpu::texture_image& grid,
                             const std::vector<std::array<float, 4>>& points) {
    std::vector<std::array<float, 4>> out(points.size());
    gpu::compute_job job;
    job.spirv = words(brume_tex_sample_3d_spv);
    job.buffers = {gpu::in(points), gpu::out(out)};
    job.images = {{2, grid}};
    job.push(std::uint32_t(points.size()));
    job.groups = {std::uint32_t((points.size() + 63) / 64), 1, 1};
    vulkan().run(job);
    std::vector<float> red;
    for (const auto& o : out) red.push_back(o[0]);
    return red;
}

}  // namespace

TEST_CASE("spirv interface reads combined image samplers with their dimensions") {
    gpu::spirv_interface iface;
    REQUIRE_FALSE(gpu::read_spirv_interface(words(brume_tex_luts_spv), iface));
    REQUIRE(iface.bindings.size() == 3);
    CHECK(iface.bindings[0].storage_buffer);
    CHECK_FALSE(iface.bindings[0].sampled_image);
    const auto& one = iface.bindings[1];
    const auto& two = iface.bindings[2];
    CHECK(one.binding == 1);
    CHECK(one.sampled_image);
    CHECK(one.image_dim == 0);
    CHECK(one.image_float);
    CHECK(one.what == "combined image sampler (sampler1D)");
    CHECK(two.binding == 3);
    CHECK(two.image_dim == 1);
    CHECK(two.what == "combined image sampler (sampler2D)");
    CHECK_FALSE(two.storage_buffer);
}

TEST_CASE("vulkan texelFetch of 3D r32f, r16f and r8 images returns the uploaded texels") {
    gpu::vulkan_context& vk = vulkan();
    const int w = 7, h = 5, d = 3;
    const std::size_t n = std::size_t(w) * h * d;
    std::vector<float> f(n);
    std::vector<std::uint8_t> bytes(n);
    std::vector<std::array<int, 4>> voxels;
    for (std::size_t k = 0; k < n; ++k) {
        f[k] = special(k) * (k % 2 ? 1.0f : -1.0f);
        bytes[k] = std::uint8_t((k * 37 + 11) % 256);
    }
    // Every voxel, in an order unlike the storage order.
    for (int z = d - 1; z >= 0; --z)
        for (int x = 0; x < w; ++x)
            for (int y = h - 1; y >= 0; --y) voxels.push_back({x, y, z, 0});
    for (auto format : {gpu::texel_format::r32f, gpu::texel_format::r16f, gpu::texel_format::r8}) {
        const bool r8 = format == gpu::texel_format::r8;
        std::vector<std::array<float, 4>> out(voxels.size());
        gpu::compute_job job;
        job.spirv = words(brume_tex_fetch_3d_spv);
        job.buffers = {gpu::in(voxels), gpu::out(out)};
        job.images = {{2, grid_image(w, h, d, format, gpu::texel_filter::nearest,
                                     r8 ? std::span<const float>{} : std::span<const float>(f),
                                     r8 ? std::span<const std::uint8_t>(bytes)
                                        : std::span<const std::uint8_t>{})}};
        job.push(std::uint32_t(voxels.size()));
        job.groups = {std::uint32_t((voxels.size() + 63) / 64), 1, 1};
        vk.run(job);
        int bad = 0;
        for (std::size_t i = 0; i < voxels.size(); ++i) {
            const auto [x, y, z, unused] = voxels[i];
            (void)unused;
            const std::size_t k = (std::size_t(z) * h + std::size_t(y)) * w + std::size_t(x);
            const float want =
                format == gpu::texel_format::r16f ? gpu::from_half(gpu::to_half(f[k])) : f[k];
            bool ok = out[i][1] == 0.0f && out[i][2] == 0.0f && out[i][3] == 1.0f;
            ok = ok && (r8 ? is_unorm8(out[i][0], bytes[k]) : same_bits(out[i][0], want));
            if (!ok && bad++ < 4)
                FAIL_CHECK(gpu::to_string(format), " voxel (", x, ", ", y, ", ", z,
                           "): ", out[i][0], " ", out[i][1], " ", out[i][2], " ", out[i][3],
                           ", uploaded ", f[k], " / ", int(bytes[k]));
        }
        CHECK_MESSAGE(bad == 0, gpu::to_string(format));
    }
}

TEST_CASE("vulkan linear filtering of r8, r16f and r32f 3D images is trilinear within the bound") {
    const int bits = int(vulkan().device().sub_texel_precision_bits);
    REQUIRE(bits >= 4);  // the Vulkan minimum
    const test_grid g(9, 6, 5);
    const auto points = probe_points(200);
    for (auto format : {gpu::texel_format::r8, gpu::texel_format::r16f, gpu::texel_format::r32f}) {
        const bool r8 = format == gpu::texel_format::r8;
        const auto image = grid_image(
            g.w, g.h, g.d, format, gpu::texel_filter::linear,
            r8 ? std::span<const float>{} : std::span<const float>(g.floats),
            r8 ? std::span<const std::uint8_t>(g.bytes) : std::span<const std::uint8_t>{});
        if (format == gpu::texel_format::r32f) {
            // Optional in Vulkan: where the device lacks it, the job is refused by name.
            try {
                (void)vk_sample(image, points);
            } catch (const gpu::error& e) {
                MESSAGE(std::string(e.what()));
                CHECK(e.error_kind() == gpu::error::kind::unsupported);
                CHECK(std::string(e.what()).find("SAMPLED_IMAGE_FILTER_LINEAR_BIT") !=
                      std::string::npos);
                continue;
            }
        }
        const auto got = vk_sample(image, points);
        const std::vector<double>& held = r8                                  ? g.as_r8
                                          : format == gpu::texel_format::r16f ? g.as_r16f
                                                                              : g.as_r32f;
        const double q = r8                                  ? 1.0 / 255
                         : format == gpu::texel_format::r16f ? std::ldexp(1.0, -11)
                                                             : std::ldexp(1.0, -24);
        double worst = 0, worst_ratio = 0;
        int bad = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::array<double, 3> p{points[i][0], points[i][1], points[i][2]};
            const filtered want = trilinear(held, g.n(), p);
            const double err = std::abs(got[i] - want.value),
                         bound = filter_bound(want.range, q, bits);
            worst = std::max(worst, err);
            worst_ratio = std::max(worst_ratio, err / bound);
            if (err > bound && bad++ < 4)
                FAIL_CHECK(gpu::to_string(format), " at (", p[0], ", ", p[1], ", ", p[2],
                           "): ", got[i], " vs trilinear ", want.value, ", error ", err,
                           " > bound ", bound);
        }
        CHECK(bad == 0);
        // Nearest filtering would be off by far more than the bound at these points.
        CHECK(worst < 0.02);
        std::printf(
            "vulkan %s linear (subTexelPrecisionBits %d): worst |filtered - trilinear| "
            "%.3g (%.2f of the bound) over %zu points\n",
            gpu::to_string(format).c_str(), bits, worst, worst_ratio, points.size());
    }
}

TEST_CASE("vulkan clamp-to-edge holds outside [0, 1] on every axis of a 3D image") {
    const test_grid g(5, 4, 3);
    const float outside[] = {-0.7f, -0.01f, 1.01f, 1.9f};
    const auto inside = probe_points(6);
    std::vector<std::array<float, 4>> points;
    for (int axis = 0; axis < 3; ++axis)
        for (float o : outside)
            for (const auto& q : inside) {
                auto p = q;
                p[std::size_t(axis)] = o;
                points.push_back(p);
            }
    const int bits = int(vulkan().device().sub_texel_precision_bits);
    for (auto filter : {gpu::texel_filter::nearest, gpu::texel_filter::linear}) {
        const auto got = vk_sample(
            grid_image(g.w, g.h, g.d, gpu::texel_format::r8, filter, {}, g.bytes), points);
        int bad = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::array<double, 3> p{points[i][0], points[i][1], points[i][2]};
            bool ok;
            if (filter == gpu::texel_filter::nearest) {
                int t[3];
                for (int k = 0; k < 3; ++k) {
                    const int n = g.n()[std::size_t(k)];
                    t[k] = std::clamp(int(std::floor(p[std::size_t(k)] * n)), 0, n - 1);
                }
                ok = is_unorm8(got[i], g.bytes[(std::size_t(t[2]) * g.h + std::size_t(t[1])) * g.w +
                                               std::size_t(t[0])]);
            } else {
                const filtered f = trilinear(g.as_r8, g.n(), p);
                ok = std::abs(got[i] - f.value) <= filter_bound(f.range, 1.0 / 255, bits);
            }
            if (!ok && bad++ < 4)
                FAIL_CHECK(gpu::to_string(filter), " at (", p[0], ", ", p[1], ", ", p[2],
                           "): ", got[i]);
        }
        CHECK_MESSAGE(bad == 0, gpu::to_string(filter));
    }
    const auto a = vk_sample(
        grid_image(g.w, g.h, g.d, gpu::texel_format::r8, gpu::texel_filter::linear, {}, g.bytes),
        {{-0.5f, 0.4f, 0.6f, 0},
         {-3.0f, 0.4f, 0.6f, 0},
         {1.2f, 0.4f, 0.6f, 0},
         {7.0f, 0.4f, 0.6f, 0}});
    CHECK(a[0] == a[1]);
    CHECK(a[2] == a[3]);
    CHECK(a[0] != a[2]);
}

TEST_CASE("vulkan 1D and 2D rgba32f and rgb32f LUT fetches are exact") {
    gpu::vulkan_context& vk = vulkan();
    for (auto format : {gpu::texel_format::rgba32f, gpu::texel_format::rgb32f}) {
        const int c = gpu::channels(format);
        const int n1 = 33, w2 = 6, h2 = 5, n2 = w2 * h2;
        std::vector<float> lut1(std::size_t(n1 * c)), lut2(std::size_t(n2 * c));
        for (std::size_t k = 0; k < lut1.size(); ++k) lut1[k] = special(k + 3) * float(k % 5);
        for (std::size_t k = 0; k < lut2.size(); ++k) lut2[k] = special(k) + float(k);
        gpu::texture_image one;
        one.dimensions = 1;
        one.width = n1;
        one.format = format;
        one.filter = gpu::texel_filter::linear;  // texelFetch ignores it
        one.floats = lut1;
        gpu::texture_image two = one;
        two.dimensions = 2;
        two.width = w2;
        two.height = h2;
        two.filter = gpu::texel_filter::nearest;
        two.floats = lut2;
        std::vector<std::array<float, 4>> out(std::size_t(n1 + n2));
        gpu::compute_job job;
        job.spirv = words(brume_tex_luts_spv);
        job.buffers = {gpu::out(out)};
        job.images = {{3, two}, {1, one}};  // any order; binding 2 stays empty
        struct {
            int n1, w2, n2;
        } params{n1, w2, n2};
        job.push(params);
        job.groups = {std::uint32_t((out.size() + 31) / 32), 1, 1};
        try {
            vk.run(job);
        } catch (const gpu::error& e) {
            // Linear filtering of 32-bit floats is optional; the LUT then asks for nearest.
            REQUIRE(e.error_kind() == gpu::error::kind::unsupported);
            job.images[1].image.filter = gpu::texel_filter::nearest;
            vk.run(job);
        }
        int bad = 0;
        for (std::size_t i = 0; i < out.size(); ++i)
            for (int k = 0; k < 4; ++k) {
                const bool first = i < std::size_t(n1);
                const auto& lut = first ? lut1 : lut2;
                const std::size_t t = first ? i : i - std::size_t(n1);
                const float want = k < c ? lut[t * std::size_t(c) + std::size_t(k)] : 1.0f;
                if (!same_bits(out[i][std::size_t(k)], want) && bad++ < 4)
                    FAIL_CHECK(gpu::to_string(format), (first ? " lut1" : " lut2"), " texel ", t,
                               " channel ", k, ": ", out[i][std::size_t(k)], " != ", want);
            }
        CHECK_MESSAGE(bad == 0, gpu::to_string(format));
    }
}

TEST_CASE("vulkan refuses images that do not match the job or the shader") {
    gpu::vulkan_context& vk = vulkan();
    const test_grid g(4, 3, 2);
    std::vector<std::array<int, 4>> voxels = {{1, 2, 1, 0}};
    std::vector<std::array<float, 4>> out(1);
    auto job = [&] {
        gpu::compute_job j;
        j.spirv = words(brume_tex_fetch_3d_spv);
        j.buffers = {gpu::in(voxels), gpu::out(out)};
        j.images = {{2, grid_image(g.w, g.h, g.d, gpu::texel_format::r32f,
                                   gpu::texel_filter::nearest, g.floats)}};
        j.push(std::uint32_t(1));
        return j;
    };
    auto refused = [&](const gpu::compute_job& j, const char* needle) {
        try {
            vk.run(j);
            FAIL("accepted; expected an error containing ", needle);
        } catch (const gpu::error& e) {
            MESSAGE(std::string(e.what()));
            CHECK(e.error_kind() == gpu::error::kind::invalid_argument);
            CHECK(std::string(e.what()).find(needle) != std::string::npos);
        }
    };
    vk.run(job());
    CHECK(out[0][0] == g.floats[(1 * 3 + 2) * 4 + 1]);

    auto j = job();
    j.images[0].image.width = 5;
    refused(j, "image at binding 2 (r32f, 5x3x2) has 24 values in `floats`; it needs 30");
    j = job();
    j.images[0].image.format = gpu::texel_format(17);
    refused(j, "image at binding 2 has format texel_format(17); allowed are r8, r16f");
    j = job();
    j.images[0].image.filter = gpu::texel_filter(3);
    refused(j, "image at binding 2 has filter texel_filter(3); allowed are nearest, linear");
    j = job();
    j.images[0].binding = 1;
    refused(j,
            "image at binding 1 collides with buffers[1]: buffers take bindings 0..1, so "
            "images need bindings 2 or more");
    j = job();
    j.images.push_back(j.images[0]);
    refused(j, "images[0] and images[1] both use binding 2");
    // The shader declares a sampler the job lacks.
    j = job();
    j.images.clear();
    refused(j,
            "the shader uses set 0, binding 2 but the job has 2 buffer(s) (bindings 0..1) and "
            "no images; the shader declares a combined image sampler (sampler3D) there");
    // An image of the wrong dimensions for the sampler.
    j = job();
    j.images[0].image.dimensions = 2;
    j.images[0].image.depth = 1;
    j.images[0].image.floats = std::span(g.floats).first(12);
    refused(j,
            "set 0, binding 2 is a combined image sampler (sampler3D) in the shader; the job "
            "gives a 2D r32f image there, which needs a combined image sampler (sampler2D)");
    // An image where the shader has a storage buffer.
    j = job();
    j.buffers.pop_back();
    j.images[0].binding = 1;
    refused(j,
            "set 0, binding 1 is a storage buffer in the shader; the job gives a 3D r32f image "
            "there");
    // The context still works, and the pipeline of the first run is reused.
    out[0] = {};
    const auto stats = vk.run(job());
    CHECK(stats.pipeline_cached);
    CHECK(out[0][0] == g.floats[(1 * 3 + 2) * 4 + 1]);
}
