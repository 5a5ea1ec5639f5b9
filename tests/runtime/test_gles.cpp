// EGL + OpenGL ES 3 through brume::gpu::gles_context. The fragment shaders here are plumbing
// (coordinates, texel copies, one IEEE operation per channel), so the expected values are exact.
#include <doctest/doctest.h>

#include "gpu_test.hpp"
#include "spin_frag.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace gpu = brume::gpu;
using gpu::test::gles;
using gpu::test::or_skip;

namespace {

bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// Texel values that are easy to get wrong: signed zero, extremes, non-dyadic fractions.
float special(std::size_t i) {
    static const float v[] = {-0.0f,
                              1.0f / 3.0f,
                              3.4028235e38f,
                              -3.4028235e38f,
                              1.17549435e-38f,  // smallest normal
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              16777217.0f,  // rounds to 2^24
                              0.1f,
                              -2.5e-20f,
                              3.14159265f};
    return v[i % (sizeof v / sizeof v[0])];
}

const char* copy_shader = R"(#version 300 es
precision highp float;
precision highp int;
uniform highp sampler2D u_texels;
layout(location = 0) out vec4 colour;
void main() {
    colour = texelFetch(u_texels, ivec2(gl_FragCoord.xy), 0);
}
)";

}  // namespace

TEST_CASE("gles context reports its renderer and version") {
    gpu::gles_context& gl = gles();
    const auto& i = gl.info();
    CHECK_FALSE(i.renderer.empty());
    CHECK(i.version.rfind("OpenGL ES 3", 0) == 0);
    CHECK_FALSE(i.platform.empty());
    CHECK(i.color_buffer_float);
}

TEST_CASE("gles fragment shader writes known floats per pixel") {
    gpu::gles_context& gl = gles();
    const int w = 37, h = 23;  // odd sizes: no accidental symmetry between x and y
    std::vector<float> a(std::size_t(w) * h * 4), b(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        a[k] = float(k) * 0.125f - 100.0f;
        b[k] = float(k % 97) / 7.0f;
    }
    gpu::fragment_job job;
    job.source = R"(#version 300 es
precision highp float;
precision highp int;
uniform highp sampler2D u_a;
uniform highp sampler2D u_b;
uniform float u_scale;
uniform vec3 u_bias;
layout(location = 0) out vec4 colour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_a, p, 0);
    vec4 b = texelFetch(u_b, p, 0);
    colour = vec4(gl_FragCoord.x, gl_FragCoord.y, a.y * u_scale, b.w + u_bias.z);
}
)";
    job.width = w;
    job.height = h;
    job.textures = {{"u_a", w, h, a}, {"u_b", w, h, b}};
    const float scale = 1.0f / 3.0f;
    const std::array<float, 3> bias{0.0f, 0.0f, 0.7f};
    job.uniforms = {{"u_scale", scale}, {"u_bias", bias}};
    const auto rgba = gl.run(job);
    REQUIRE(rgba.size() == std::size_t(w) * h * 4);
    int bad = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = (std::size_t(y) * w + std::size_t(x)) * 4;
            const float want[4] = {float(x) + 0.5f, float(y) + 0.5f, a[p + 1] * scale,
                                   b[p + 3] + bias[2]};
            for (int c = 0; c < 4; ++c)
                if (!same_bits(rgba[p + std::size_t(c)], want[c]) && bad++ < 5)
                    FAIL_CHECK("pixel (", x, ", ", y, ") channel ", c, ": ",
                               rgba[p + std::size_t(c)], " != ", want[c]);
        }
    CHECK(bad == 0);
}

TEST_CASE("gles texelFetch of an uploaded float texture reads back bit for bit") {
    gpu::gles_context& gl = gles();
    const int w = 16, h = 9;
    std::vector<float> t(std::size_t(w) * h * 4);
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = special(k) * (k % 2 ? 1.0f : -1.0f);
    gpu::fragment_job job;
    job.source = copy_shader;
    job.width = w;
    job.height = h;
    job.textures = {{"u_texels", w, h, t}};
    const auto rgba = gl.run(job);
    REQUIRE(rgba.size() == t.size());
    bool ok = true;
    for (std::size_t k = 0; k < t.size(); ++k) ok = ok && same_bits(rgba[k], t[k]);
    CHECK(ok);
    CHECK(std::signbit(rgba[0]) == std::signbit(t[0]));
}

TEST_CASE("gles integer and vector uniforms arrive unchanged") {
    gpu::gles_context& gl = gles();
    gpu::fragment_job job;
    job.source = R"(#version 300 es
precision highp float;
precision highp int;
uniform int u_i;
uniform uint u_u;
uniform ivec2 u_iv;
uniform vec4 u_v;
uniform bool u_flag;
uniform float u_list[3];
layout(location = 0) out vec4 colour;
void main() {
    int x = int(gl_FragCoord.x);
    colour = x == 0 ? vec4(float(u_i), float(u_u), float(u_iv.x), float(u_iv.y))
           : x == 1 ? u_v
           : vec4(u_flag ? 1.0 : 0.0, u_list[0], u_list[1], u_list[2]);
}
)";
    job.width = 3;
    job.height = 1;
    job.uniforms = {{"u_i", -7},
                    {"u_u", 4000000000u},
                    {"u_iv", std::array{123, -456}},
                    {"u_v", std::array{0.1f, -0.0f, 1e30f, 2.5f}},
                    {"u_flag", true},
                    {"u_list[0]", 1.5f},
                    {"u_list[1]", 2.5f},
                    {"u_list[2]", 3.5f}};
    const auto rgba = gl.run(job);
    const float want[12] = {-7.0f, 4000000000.0f, 123.0f, -456.0f, 0.1f, -0.0f,
                            1e30f, 2.5f,          1.0f,   1.5f,    2.5f, 3.5f};
    for (int k = 0; k < 12; ++k) CHECK_MESSAGE(same_bits(rgba[std::size_t(k)], want[k]), "k = ", k);
}

TEST_CASE("gles compile error reports the info log and the offending line") {
    gpu::gles_context& gl = gles();
    gpu::fragment_job job;
    job.source =
        "#version 300 es\n"
        "precision highp float;\n"
        "layout(location = 0) out vec4 colour;\n"
        "void main() {\n"
        "    colour = vec4(undefined_name, 0.0, 0.0, 1.0);\n"
        "}\n";
    job.width = job.height = 1;
    try {
        gl.run(job);
        FAIL("the shader compiled");
    } catch (const gpu::shader_error& e) {
        MESSAGE(std::string(e.what()));
        CHECK(e.error_kind() == gpu::error::kind::invalid_shader);
        CHECK(e.step() == "compile fragment shader");
        CHECK(e.log().find("undefined_name") != std::string::npos);
        REQUIRE(e.lines().size() == 1);
        CHECK(e.lines()[0] == 5);
        CHECK(std::string(e.what()).find("5 |     colour = vec4(undefined_name") !=
              std::string::npos);
    }
    // The context is still usable.
    std::vector<float> t(4, 42.0f);
    gpu::fragment_job ok;
    ok.source = copy_shader;
    ok.width = ok.height = 1;
    ok.textures = {{"u_texels", 1, 1, t}};
    CHECK(gl.run(ok)[3] == 42.0f);
}

TEST_CASE("gles link error reports the info log") {
    gpu::gles_context& gl = gles();
    gpu::fragment_job job;
    job.source = R"(#version 300 es
precision highp float;
in vec2 v_not_written_by_the_vertex_shader;
layout(location = 0) out vec4 colour;
void main() { colour = vec4(v_not_written_by_the_vertex_shader, 0.0, 1.0); }
)";
    job.width = job.height = 2;
    try {
        gl.run(job);
        FAIL("the program linked");
    } catch (const gpu::shader_error& e) {
        MESSAGE(std::string(e.what()));
        CHECK(e.step() == "link program");
        CHECK_FALSE(e.log().empty());
    }
}

TEST_CASE("gles refuses inputs that do not match the shader") {
    gpu::gles_context& gl = gles();
    std::vector<float> t(4 * 4 * 4, 1.0f);
    auto job = [&] {
        gpu::fragment_job j;
        j.source = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_texels;
uniform float u_gain;
layout(location = 0) out vec4 colour;
void main() { colour = u_gain * texelFetch(u_texels, ivec2(gl_FragCoord.xy), 0); }
)";
        j.width = j.height = 4;
        j.textures = {{"u_texels", 4, 4, t}};
        j.uniforms = {{"u_gain", 2.0f}};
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
    CHECK(gl.run(job())[0] == 2.0f);

    auto j = job();
    j.uniforms[0].name = "u_gian";
    refused(j, "no active uniform named \"u_gian\"");
    j.strict = false;  // ...then u_gain stays 0 and the typo is ignored
    CHECK(gl.run(j)[0] == 0.0f);

    j = job();
    j.uniforms[0].value = 2;
    refused(j, "\"u_gain\" is float in the shader but the value is int");

    j = job();
    j.uniforms.clear();
    refused(j, "no value or texture for the active uniform(s) u_gain");

    j = job();
    j.textures[0].sampler = "u_texel";
    refused(j, "no active sampler named \"u_texel\"");

    j = job();
    j.textures[0].width = 3;
    refused(j, "texture \"u_texels\" has 64 floats; 3x4 RGBA needs 48");

    j = job();
    j.width = 0;
    refused(j, "each side must be in 1..");
}

TEST_CASE("gles context reuses one context for many sizes and shaders") {
    gpu::gles_context& gl = gles();
    for (int n : {1, 2, 64, 3, 300, 1}) {
        std::vector<float> t(std::size_t(n) * 2 * 4);
        for (std::size_t k = 0; k < t.size(); ++k) t[k] = float(k);
        gpu::fragment_job job;
        job.source = copy_shader;
        job.width = n;
        job.height = 2;
        job.textures = {{"u_texels", n, 2, t}};
        CHECK(gl.run(job) == t);
    }
}

TEST_CASE("an explicitly requested EGL platform that is not valid is an error not a skip") {
    (void)gles();  // skips here when there is no EGL at all
    try {
        gpu::gles_context c({.platform = "wayland-please"});
        FAIL("accepted platform \"wayland-please\"");
    } catch (const gpu::error& e) {
        MESSAGE(std::string(e.what()));
        CHECK(e.error_kind() == gpu::error::kind::invalid_argument);
        CHECK(std::string(e.what()).find("is not one of surfaceless, device, default, auto") !=
              std::string::npos);
    }
    // Each named platform either works or is not_found, never unavailable.
    for (const char* p : {"surfaceless", "device", "default"}) {
        try {
            gpu::gles_context c({.platform = p});
            std::printf("platform %s: %s | %s | device \"%s\"\n", p, c.info().renderer.c_str(),
                        c.info().version.c_str(), c.info().egl_device.c_str());
            CHECK(c.info().platform == p);
        } catch (const gpu::error& e) {
            std::printf("platform %s: %s\n", p, e.what());
            CHECK(e.error_kind() != gpu::error::kind::unavailable);
        }
    }
}

TEST_CASE("gles draws several render targets at once, each read back in turn") {
    gpu::gles_context& gl = gles();
    const int w = 5, h = 3;
    gpu::fragment_job job;
    job.source = R"(#version 300 es
precision highp float;
layout(location = 0) out vec4 first;
layout(location = 1) out vec4 second;
layout(location = 2) out vec4 third;
void main() {
    vec2 p = floor(gl_FragCoord.xy);
    first = vec4(p, 0.0, 1.0);
    second = vec4(p.x + 10.0 * p.y, -1.0, 2.0, 3.0);
    third = vec4(0.5);
}
)";
    job.width = w;
    job.height = h;
    job.targets = 3;
    const std::vector<float> out = gl.run(job);
    REQUIRE(out.size() == std::size_t(3 * w * h * 4));
    const std::size_t block = std::size_t(w) * h * 4;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = (std::size_t(y) * w + std::size_t(x)) * 4;
            CHECK(out[p] == float(x));
            CHECK(out[p + 1] == float(y));
            CHECK(out[block + p] == float(x + 10 * y));
            CHECK(out[block + p + 3] == 3.0f);
            CHECK(out[2 * block + p + 2] == 0.5f);
        }
    // One target again on the same context: the extra attachments are gone.
    job.source = copy_shader;
    job.targets = 1;
    std::vector<float> texels(std::size_t(w) * h * 4, 7.0f);
    job.textures = {{"u_texels", w, h, texels}};
    CHECK(gl.run(job) == texels);
    // Target counts outside 1..max are refused with the range.
    job.targets = 0;
    CHECK_THROWS_WITH_AS(gl.run(job), doctest::Contains("render targets"), gpu::error);
    job.targets = 1000;
    CHECK_THROWS_WITH_AS(gl.run(job), doctest::Contains("draws 1.."), gpu::error);
}

namespace {

const char* const spin_shader = gpu::test::spin_fragment_shader;

// Fastest (timer query or NaN, wall time to glFinish) of 5 draws of spin_shader over 64x64
// pixels, after one warm-up draw: other work on the machine only adds time (see the Vulkan
// runtime test, whose median of 3 short runs once inverted its ratio under load).
std::pair<double, double> spin_seconds(gpu::gles_context& gl, unsigned rounds) {
    gpu::fragment_job job;
    job.source = spin_shader;
    job.width = job.height = 64;
    job.uniforms = {{"u_rounds", rounds}};
    std::vector<float> out(64 * 64 * 4);
    gl.run(job, out);
    std::vector<double> query, wall;
    for (int k = 0; k < 5; ++k) {
        const gpu::fragment_stats s = gl.run(job, out);
        query.push_back(s.gpu_s);
        wall.push_back(s.finish_s);
    }
    // NaN (no timer query) stays NaN: min_element of all-NaN returns the first.
    return {*std::min_element(query.begin(), query.end()),
            *std::min_element(wall.begin(), wall.end())};
}

}  // namespace

// Whether the clocks follow the work (eight times the rounds, about eight times the time)
// depends on what else the machine runs: brume-bench-gpu-clocks prints that ratio.
TEST_CASE("gles times its draws: a timer query where the context has one, else glFinish") {
    gpu::gles_context& gl = gles();
    std::printf("  EXT_disjoint_timer_query: %s\n", gl.info().timer_query ? "yes" : "no");
    const auto [one_query, one] = spin_seconds(gl, 2000);
    const auto [eight_query, eight] = spin_seconds(gl, 16000);
    std::printf("  draw to glFinish %.3g / %.3g ms (x8 work); timer query %.3g / %.3g ms\n",
                one * 1e3, eight * 1e3, one_query * 1e3, eight_query * 1e3);
    CHECK(one > 0);
    CHECK(eight > 0);
    if (gl.info().timer_query) {
        CHECK(one_query > 0);
        CHECK(eight_query > 0);
        // A draw's query lies within the wall time around it (a lost begin once read as the
        // machine's uptime; gpu::judge_device_time).
        CHECK(one_query <= one * 1.01 + 1e-4);
        CHECK(eight_query <= eight * 1.01 + 1e-4);
    } else {
        CHECK(std::isnan(one_query));
    }
    gpu::gles_options o;
    o.timer_queries = false;
    gpu::gles_context plain(o);
    CHECK_FALSE(plain.info().timer_query);
    CHECK(std::isnan(spin_seconds(plain, 10).first));
}

TEST_CASE("gles: the first draw of a new context and of a new size has a plausible timer query") {
    // llvmpipe lost the query's begin when the draw bound the framebuffer after glBeginQuery,
    // and answered the end timestamp itself: the machine's uptime (477 800 ms for a 20 ms draw
    // on a machine up 478 s). The runtime binds it first; a fresh context's first draw and the
    // first draw at another size are the draws that hit it.
    gpu::gles_context fresh;
    for (int size : {64, 96, 40}) {
        CAPTURE(size);
        gpu::fragment_job job;
        job.source = spin_shader;
        job.width = job.height = size;
        job.uniforms = {{"u_rounds", 2000u}};
        std::vector<float> out(std::size_t(size) * size * 4);
        const gpu::fragment_stats s = fresh.run(job, out);
        std::printf("  %dx%d first draw: timer query %.4g ms, draw to glFinish %.4g ms (%s)\n",
                    size, size, s.gpu_query_s * 1e3, s.finish_s * 1e3,
                    gpu::timing_method(s.gpu_verdict, gpu::device_clock::gles_timer_query));
        if (!fresh.info().timer_query) {
            CHECK(s.gpu_verdict == gpu::device_time_verdict::absent);
            CHECK(std::isnan(s.gpu_s));
            continue;
        }
        CHECK(s.gpu_query_s <= s.finish_s);  // the driver's own answer, before any check
        CHECK(s.gpu_verdict == gpu::device_time_verdict::plausible);
        CHECK(s.gpu_s == s.gpu_query_s);
    }
}
