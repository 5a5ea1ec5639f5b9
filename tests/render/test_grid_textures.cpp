// A density grid on the GPU, through the generated shader: one pixel entry traces
// brume::sample_grid_exact (texelFetch of an R32F texture, then grid_trilinear's formula) and
// brume::sample_grid_filtered (the hardware's LINEAR filter) over a codegen::sampler3d, and
// GLES runs it with the grid uploaded as R32F (nearest: texelFetch only), R32F, R16F and R8
// (linear). Each is compared with the native sampler (brume::dense_grid_view) on the texels the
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
#include "brume/codegen/symbolic.hpp"
#include "gpu_test.hpp"

namespace {

namespace cg = brume::codegen;
namespace gpu = brume::gpu;

constexpr int nx = 24, ny = 12, nz = 8;  // the grid
constexpr int W = 192, H = 96;            // the image: 8 pixels per voxel in x and y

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

const std::string& shader() {
    static const std::string text = [] {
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
        const cg::EmittedShader sh = cg::emit_pixel_es_fragment_shader(m, f);
        REQUIRE(sh.interface.samplers.size() == 1);
        CHECK(sh.interface.samplers[0].binding == 0);
        CHECK(sh.interface.samplers[0].filtered);
        return sh.glsl;
    }();
    return text;
}

struct difference {
    double max_abs = 0;
    void add(double got, double want) { max_abs = std::max(max_abs, std::fabs(got - want)); }
};

struct run_result {
    difference exact, filtered, filtered_vs_8bit;
    double seconds = 0;
};

/// Renders with the grid uploaded as `format` / `filter`; compares with the native sampler on
/// `texels` (the values as the GPU holds them).
run_result render(gpu::texel_format format, gpu::texel_filter filter,
                  const std::vector<float>& upload, const std::vector<std::uint8_t>& bytes,
                  const std::vector<float>& texels) {
    gpu::fragment_job job;
    job.source = shader();
    job.width = W;
    job.height = H;
    job.uniforms = {{"brume_width", W}, {"brume_height", H}};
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
    job.sampled = {{"brume_density", img}};
    gpu::gles_context& gl = gpu::test::gles();
    gl.run(job);  // warm up (compile, upload)
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<float> rgba = gl.run(job);
    run_result r;
    r.seconds = gpu::test::seconds_since(t0);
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
    std::printf("%-22s exact-path max |diff| %.3g, filtered max |diff| %.3g (vs 8-bit weight "
                "emulation %.3g), %dx%d in %.2f ms\n",
                what, r.exact.max_abs, r.filtered.max_abs, r.filtered_vs_8bit.max_abs, W, H,
                1e3 * r.seconds);
}

}  // namespace

TEST_CASE("a grid on GLES: texelFetch plus the traced trilinear matches native, hardware filtering within its weight precision") {
    const std::vector<float> v = grid_values();
    const float step = max_step(v);
    std::printf("gles: %s; grid %dx%dx%d, largest neighbour step %.3g\n",
                gpu::test::gles().info().renderer.c_str(), nx, ny, nz, step);
    // Filtering with weights of b >= 4 bits (Vulkan's minimum subTexelPrecisionBits) moves each
    // axis's weight by at most 2^-(b+1): three axes times the largest step.
    const double weight_bound = 3.0 * step / 32.0;
    // The exact path in the shader: the same formula in GPU float (the pixel's point and s
    // carry 2.5-ulp divisions, n = 24 turns them into ~60 ulp of u, times the step), plus a
    // few ulp of the lerps of values <= 1. Far below the filter's 2^-9 of the step.
    const double exact_bound = 256 * 6e-8 * step + 16 * 6e-8;

    {  // R32F read with texelFetch only (nearest is enough), and filtered where allowed.
        const run_result r = render(gpu::texel_format::r32f, gpu::texel_filter::nearest, v, {}, v);
        print("r32f nearest", r);
        CHECK(r.exact.max_abs <= exact_bound);
    }
    if (gpu::test::gles().info().float_linear) {
        const run_result r = render(gpu::texel_format::r32f, gpu::texel_filter::linear, v, {}, v);
        print("r32f linear", r);
        CHECK(r.exact.max_abs <= exact_bound);
        CHECK(r.filtered.max_abs <= weight_bound);
    }
    {  // R16F: the native side reads the halves the GPU holds.
        std::vector<float> halves;
        for (float x : v) halves.push_back(gpu::from_half(gpu::to_half(x)));
        const run_result r = render(gpu::texel_format::r16f, gpu::texel_filter::linear, v, {}, halves);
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
        const run_result r = render(gpu::texel_format::r8, gpu::texel_filter::linear, {}, bytes, unorm);
        print("r8 linear", r);
        CHECK(r.exact.max_abs <= exact_bound);
        CHECK(r.filtered.max_abs <= weight_bound);
    }
}
