// Texture reads: codegen::sampler3d's fetch and sample trace to TexelFetch and TextureSample
// nodes, the interpreter evaluates them from host texels exactly as brume::dense_grid_view does,
// every shader entry declares the samplers it reaches (and only those) and records them in its
// interface, and the emitted text compiles for GLSL ES 3.00 and Vulkan (spirv-val clean).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include <brume/grid.hpp>

#include "brume/codegen/shader_tools.hpp"
#include "helpers.hpp"

using namespace codegen_test;
namespace st = brume::codegen::shader_tools;

namespace {

constexpr int nx = 5, ny = 3, nz = 4;

/// Texels that are not trilinear: (1 + i² + 2j + 3k²)/16 plus a non-dyadic offset.
std::vector<float> grid_values() {
    std::vector<float> v;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                v.push_back(float(1 + i * i + 2 * j + 3 * k * k) / 16.0f + 0.1f * float(i % 2));
    return v;
}

const glm::vec3 box_lo(-1.0f, -0.5f, 0.25f), box_hi(1.5f, 2.0f, 1.0f);

/// An entry p -> (exact trilinear from texelFetch, hardware-filtered sample) of one sampler.
Function& grid_entry(Module& m, const std::string& sampler_name = "brume_density") {
    Entry e(m, "grid_reads");
    const Vec3 p = e.input<Vec3>("p");
    const sampler3d tex(sampler_name);
    const Vec3 lo = traced_constant(box_lo), hi = traced_constant(box_hi);
    e.output("exact", brume::sample_grid_exact<Float>(tex, p, lo, hi, Int(nx), Int(ny), Int(nz)));
    e.output("filtered", brume::sample_grid_filtered<Float>(tex, p, lo, hi));
    return e.finish();
}

/// A pixel entry reading the grid along z at the pixel's (x, y).
Function& pixel_entry(Module& m) {
    Entry e(m, "grid_pixel");
    const Int x = e.input<Int>("x"), y = e.input<Int>("y");
    const Int w = e.input<Int>("width"), h = e.input<Int>("height");
    const sampler3d tex("brume_density");
    const Vec3 p((Float(x) + Float(0.5)) / Float(w), (Float(y) + Float(0.5)) / Float(h),
                 Float(0.5));
    const Vec3 lo(Float(0), Float(0), Float(0)), hi(Float(1), Float(1), Float(1));
    e.output("exact", brume::sample_grid_exact<Float>(tex, p, lo, hi, Int(nx), Int(ny), Int(nz)));
    e.output("filtered", brume::sample_grid_filtered<Float>(tex, p, lo, hi));
    return e.finish();
}

std::vector<glm::vec3> sample_points() {
    std::vector<glm::vec3> pts;
    std::uint32_t state = 2024;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1 << 24);
    };
    for (int n = 0; n < 500; ++n)
        pts.emplace_back(-1.5f + 3.5f * next(), -1.0f + 3.5f * next(), 0.0f + 1.25f * next());
    // Voxel centres (exact texels) and the box's corners (clamp to edge).
    for (int i = 0; i < nx; ++i)
        pts.emplace_back(box_lo.x + (float(i) + 0.5f) * (box_hi.x - box_lo.x) / float(nx), 0.75f,
                         0.625f);
    pts.push_back(box_lo);
    pts.push_back(box_hi);
    return pts;
}

}  // namespace

TEST_CASE("a traced grid_trilinear over texelFetch equals the native sampler bit for bit") {
    Module m;
    Function& entry = grid_entry(m);
    const std::vector<float> texels = grid_values();
    Interpreter interp(m);
    interp.textures["brume_density"] = {nx, ny, nz, texels, 0};
    const brume::dense_grid_view<float> view{texels.data(), nx, ny, nz};
    std::size_t differ = 0;
    for (const glm::vec3& p : sample_points()) {
        const std::vector<float> got = interp.run_floats(entry, {p.x, p.y, p.z});
        REQUIRE(got.size() == 2);
        const float exact = brume::sample_grid_exact<float>(view, p, box_lo, box_hi, nx, ny, nz);
        const float filtered = brume::sample_grid_filtered<float>(view, p, box_lo, box_hi);
        INFO("p = ", p.x, " ", p.y, " ", p.z);
        CHECK(same_float(got[0], exact));
        CHECK(same_float(got[1], filtered));
        differ += got[0] != 0.0f;  // the grid is positive: every value is read, not a default
    }
    CHECK(differ == sample_points().size());
    // With a GPU's 8 sub-texel bits, the interpreter's filtered read is the emulation's.
    interp.textures["brume_density"].subtexel_bits = 8;
    brume::dense_grid_view<float> hw = view;
    hw.subtexel_bits = 8;
    std::size_t moved = 0;
    for (const glm::vec3& p : sample_points()) {
        const std::vector<float> got = interp.run_floats(entry, {p.x, p.y, p.z});
        CHECK(same_float(got[1], brume::sample_grid_filtered<float>(hw, p, box_lo, box_hi)));
        moved += got[1] != got[0];
    }
    CHECK(moved > 0);
}

TEST_CASE(
    "texture reads are pure: hash-consed, and hoisted out of a loop that does not vary them") {
    Module m;
    Entry e(m, "hoist");
    const Int i = e.input<Int>("i");
    const sampler3d tex("grid");
    auto r = brume::bounded_loop<Float>(
        Int(8), std::tuple<Float>(Float(0)), [&](Int, std::tuple<Float>& s) {
            std::get<0>(s) = std::get<0>(s) + tex.fetch(i, i, i) + tex.fetch(i, i, i);
            return Bool(true);
        });
    e.output("sum", std::get<0>(r));
    Function& f = e.finish();
    CHECK(count_live(f, Op::TexelFetch) == 1);
    for (const Node& n : f.nodes)
        if (n.op == Op::TexelFetch) CHECK(n.region == 0);
}

TEST_CASE("shaders reading a 3D sampler compile for GLSL ES 3.00 and Vulkan and pass spirv-val") {
    Module m;
    Function& entry = grid_entry(m);
    Function& pixel = pixel_entry(m);
    auto vulkan = [](const EmittedShader& sh) {
        INFO(sh.glsl);
        const st::Check c = st::check_vulkan_glsl(sh.glsl, st::Stage::Compute);
        CHECK_MESSAGE(c.ok, c.log);
        std::vector<std::uint32_t> words;
        std::string log;
        REQUIRE_MESSAGE(st::compile_spirv(sh.glsl, st::Stage::Compute, "main", words, log), log);
        const st::Check v = st::validate_spirv(words);
        CHECK_MESSAGE(v.ok, v.log);
    };
    auto es = [](const EmittedShader& sh) {
        INFO(sh.glsl);
        CHECK(sh.glsl.find("uniform highp sampler3D brume_density;\n") != std::string::npos);
        const st::Check c = st::check_glsl_es(sh.glsl, st::Stage::Fragment);
        CHECK_MESSAGE(c.ok, c.log);
    };
    const EmittedShader compute = emit_compute_shader(m, entry);
    CHECK(compute.glsl.find("layout(set = 0, binding = 3) uniform sampler3D brume_density;\n") !=
          std::string::npos);
    CHECK(compute.glsl.find("texelFetch(brume_density, ivec3(") != std::string::npos);
    CHECK(compute.glsl.find("textureLod(brume_density, vec3(") != std::string::npos);
    vulkan(compute);
    const EmittedShader pixel_compute = emit_pixel_compute_shader(m, pixel);
    CHECK(pixel_compute.glsl.find(
              "layout(set = 0, binding = 2) uniform sampler3D brume_density;\n") !=
          std::string::npos);
    // A sampler binding that a buffer has is refused.
    PixelComputeLayout taken;
    taken.first_sampler_binding = taken.output_binding;
    CHECK_THROWS_WITH_AS(emit_pixel_compute_shader(m, pixel, taken),
                         doctest::Contains("raise first_sampler_binding"), Error);
    vulkan(pixel_compute);
    es(emit_es_fragment_shader(m, entry));
    es(emit_pixel_es_fragment_shader(m, pixel));
}

TEST_CASE("each shader entry's interface records the samplers it declares") {
    Module m;
    Entry e(m, "two");
    const Vec3 p = e.input<Vec3>("p");
    const sampler3d density("density_tex");
    const sampler2d lut("colour_lut", 4);
    e.output("d", density.fetch(Int(1), Int(2), Int(3)));
    e.output("c", lut.sample(Vec2(p.x, p.y), 2));
    e.output("s", density.sample(p));
    Function& f = e.finish();

    const EmittedShader c = emit_compute_shader(m, f);
    REQUIRE(c.interface.samplers.size() == 2);
    const auto& s0 = c.interface.samplers[0];
    const auto& s1 = c.interface.samplers[1];
    CHECK(s0.name == "density_tex");
    CHECK(s0.dimension == 3);
    CHECK(s0.components == 1);
    CHECK(s0.binding == 3);
    CHECK(s0.filtered);  // sampled as well as fetched
    CHECK(s1.name == "colour_lut");
    CHECK(s1.dimension == 2);
    CHECK(s1.components == 4);
    CHECK(s1.binding == 4);
    CHECK(s1.filtered);
    CHECK(c.glsl.find("layout(set = 0, binding = 4) uniform sampler2D colour_lut;\n") !=
          std::string::npos);
    CHECK(c.glsl.find("textureLod(colour_lut, vec2(p.x, p.y), 0.0).z") != std::string::npos);
    const st::Check v = st::check_vulkan_glsl(c.glsl, st::Stage::Compute);
    CHECK_MESSAGE(v.ok, v.log);

    // GLSL ES: texture units after the input textures (p fills brume_in0).
    const EmittedShader fs = emit_es_fragment_shader(m, f);
    REQUIRE(fs.interface.samplers.size() == 2);
    CHECK(fs.interface.samplers[0].binding == 1);
    CHECK(fs.interface.samplers[1].binding == 2);
    CHECK(fs.glsl.find("uniform highp sampler2D colour_lut;\n") != std::string::npos);
    const st::Check es = st::check_glsl_es(fs.glsl, st::Stage::Fragment);
    CHECK_MESSAGE(es.ok, es.log);

    // A texelFetch-only sampler is not filtered.
    Module m2;
    Function& g = [&]() -> Function& {
        Entry e2(m2, "fetch_only");
        const Int i = e2.input<Int>("i");
        e2.output("v", sampler3d("voxels").fetch(i, i, i));
        return e2.finish();
    }();
    const EmittedShader c2 = emit_compute_shader(m2, g);
    REQUIRE(c2.interface.samplers.size() == 1);
    CHECK_FALSE(c2.interface.samplers[0].filtered);
    // Binding after a moved uniform block, and a binding among the buffers' is refused.
    ComputeLayout layout;
    layout.first_sampler_binding = 7;
    CHECK(emit_compute_shader(m2, g, layout).interface.samplers[0].binding == 7);
    layout.first_sampler_binding = 1;
    CHECK_THROWS_AS(emit_compute_shader(m2, g, layout), Error);
}

TEST_CASE("a sampler that no live code reads is not declared") {
    Module m;
    Entry e(m, "unused");
    const Float x = e.input<Float>("x");
    const sampler3d tex("never_read");
    const Float dead = tex.fetch(Int(0), Int(0), Int(0)) + tex.sample(Vec3(x, x, x));
    (void)dead;
    e.output("y", x * Float(2));
    Function& f = e.finish();
    CHECK(count_live(f, Op::TexelFetch) == 0);
    CHECK(count_live(f, Op::TextureSample) == 0);
    for (const EmittedShader& sh : {emit_compute_shader(m, f), emit_es_fragment_shader(m, f)}) {
        CHECK(sh.interface.samplers.empty());
        CHECK(sh.glsl.find("never_read") == std::string::npos);
        CHECK(sh.glsl.find("sampler3D") == std::string::npos);
    }
    // And a sampler never read at all is not even in the module.
    Module m2;
    Entry e2(m2, "none");
    const sampler3d unused("not_in_module");
    e2.output("y", e2.input<Float>("x"));
    e2.finish();
    CHECK(m2.samplers.empty());
}

TEST_CASE("invalid sampler declarations are refused with the reason") {
    for (const char* bad : {"", "1grid", "gl_density", "a__b", "float", "sampler3D", "texelFetch",
                            "my-grid", "grid tex"}) {
        INFO("name '", bad, "'");
        CHECK_THROWS_WITH_AS(sampler3d{bad}, doctest::Contains("not a valid GLSL identifier"),
                             Error);
    }
    CHECK_THROWS_WITH_AS(sampler3d("grid", 5), doctest::Contains("allowed: 1 to 4"), Error);
    Module m;
    CHECK_THROWS_WITH_AS(m.sampler("grid", 4, 1), doctest::Contains("allowed: 2 (sampler2D) or 3"),
                         Error);
    CHECK_THROWS_WITH_AS(m.sampler("bad name", 3, 1),
                         doctest::Contains("not a valid GLSL identifier"), Error);
    m.sampler("grid", 3, 1);
    CHECK_THROWS_WITH_AS(m.sampler("grid", 2, 1), doctest::Contains("declared twice"), Error);
    CHECK(m.sampler("grid", 3, 1) == 0);

    Entry e(m, "channels");
    const Int i = e.input<Int>("i");
    CHECK_THROWS_WITH_AS(sampler3d("grid").fetch(i, i, i, 1), doctest::Contains("channel 1"),
                         Error);
    e.output("v", sampler3d("grid").fetch(i, i, i));
    e.finish();
}

TEST_CASE("a sampler may not share a name with another global of the shader") {
    Module m;
    Entry e(m, "clash");
    const Float x = e.input<Float>("x");
    const Float u = uniform<Float>("brume_density");
    e.output("v", sampler3d("brume_density").sample(Vec3(x, x, x)) * u);
    Function& f = e.finish();
    CHECK_THROWS_WITH_AS(emit_compute_shader(m, f), doctest::Contains("a uniform"), Error);
    Module m2;
    Entry e2(m2, "clash2");
    const Float y = e2.input<Float>("y");
    e2.output("v", sampler3d("brume_pixel").sample(Vec3(y, y, y)));
    Function& g = e2.finish();
    CHECK_THROWS_WITH_AS(emit_es_fragment_shader(m2, g),
                         doctest::Contains("the shader entry declares"), Error);
}

TEST_CASE("a kernel parameter named like a sampler is renamed, not allowed to hide it") {
    Module m;
    Entry e(m, "shadow");
    const Vec3 p = e.input<Vec3>("p");
    const sampler3d tex("grid");
    const Float r = function(
        "read_grid", {"grid"}, [&](Vec3 grid) { return tex.sample(grid); }, p);
    e.output("v", r);
    Function& f = e.finish();
    const EmittedShader sh = emit_compute_shader(m, f);
    INFO(sh.glsl);
    CHECK(sh.glsl.find("float brume_read_grid(vec3 grid_)") != std::string::npos);
    CHECK(sh.glsl.find("textureLod(grid, grid_, 0.0).x") != std::string::npos);
    const st::Check v = st::check_vulkan_glsl(sh.glsl, st::Stage::Compute);
    CHECK_MESSAGE(v.ok, v.log);
}

TEST_CASE("the interpreter refuses texture reads it has no texels for, or outside the texture") {
    Module m;
    Entry e(m, "reads");
    const Int i = e.input<Int>("i");
    e.output("v", sampler3d("vox").fetch(i, Int(0), Int(0)));
    Function& f = e.finish();
    Interpreter interp(m);
    CHECK_THROWS_WITH_AS(interp.run(f, {0u}),
                         doctest::Contains("no texture data for sampler 'vox'"), Error);
    interp.textures["vox"] = {2, 1, 1, {0.25f, 0.5f}, 0};
    CHECK(interp.run(f, {1u}) == std::vector<std::uint32_t>{float_bits(0.5f)});
    CHECK_THROWS_WITH_AS(interp.run(f, {2u}), doctest::Contains("out of range"), Error);
    interp.textures["vox"] = {2, 2, 1, {0.25f, 0.5f}, 0};
    CHECK_THROWS_WITH_AS(interp.run(f, {0u}), doctest::Contains("does not hold"), Error);
}

TEST_CASE("the interpreter reads the channel asked for of an interleaved multi-channel texture") {
    Module m;
    Entry e(m, "rgba");
    const Int i = e.input<Int>("i");
    const Vec2 s = e.input<Vec2>("s");
    const sampler2d lut("lut", 4);
    e.output("fetched", lut.fetch(i, Int(1), 2));
    e.output("sampled", lut.sample(s, 3));
    Function& f = e.finish();
    // 3 x 2 texels of 4 channels: channel c of texel (x, y) = 10·c + x + 3·y.
    std::vector<float> texels;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            for (int c = 0; c < 4; ++c) texels.push_back(float(10 * c + x + 3 * y));
    Interpreter interp(m);
    interp.textures["lut"] = {3, 2, 1, texels, 0};
    auto run = [&](int x, float u, float v) {
        return interp.run(f, {std::uint32_t(x), float_bits(u), float_bits(v)});
    };
    CHECK(bits_float(run(2, 0.5f, 0.25f)[0]) == 20.0f + 2.0f + 3.0f);
    // Channel 3 at the centre of texel (1, 0) and half way between rows 0 and 1 at x = 2.
    CHECK(bits_float(run(0, 0.5f, 0.25f)[1]) == 30.0f + 1.0f);
    CHECK(bits_float(run(0, 5.0f / 6.0f, 0.5f)[1]) == 30.0f + 2.0f + 1.5f);
}
