// A density grid on the GPU, through the generated shader: one pixel entry traces
// brume::sample_grid_exact (texelFetch of an R32F texture, then grid_trilinear's formula) and
// brume::sample_grid_filtered (the hardware's LINEAR filter) over a codegen::sampler3d, and
// GLES (fragment shader) and Vulkan (compute shader) run it with the grid uploaded as R32F
// (nearest: texelFetch only), R32F, R16F and R8 (linear). Each is compared with the native sampler (brume::dense_grid_view) on the texels the
// GPU holds (rounded to half or to bytes as uploaded); the measured differences and times are
// printed (ctest -V).
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <brume/grid.hpp>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/shader_tools.hpp"
#include "brume/codegen/symbolic.hpp"
#include "gpu_test.hpp"

namespace {

namespace cg = brume::codegen;
namespace gpu = brume::gpu;

constexpr int nx = 24, ny = 12, nz = 8;  // the grid
constexpr int W = 192, H = 96;           // the image: 8 pixels per voxel in x and y

/// Values in [0, 1], not trilinear: (i² + 2j + 3k²) normalised.
std::vector<float> grid_values() {
    std::vector<float> v;
    const float top = float((nx - 1) * (nx - 1) + 2 * (ny - 1) + 3 * (nz - 1) * (nz - 1));
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) v.push_back(float(i * i + 2 * j + 3 * k * k) / top);
    return v;
}

/// The largest difference between neighbouring voxels (bounds a weight error's effect).
float max_step(const std::vector<float>& v) {
    float s = 0;
    auto at = [&](int i, int j, int k) { return v[std::size_t(i + nx * (j + ny * k))]; };
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                if (i + 1 < nx) s = std::max(s, std::fabs(at(i + 1, j, k) - at(i, j, k)));
                if (j + 1 < ny) s = std::max(s, std::fabs(at(i, j + 1, k) - at(i, j, k)));
                if (k + 1 < nz) s = std::max(s, std::fabs(at(i, j, k + 1) - at(i, j, k)));
            }
    return s;
}

/// The point of pixel (x, y): a slice of the box [0, 1]³ at z = 0.3 + 0.4·x/W, reaching a
/// quarter voxel beyond the box on each side in x and y (clamp to edge).
template <class V, class F, class I>
V pixel_point(I x, I y, F w, F h) {
    const F fx = (F(x) + F(0.5)) / w, fy = (F(y) + F(0.5)) / h;
    return V(F(-0.0125) + F(1.025) * fx, F(-0.025) + F(1.05) * fy, F(0.3) + F(0.4) * fx);
}

/// The pixel entry's shaders: GLSL ES 3.00 fragment and Vulkan compute (SPIR-V).
struct shaders {
    cg::EmittedShader es, compute;
    std::vector<std::uint32_t> spirv;
};

const shaders& grid_shaders() {
    static const shaders s = [] {
        cg::Module m;
        cg::Entry e(m, "grid_pixel");
        const cg::Int x = e.input<cg::Int>("x"), y = e.input<cg::Int>("y");
        const cg::Int w = e.input<cg::Int>("width"), h = e.input<cg::Int>("height");
        const cg::sampler3d grid("brume_density");
        const cg::Vec3 p = pixel_point<cg::Vec3>(x, y, cg::Float(w), cg::Float(h));
        const cg::Vec3 lo(cg::Float(0), cg::Float(0), cg::Float(0));
        const cg::Vec3 hi(cg::Float(1), cg::Float(1), cg::Float(1));
        e.output("exact", brume::sample_grid_exact<cg::Float>(grid, p, lo, hi, cg::Int(nx),
                                                              cg::Int(ny), cg::Int(nz)));
        e.output("filtered", brume::sample_grid_filtered<cg::Float>(grid, p, lo, hi));
        cg::Function& f = e.finish();
        shaders out;
        out.es = cg::emit_pixel_es_fragment_shader(m, f);
        out.compute = cg::emit_pixel_compute_shader(m, f);
        std::string log;
        REQUIRE_MESSAGE(
            cg::shader_tools::compile_spirv(out.compute.glsl, cg::shader_tools::Stage::Compute,
                                            "main", out.spirv, log),
            log);
        for (const cg::EmittedShader* sh : {&out.es, &out.compute}) {
            REQUIRE(sh->interface.samplers.size() == 1);
            CHECK(sh->interface.samplers[0].name == "brume_density");
            CHECK(sh->interface.samplers[0].filtered);
        }
        return out;
    }();
    return s;
}

/// Renders W x H pixels of the entry on GLES with `img` bound to the sampler; rgba per pixel.
std::vector<float> run_gles(const gpu::texture_image& img, double& seconds) {
    const cg::ShaderInterface& iface = grid_shaders().es.interface;
    gpu::fragment_job job;
    job.source = grid_shaders().es.glsl;
    job.width = W;
    job.height = H;
    job.uniforms = {{"brume_width", W}, {"brume_height", H}};
    job.sampled = {{iface.samplers[0].name, img}};
    gpu::gles_context& gl = gpu::test::gles();
    gl.run(job);  // warm up (compile, upload)
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<float> rgba = gl.run(job);
    seconds = gpu::test::seconds_since(t0);
    return rgba;
}

/// The same on Vulkan: the sampler at the binding the interface records.
std::vector<float> run_vulkan(const gpu::texture_image& img, double& seconds) {
    const cg::ShaderInterface& iface = grid_shaders().compute.interface;
    std::vector<float> rgba(std::size_t(W) * H * 4);
    gpu::compute_job job;
    job.spirv = grid_shaders().spirv;
    job.buffers = {gpu::out(rgba)};
    job.images = {{iface.samplers[0].binding, img}};
    const std::int32_t size[2] = {W, H};
    job.push(size);
    job.groups = {iface.groups_for(W, 0), iface.groups_for(H, 1), 1};
    gpu::vulkan_context& vk = gpu::test::vulkan();
    vk.run(job);  // warm up (pipeline)
    seconds = vk.run(job).execute_s;
    return rgba;
}

struct difference {
    double max_abs = 0;
    void add(double got, double want) { max_abs = std::max(max_abs, std::fabs(got - want)); }
};

struct run_result {
    difference exact, filtered, filtered_vs_8bit;
    double seconds = 0;
};

/// Renders on `backend` with the grid uploaded as `format` / `filter`; compares with the native
/// sampler on `texels` (the values as the GPU holds them).
run_result render(bool vulkan, gpu::texel_format format, gpu::texel_filter filter,
                  const std::vector<float>& upload, const std::vector<std::uint8_t>& bytes,
                  const std::vector<float>& texels) {
    gpu::texture_image img;
    img.dimensions = 3;
    img.width = nx;
    img.height = ny;
    img.depth = nz;
    img.format = format;
    img.filter = filter;
    if (format == gpu::texel_format::r8)
        img.unorm8 = bytes;
    else
        img.floats = upload;
    run_result r;
    const std::vector<float> rgba = vulkan ? run_vulkan(img, r.seconds) : run_gles(img, r.seconds);
    const brume::dense_grid_view<float> exact{texels.data(), nx, ny, nz};
    brume::dense_grid_view<float> gpu8 = exact;
    gpu8.subtexel_bits = 8;
    const glm::vec3 lo(0.0f), hi(1.0f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::vec3 p = pixel_point<glm::vec3>(x, y, float(W), float(H));
            const float* px = &rgba[std::size_t(y * W + x) * 4];
            const float want = brume::sample_grid_exact<float>(exact, p, lo, hi, nx, ny, nz);
            r.exact.add(px[0], want);
            r.filtered.add(px[1], want);
            r.filtered_vs_8bit.add(px[1], brume::sample_grid_filtered<float>(gpu8, p, lo, hi));
        }
    return r;
}

void print(const char* what, const run_result& r) {
    std::printf(
        "%-22s exact-path max |diff| %.3g, filtered max |diff| %.3g (vs 8-bit weight "
        "emulation %.3g), %dx%d in %.2f ms\n",
        what, r.exact.max_abs, r.filtered.max_abs, r.filtered_vs_8bit.max_abs, W, H,
        1e3 * r.seconds);
}

}  // namespace

struct gles {
    static constexpr bool is_vulkan = false;
    static std::string device() { return gpu::test::gles().info().renderer; }
    static bool float_linear() { return gpu::test::gles().info().float_linear; }
};
struct vulkan {
    static constexpr bool is_vulkan = true;
    static std::string device() { return gpu::test::vulkan().device().name; }
    // lavapipe filters R32_SFLOAT linearly; another device without the feature is refused
    // by the runtime (unsupported) and fails here: say so rather than skip silently.
    static bool float_linear() { return true; }
};
TYPE_TO_STRING(gles);
TYPE_TO_STRING(vulkan);

TEST_CASE_TEMPLATE(
    "a grid through the generated shader: texelFetch plus the traced trilinear matches native, "
    "hardware filtering within its weight precision",
    B, gles, vulkan) {
    const std::vector<float> v = grid_values();
    const float step = max_step(v);
    std::printf("%s on %s; grid %dx%dx%d, largest neighbour step %.3g\n",
                B::is_vulkan ? "vulkan" : "gles", B::device().c_str(), nx, ny, nz, step);
    // Filtering with weights of b >= 4 bits (Vulkan's minimum subTexelPrecisionBits) moves each
    // axis's weight by at most 2^-(b+1): three axes times the largest step.
    const double weight_bound = 3.0 * step / 32.0;
    // The exact path in the shader: the same formula in GPU float (the pixel's point and s
    // carry 2.5-ulp divisions, n = 24 turns them into ~60 ulp of u, times the step), plus a
    // few ulp of the lerps of values <= 1. Far below the filter's 2^-9 of the step.
    const double exact_bound = 256 * 6e-8 * step + 16 * 6e-8;

    {  // R32F read with texelFetch only (nearest is enough), and filtered where allowed.
        const run_result r =
            render(B::is_vulkan, gpu::texel_format::r32f, gpu::texel_filter::nearest, v, {}, v);
        print("r32f nearest", r);
        CHECK(r.exact.max_abs <= exact_bound);
    }
    if (B::float_linear()) {
        const run_result r =
            render(B::is_vulkan, gpu::texel_format::r32f, gpu::texel_filter::linear, v, {}, v);
        print("r32f linear", r);
        CHECK(r.exact.max_abs <= exact_bound);
        CHECK(r.filtered.max_abs <= weight_bound);
    }
    {  // R16F: the native side reads the halves the GPU holds.
        std::vector<float> halves;
        for (float x : v) halves.push_back(gpu::from_half(gpu::to_half(x)));
        const run_result r =
            render(B::is_vulkan, gpu::texel_format::r16f, gpu::texel_filter::linear, v, {}, halves);
        print("r16f linear", r);
        CHECK(r.exact.max_abs <= exact_bound);
        CHECK(r.filtered.max_abs <= weight_bound);
    }
    {  // R8: bytes read as byte / 255.
        std::vector<std::uint8_t> bytes;
        std::vector<float> unorm;
        for (float x : v) {
            bytes.push_back(std::uint8_t(std::lround(x * 255.0f)));
            unorm.push_back(float(bytes.back()) / 255.0f);
        }
        const run_result r = render(B::is_vulkan, gpu::texel_format::r8, gpu::texel_filter::linear,
                                    {}, bytes, unorm);
        print("r8 linear", r);
        CHECK(r.exact.max_abs <= exact_bound);
        CHECK(r.filtered.max_abs <= weight_bound);
    }
}
