// brume-bench-scenes: each example scene's specialised shader against the general shader that
// has every feature behind uniforms and switches (codegen/include/brume/codegen/scene_shader.hpp),
// rendering the same scene: SPIR-V instruction counts as generated and after spirv-opt -O,
// GPU-path time per frame on Vulkan and GLES (median of --runs, after one warm-up), their
// ratios, and how far the two images are apart (PSNR of the general render against the
// specialised one; the general shader marches what the specialised one may compute in closed
// form). Prints a Markdown table (docs/scenes.md quotes it).
//
//   brume-bench-scenes [--width W] [--height H] [--runs N] [SCENE.json ...]
//
// Then, for each grid scene, the exact GPU read (R32F, texelFetch) against the hardware filter
// (R16F, R8): time per frame and PSNR against the native render.
// Default scenes: every examples/scenes/*.json of the source tree.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <brume/codegen/shader_tools.hpp>
#include <brume/gpu/session.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

namespace fs = std::filesystem;
namespace sc = brume::scenes;
namespace render = brume::render;
namespace tools = brume::codegen::shader_tools;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

struct sizes {
    std::size_t generated = 0, optimized = 0;
};
sizes spirv_sizes(const std::vector<std::uint32_t>& words) {
    std::vector<std::uint32_t> opt;
    std::string log;
    if (!tools::optimize_spirv(words, opt, log)) {
        std::fprintf(stderr, "brume-bench-scenes: spirv-opt failed: %s\n", log.c_str());
        std::exit(1);
    }
    return {tools::instruction_count(words), tools::instruction_count(opt)};
}

template <class Run>
double time_per_frame(int runs, Run&& run) {
    run();  // warm-up: pipeline / program creation
    std::vector<double> t;
    for (int k = 0; k < runs; ++k) t.push_back(run());
    return median(t);
}

}  // namespace

int main(int argc, char** argv) {
    int width = 320, height = 180, runs = 5;
    std::vector<fs::path> files;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](int lo, int hi) {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "brume-bench-scenes: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            const int v = std::atoi(argv[++i]);
            if (v < lo || v > hi) {
                std::fprintf(stderr, "brume-bench-scenes: %s must be in [%d, %d]\n", a.c_str(), lo, hi);
                std::exit(2);
            }
            return v;
        };
        if (a == "--width") width = value(1, 4096);
        else if (a == "--height") height = value(1, 4096);
        else if (a == "--runs") runs = value(1, 1000);
        else if (!a.empty() && a[0] == '-') {
            std::fprintf(stderr, "brume-bench-scenes: unknown option %s; valid: --width, --height, --runs\n", a.c_str());
            return 2;
        } else files.emplace_back(a);
    }
    if (files.empty()) {
        for (const auto& e : fs::directory_iterator(fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes"))
            if (e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
    }

    // Both GPU paths, through the one session; the benchmark needs both.
    brume::gpu::session gpus;
    for (const brume::gpu::gpu_path p : {brume::gpu::gpu_path::vulkan, brume::gpu::gpu_path::gles})
        if (const brume::gpu::error* e = gpus.failure(p)) throw *e;
    brume::gpu::vulkan_context& vk = *gpus.vulkan();
    brume::gpu::gles_context& gl = *gpus.gles();
    std::printf("Vulkan: %s; GLES: %s; %dx%d pixels, median of %d frames.\n\n",
                gpus.device_name(brume::gpu::gpu_path::vulkan).c_str(),
                gpus.device_name(brume::gpu::gpu_path::gles).c_str(), width, height, runs);
    std::printf("| scene | SPIR-V instructions, specialised / general | after spirv-opt -O | "
                "Vulkan ms/frame, specialised / general | speed-up | GLES ms/frame, specialised / "
                "general | speed-up | general vs specialised image |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const fs::path& f : files) {
        sc::scene s = brume::scene_io::load_scene(f);
        s.image = {width, height};
        const render::scene_program spec = render::scene_shaders(s);
        const render::scene_program general = render::general_scene_shaders(s);
        const sizes a = spirv_sizes(spec.shaders.spirv), b = spirv_sizes(general.shaders.spirv);
        auto vk_time = [&](const render::scene_program& p) {
            return time_per_frame(runs, [&] {
                double t = 0;
                render::run_scene_vulkan(vk, p, s, &t);
                return t;
            });
        };
        auto gl_time = [&](const render::scene_program& p) {
            return time_per_frame(runs, [&] {
                double t = 0;
                render::run_scene_gles(gl, p, s, &t);
                return t;
            });
        };
        const double vs = vk_time(spec), vg = vk_time(general);
        const double gs = gl_time(spec), gg = gl_time(general);
        const render::comparison c = render::compare(render::run_scene_vulkan(vk, spec, s),
                                                     render::run_scene_vulkan(vk, general, s));
        std::printf("| %s | %zu / %zu | %zu / %zu | %.2f / %.2f | %.2f× | %.2f / %.2f | %.2f× | "
                    "%.1f dB |\n",
                    f.stem().string().c_str(), a.generated, b.generated, a.optimized, b.optimized,
                    vs * 1e3, vg * 1e3, vg / vs, gs * 1e3, gg * 1e3, gg / gs, c.psnr);
        std::fflush(stdout);
    }

    // Grids: the exact path (R32F, texelFetch + grid_trilinear) against the hardware filter
    // (R16F, R8), each against the native (exact) render.
    bool header = false;
    for (const fs::path& f : files) {
        sc::scene s = brume::scene_io::load_scene(f);
        auto* g = std::get_if<sc::density_grid>(&s.medium);
        if (!g) continue;
        s.image = {width, height};
        if (!header) {
            std::printf("\n| grid scene | GPU read | Vulkan ms/frame | GLES ms/frame | PSNR vs native "
                        "(Vulkan / GLES) | max abs diff |\n|---|---|---|---|---|---|\n");
            header = true;
        }
        const render::image native = render::render_scene_native(s);
        for (sc::grid_filter filter : {sc::grid_filter::exact, sc::grid_filter::linear_r16f,
                                       sc::grid_filter::linear_r8}) {
            g->filter = filter;
            const render::scene_program p = render::scene_shaders(s);
            const double tv = time_per_frame(runs, [&] {
                double t = 0;
                render::run_scene_vulkan(vk, p, s, &t);
                return t;
            });
            const double tg = time_per_frame(runs, [&] {
                double t = 0;
                render::run_scene_gles(gl, p, s, &t);
                return t;
            });
            const render::comparison cv = render::compare(native, render::run_scene_vulkan(vk, p, s));
            const render::comparison cg = render::compare(native, render::run_scene_gles(gl, p, s));
            const char* name = filter == sc::grid_filter::exact ? "exact: R32F texelFetch"
                               : filter == sc::grid_filter::linear_r16f ? "R16F, linear filter"
                                                                        : "R8, linear filter";
            std::printf("| %s | %s | %.2f | %.2f | %.1f / %.1f dB | %.2g |\n", f.stem().string().c_str(),
                        name, tv * 1e3, tg * 1e3, cv.psnr, cg.psnr, std::max(cv.max_abs, cg.max_abs));
            std::fflush(stdout);
        }
    }
    return 0;
}
