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
// Default scenes: examples/scenes/{fog,homogeneous_box,noise}.json of the source tree.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <brume/codegen/shader_tools.hpp>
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
    if (files.empty())
        for (const char* n : {"fog", "homogeneous_box", "noise"})
            files.push_back(fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes" / (std::string(n) + ".json"));

    brume::gpu::vulkan_context vk;
    brume::gpu::gles_context gl;
    std::printf("Vulkan: %s; GLES: %s; %dx%d pixels, median of %d frames.\n\n",
                vk.device().name.c_str(), gl.info().renderer.c_str(), width, height, runs);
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
    return 0;
}
