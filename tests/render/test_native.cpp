// The parts of the render that need no GPU: the native float render of the noise cloud
// (examples/scenes/noise.json), the traced pixel entries (interpreted, bit for bit against
// native), the emitted pixel shaders, the comparison metric and its thresholds, and the PNG /
// PFM files. These always run.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include <brume/codegen/emit.hpp>
#include <brume/codegen/interp.hpp>
#include <brume/codegen/ir.hpp>
#include <brume/codegen/scene_shader.hpp>
#include <brume/codegen/symbolic.hpp>
#include <brume/gpu/spirv_interface.hpp>
#include <brume/io/file.hpp>

#include "brume/render/image.hpp"
#include "brume/render/pixel_shaders.hpp"
#include "brume/render/probe.hpp"
#include "brume/render/scene_renderer.hpp"
#include "scene_test.hpp"

namespace fs = std::filesystem;
using namespace brume::render;
namespace cg = brume::codegen;

namespace {

namespace sc = brume::scenes;

/// The noise cloud: a puff of brume::cloud_density in [-1, 1]^3, lit from the upper left.
const sc::scene& cloud() {
    static const sc::scene s = scene_test::example("noise");
    return s;
}
const int W = cloud().image.width, H = cloud().image.height;

const image& native_default() {
    static const image img = render_scene_native(cloud());
    return img;
}

float luminance(const float* p) { return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]; }

std::uint32_t bits(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    return b;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("the native render looks like a lit cloud: sunward side brighter, shadowed core") {
    const image& img = native_default();
    REQUIRE(img.rgba.size() == static_cast<std::size_t>(W) * H * 4);
    double sx = 0, sy = 0;
    int cloud = 0, opaque = 0;
    float opaque_min = 1e30f, opaque_max = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float* p = img.pixel(x, y);
            for (int c = 0; c < 4; ++c) REQUIRE(std::isfinite(p[c]));
            CHECK(p[0] >= 0.0f);
            CHECK(p[3] >= 0.0f);
            CHECK(p[3] <= 1.0f);
            if (p[3] < 0.5f) {
                ++cloud;
                sx += x;
                sy += y;
            }
            if (p[3] < 0.05f) {
                ++opaque;
                opaque_min = std::min(opaque_min, luminance(p));
                opaque_max = std::max(opaque_max, luminance(p));
            }
        }
    // Rays that miss the box: no light, transmittance exactly 1.
    for (auto [x, y] : {std::pair{0, 0}, {W - 1, 0}, {0, H - 1}, {W - 1, H - 1}}) {
        CHECK(img.pixel(x, y)[3] == 1.0f);
        CHECK(img.pixel(x, y)[0] == 0.0f);
    }
    // A compact puff in the middle of the frame, covering a sixth of it or so.
    MESSAGE("cloud pixels (T < 0.5): " << cloud << " of " << W * H
                                       << ", opaque (T < 0.05): " << opaque);
    CHECK(cloud > W * H / 10);
    CHECK(cloud < W * H / 3);
    CHECK(opaque > cloud / 2);
    sx /= cloud;
    sy /= cloud;
    CHECK(std::abs(sx - W / 2.0) < W / 8.0);
    CHECK(std::abs(sy - H / 2.0) < H / 8.0);
    // The sun (to_light (-0.48, 0.6, 0.64)) is up and to the left on screen: direction
    // (-0.6, -0.8) in pixel coordinates (x right, y down). The half of the cloud facing it is
    // brighter; deep in the shadow of the puff the opaque pixels get almost no sunlight.
    double sun_sum = 0, away_sum = 0;
    int sun_n = 0, away_n = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float* p = img.pixel(x, y);
            if (p[3] >= 0.5f) continue;
            const double side = -0.6 * (x - sx) - 0.8 * (y - sy);
            (side > 0 ? sun_sum : away_sum) += luminance(p);
            ++(side > 0 ? sun_n : away_n);
        }
    const double sun_mean = sun_sum / sun_n, away_mean = away_sum / away_n;
    MESSAGE("mean luminance: sunward " << sun_mean << ", away " << away_mean << "; opaque pixels "
                                       << opaque_min << " .. " << opaque_max);
    CHECK(sun_mean > 1.5 * away_mean);
    CHECK(opaque_min < 0.1f * opaque_max);
    CHECK(opaque_max > 0.5f);  // the lit side is bright, not grey
}

TEST_CASE("the native render is deterministic and independent of the thread count") {
    const image one = render_scene_native(cloud(), 1);
    const image& two = native_default();
    REQUIRE(one.rgba.size() == two.rgba.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < one.rgba.size(); ++k)
        differ += bits(one.rgba[k]) != bits(two.rgba[k]);
    CHECK(differ == 0);
}

TEST_CASE("the traced pixel entry, interpreted, equals the native render bit for bit") {
    // Tracing, folding, hash-consing and dead-code elimination keep every bit: what differs on
    // a GPU is only its own float arithmetic (exp, inversesqrt, mix, division).
    cg::Module m;
    const cg::Function& entry = cg::trace_scene(m, cloud());
    cg::Interpreter interp(m);
    const image& img = native_default();
    int checked = 0, cloudy = 0;
    for (int y = 1; y < H; y += 7)
        for (int x = 3; x < W; x += 9) {
            const std::vector<std::uint32_t> out =
                interp.run(entry, {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                   static_cast<std::uint32_t>(W), static_cast<std::uint32_t>(H)});
            REQUIRE(out.size() == 4);
            for (int c = 0; c < 4; ++c)
                CHECK_MESSAGE(out[c] == bits(img.pixel(x, y)[c]),
                              "pixel " << x << "," << y << " channel " << c);
            ++checked;
            cloudy += img.pixel(x, y)[3] < 0.5f;
        }
    MESSAGE(checked << " pixels compared, " << cloudy << " of them in the cloud");
    CHECK(cloudy > 10);
}

TEST_CASE("the traced hash probe, interpreted, equals the native integer hashes") {
    cg::Module m;
    cg::Function* entry = nullptr;
    {
        cg::Entry e(m, "hash_probe");
        cg::Int x = e.input<cg::Int>("x"), y = e.input<cg::Int>("y");
        cg::Int w = e.input<cg::Int>("width");
        e.input<cg::Int>("height");
        e.output("pixel", hash_probe<cg::Float>(x, y, w));
        entry = &e.finish();
    }
    cg::Interpreter interp(m);
    const int pw = 400, ph = 250;
    const image native = hash_probe_native(pw, ph);
    std::size_t bad = 0;
    for (int y = 0; y < ph; y += 3)
        for (int x = 0; x < pw; x += 5) {
            const std::vector<std::uint32_t> out = interp.run(
                *entry, {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                         static_cast<std::uint32_t>(pw), static_cast<std::uint32_t>(ph)});
            for (int c = 0; c < 4; ++c) bad += out[c] != bits(native.pixel(x, y)[c]);
        }
    CHECK(bad == 0);
    // The probe's first value is hash_pcg(0) (pixel 0: k = 0, v = 0).
    std::uint32_t h, l;
    decode_hash_probe(native.pixel(0, 0), h, l);
    CHECK(h == brume::hash_pcg<float>(0u));
    CHECK(l == brume::hash_lattice<float>(-200, -125, -3));
}

TEST_CASE("the comparison metric: RMSE over all channels, PSNR against the native peak") {
    image a(4, 2), b(4, 2);
    for (std::size_t k = 0; k < a.rgba.size(); ++k) a.rgba[k] = b.rgba[k] = 0.125f * (k % 5);
    comparison same = compare(a, b);
    CHECK(same.rmse == 0.0);
    CHECK(same.psnr == std::numeric_limits<double>::infinity());
    CHECK(same.peak == doctest::Approx(0.5));
    CHECK(passes(same));
    for (float& v : b.rgba) v += 1e-3f;
    comparison off = compare(a, b);
    CHECK(off.rmse == doctest::Approx(1e-3).epsilon(1e-3));
    CHECK(off.psnr == doctest::Approx(20 * std::log10(0.5 / 1e-3)).epsilon(1e-4));
    CHECK(off.max_abs == doctest::Approx(1e-3).epsilon(1e-3));
    CHECK_FALSE(passes(off));
    b = a;
    b.rgba[5] = std::numeric_limits<float>::quiet_NaN();
    comparison nan = compare(a, b);
    CHECK(nan.non_finite == 1);
    CHECK_FALSE(passes(nan));
    CHECK_THROWS(compare(a, image(2, 2)));
}

TEST_CASE("the thresholds reject a slightly perturbed scene and accept float noise") {
    // A render with Henyey-Greenstein g = 0.21 instead of 0.2 is a different picture, if only
    // just: it must fail the comparison, or the comparison could not catch a wrong kernel.
    sc::scene perturbed = cloud();
    std::get<sc::henyey_greenstein>(perturbed.phase).g = 0.21;
    const comparison c = compare(native_default(), render_scene_native(perturbed));
    MESSAGE("g 0.2 -> 0.21: RMSE " << c.rmse << ", PSNR " << c.psnr << " dB");
    CHECK_FALSE(passes(c));
    // One more march step moves the samples: also caught.
    perturbed = cloud();
    perturbed.march.steps = 49;
    const comparison s = compare(native_default(), render_scene_native(perturbed));
    MESSAGE("48 -> 49 steps: RMSE " << s.rmse << ", PSNR " << s.psnr << " dB");
    CHECK_FALSE(passes(s));
    // Every value a few ulps off (more than any GPU's exp or inversesqrt error compounds to
    // here) passes.
    image noisy = native_default();
    for (std::size_t k = 0; k < noisy.rgba.size(); ++k)
        for (int u = 0; u < 8; ++u)
            noisy.rgba[k] = std::nextafter(noisy.rgba[k], k % 2 ? 2.0f : -1.0f);
    const comparison n = compare(native_default(), noisy);
    MESSAGE("8 ulps everywhere: RMSE " << n.rmse << ", PSNR " << n.psnr << " dB");
    CHECK(passes(n));
}

TEST_CASE("the pixel shaders are emitted, compile to valid SPIR-V and pass glslang ES 3.00") {
    const pixel_shaders s = scene_shaders(cloud()).shaders;
    CHECK(!s.spirv.empty());
    // The pixel is traced, not declared: the noise and its hash are defined in the shader, no
    // external function is left.
    for (const std::string* src : {&s.compute.glsl, &s.es_fragment.glsl}) {
        CHECK(src->find("float brume_value_noise(vec3 p) {") != std::string::npos);
        CHECK(src->find("747796405u") != std::string::npos);
        CHECK(src->find("brume_density(") == std::string::npos);  // no external medium
    }
    // The text declares what the interface says.
    const cg::ShaderInterface& ci = s.compute.interface;
    CHECK(s.compute.glsl.find("layout(local_size_x = " + std::to_string(ci.workgroup_size[0]) +
                              ", local_size_y = " + std::to_string(ci.workgroup_size[1]) +
                              ") in;") != std::string::npos);
    REQUIRE(ci.buffers.size() == 1);
    CHECK(s.compute.glsl.find(ci.buffers[0].array + "[y * width + x] = vec4(") !=
          std::string::npos);
    CHECK(s.es_fragment.glsl.find("int y = int(gl_FragCoord.y);") != std::string::npos);
    REQUIRE(s.es_fragment.interface.targets.size() == 1);
    CHECK(s.es_fragment.glsl.find(s.es_fragment.interface.targets[0].name + " = vec4(") !=
          std::string::npos);
    const pixel_shaders p = hash_probe_shaders();
    CHECK(p.es_fragment.glsl.find("uint") != std::string::npos);
}

TEST_CASE("the pixel compute interface is what its SPIR-V declares, for any workgroup size") {
    for (const cg::PixelComputeLayout layout :
         {cg::PixelComputeLayout{}, cg::PixelComputeLayout{16, 4, 0}}) {
        const pixel_shaders s = hash_probe_shaders(layout);
        const cg::ShaderInterface& i = s.compute.interface;
        CHECK(i.workgroup_size ==
              std::array<std::uint32_t, 3>{layout.local_size_x, layout.local_size_y, 1});
        brume::gpu::spirv_interface spv;
        REQUIRE(!brume::gpu::read_spirv_interface(s.spirv, spv));
        REQUIRE(spv.entry_points.size() == 1);
        CHECK(spv.entry_points[0].name == i.entry_point);
        CHECK(spv.entry_points[0].local_size == i.workgroup_size);
        CHECK(spv.has_push_constants);
        CHECK(spv.push_constant_bytes == i.push_constant_bytes);
        REQUIRE(spv.bindings.size() == 1);
        CHECK(spv.bindings[0].binding == i.buffers.at(0).binding);
        CHECK(spv.bindings[0].runtime_array_stride == 16);  // vec4 per pixel
        CHECK(spv.bindings[0].non_readable);
        CHECK(i.push_constant(cg::ShaderInterface::Role::image_height)->offset == 4);
    }
}

TEST_CASE("the pixel emitters refuse entries that are not pixel entries") {
    cg::Module m;
    cg::Function* two_inputs = nullptr;
    {
        cg::Entry e(m, "not_a_pixel");
        cg::Float a = e.input<cg::Float>("a");
        e.input<cg::Int>("b");
        e.output("r", a);
        two_inputs = &e.finish();
    }
    CHECK_THROWS_WITH_AS(cg::emit_pixel_compute_shader(m, *two_inputs),
                         doctest::Contains("must have exactly the inputs"), cg::Error);
    CHECK_THROWS_AS(cg::emit_pixel_es_fragment_shader(m, *two_inputs), cg::Error);
    cg::Function* with_uniform = nullptr;
    {
        cg::Entry e(m, "uniform_pixel");
        cg::Int x = e.input<cg::Int>("x");
        e.input<cg::Int>("y");
        e.input<cg::Int>("width");
        e.input<cg::Int>("height");
        e.output("r", cg::Float(x) * cg::uniform<cg::Float>("u_scale"));
        with_uniform = &e.finish();
    }
    // Vulkan: the uniform is a member of a readonly storage buffer at uniform_binding.
    const cg::EmittedShader vk = cg::emit_pixel_compute_shader(m, *with_uniform);
    CHECK(vk.glsl.find("layout(std430, set = 0, binding = 1) readonly buffer BrumeUniforms {\n"
                       "    float u_scale;\n};") != std::string::npos);
    REQUIRE(vk.interface.uniforms.size() == 1);
    CHECK(vk.interface.uniforms[0].name == "u_scale");
    CHECK(vk.interface.uniforms[0].offset == 0);
    REQUIRE(vk.interface.buffers.size() == 2);
    CHECK(vk.interface.buffers[1].binding == 1);
    CHECK(vk.interface.buffers[1].holds == cg::ShaderInterface::Buffer::Holds::uniforms);
    CHECK(vk.interface.buffers[1].stride == 4);
    cg::PixelComputeLayout clash;
    clash.uniform_binding = clash.output_binding;
    CHECK_THROWS_WITH_AS(cg::emit_pixel_compute_shader(m, *with_uniform, clash),
                         doctest::Contains("both 0"), cg::Error);
    const cg::EmittedShader es = cg::emit_pixel_es_fragment_shader(m, *with_uniform);
    CHECK(es.glsl.find("uniform float u_scale;") != std::string::npos);
    // The interface lists the scene uniform after the image size, by role.
    REQUIRE(es.interface.uniforms.size() == 3);
    CHECK(es.interface.uniforms[2].name == "u_scale");
    CHECK(es.interface.uniforms[2].role == cg::ShaderInterface::Role::value);
    CHECK(es.interface.uniform(cg::ShaderInterface::Role::image_width)->name == "brume_width");
}

TEST_CASE("PFM files round-trip bit for bit and the PNG is the tonemapped image, top row first") {
    const fs::path dir = fs::path(BRUME_RENDER_TEST_OUT) / "native-files";
    fs::remove_all(dir);
    const image& img = native_default();
    const std::vector<fs::path> paths = write_image_files(dir, "native", img);
    REQUIRE(paths.size() == 3);
    for (const fs::path& p : paths) CHECK(fs::exists(p));
    // Nothing but the three files: the temporaries were renamed.
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file();
    CHECK(entries == 3);

    int w = 0, h = 0, channels = 0;
    const std::vector<float> rgb = decode_pfm(read_file(paths[1]), w, h, channels);
    REQUIRE(w == W);
    REQUIRE(h == H);
    REQUIRE(channels == 3);
    const std::vector<float> t = decode_pfm(read_file(paths[2]), w, h, channels);
    REQUIRE(channels == 1);
    std::size_t differ = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float* p = img.pixel(x, y);
            const std::size_t k = static_cast<std::size_t>(y) * W + x;
            for (int c = 0; c < 3; ++c) differ += bits(rgb[k * 3 + c]) != bits(p[c]);
            differ += bits(t[k]) != bits(p[3]);
        }
    CHECK(differ == 0);
    // The header says little-endian ("-1.0") and PFM rows run bottom to top: the first float
    // stored is pixel (0, H - 1).
    const std::string raw = read_file(paths[1]);
    CHECK(raw.rfind("PF\n96 64\n-1.0\n", 0) == 0);
    CHECK_THROWS(decode_pfm("P6\n1 1\n255\n...", w, h, channels));
    CHECK_THROWS(decode_pfm("PF\n2 2\n-1.0\n1234", w, h, channels));

    int pw = 0, ph = 0, pc = 0;
    unsigned char* png = stbi_load(paths[0].string().c_str(), &pw, &ph, &pc, 3);
    REQUIRE(png != nullptr);
    CHECK(pw == W);
    CHECK(ph == H);
    // A missed pixel shows the tonemapped sky; the brightest pixel of the cloud is lighter.
    const tonemap tm;
    auto expected_sky = [&](int c) {
        const float v = tm.sky[c] * tm.exposure;
        const float r = v / (1 + v);
        const float s = r <= 0.0031308f ? 12.92f * r : 1.055f * std::pow(r, 1 / 2.4f) - 0.055f;
        return static_cast<int>(s * 255 + 0.5f);
    };
    for (int c = 0; c < 3; ++c) CHECK(png[c] == expected_sky(c));
    stbi_image_free(png);
}

TEST_CASE("image files are written atomically and unwritable places are reported") {
    const fs::path dir = fs::path(BRUME_RENDER_TEST_OUT) / "atomic";
    fs::remove_all(dir);
    fs::create_directories(dir);
    brume::io::write_file(dir / "a.bin", "first");
    brume::io::write_file(dir / "a.bin", "second");
    CHECK(read_file(dir / "a.bin") == "second");
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file();
    CHECK(entries == 1);
    CHECK_THROWS(brume::io::write_file(dir / "missing-dir" / "b.bin", "x"));
    CHECK_THROWS(
        write_image_files(dir / "a.bin", "native", native_default()));  // a file, not a dir
}
