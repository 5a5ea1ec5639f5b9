// brume-bench-scenes: each example scene's specialised shader against the general shader that
// has every feature behind uniforms and switches (codegen/include/brume/codegen/scene_shader.hpp),
// rendering the same scene: SPIR-V instruction counts as generated and after spirv-opt -O,
// GPU-path time per frame on Vulkan and GLES (median of --runs, after one warm-up), their
// ratios, and how far the two images are apart (PSNR of the general render against the
// specialised one; the general shader marches what the specialised one may compute in closed
// form), as a Markdown table.
//
//   brume-bench-scenes [--width W] [--height H] [--runs N] [--update-doc FILE] [SCENE.json ...]
//
// Then, for each grid scene, the exact GPU read (R32F, texelFetch) against the hardware filter
// (R16F, R8): time per frame and PSNR against the native render.
// Default scenes: every examples/scenes/*.json of the source tree. --update-doc FILE replaces
// the block between FILE's brume-bench-scenes markers (scene_benchmark_table.hpp) with the
// tables and the machine they were measured on: `--update-doc docs/scenes.md` is how that
// document's tables are made (a test holds their form).
#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <brume/codegen/shader_tools.hpp>
#include <brume/gpu/session.hpp>
#include <brume/io/file.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "scene_benchmark_table.hpp"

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

/// The tables as printed, kept for --update-doc.
std::string tables;

[[gnu::format(printf, 1, 2)]] void emit(const char* format, ...) {
    char line[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(line, sizeof line, format, args);
    va_end(args);
    std::fputs(line, stdout);
    std::fflush(stdout);
    tables += line;
}

/// Replaces the block between the markers of `doc` with `block` (written whole or not at all).
void update_doc(const fs::path& doc, const std::string& block) {
    namespace t = brume_bench::scene_table;
    std::ifstream in(doc, std::ios::binary);
    if (!in) throw std::runtime_error(doc.string() + ": cannot be read");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string begin = std::string(t::block_begin) + "\n",
                      end = std::string(t::block_end) + "\n";
    const std::size_t b = text.find(begin), e = text.find(end);
    if (b == std::string::npos || e == std::string::npos || e < b ||
        text.find(begin, b + 1) != std::string::npos)
        throw std::runtime_error(doc.string() + ": needs one '" + t::block_begin +
                                 "' line and, after it, one '" + t::block_end + "' line");
    brume::io::write_file(doc, text.substr(0, b + begin.size()) + block + text.substr(e));
}

template <class Run>
double time_per_frame(int runs, Run&& run) {
    run();  // warm-up: pipeline / program creation
    std::vector<double> t;
    for (int k = 0; k < runs; ++k) t.push_back(run());
    return median(t);
}

}  // namespace

int run(int argc, char** argv) {
    int width = 320, height = 180, runs = 5;
    std::vector<fs::path> files;
    fs::path doc;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](int lo, int hi) {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "brume-bench-scenes: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            const int v = std::atoi(argv[++i]);
            if (v < lo || v > hi) {
                std::fprintf(stderr, "brume-bench-scenes: %s must be in [%d, %d]\n", a.c_str(), lo,
                             hi);
                std::exit(2);
            }
            return v;
        };
        if (a == "--width")
            width = value(1, 4096);
        else if (a == "--height")
            height = value(1, 4096);
        else if (a == "--runs")
            runs = value(1, 1000);
        else if (a == "--update-doc") {
            if (i + 1 >= argc || argv[i + 1][0] == '\0') {
                std::fprintf(stderr, "brume-bench-scenes: --update-doc needs a file\n");
                return 2;
            }
            doc = argv[++i];
        } else if (!a.empty() && a[0] == '-') {
            std::fprintf(stderr,
                         "brume-bench-scenes: unknown option %s; valid: --width, --height, --runs, "
                         "--update-doc\n",
                         a.c_str());
            return 2;
        } else
            files.emplace_back(a);
    }
    if (files.empty()) {
        for (const auto& e :
             fs::directory_iterator(fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes"))
            if (e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
    }

    // Both GPU paths, through the one session; the benchmark needs both.
    brume::gpu::session gpus;
    for (const brume::gpu::gpu_path p : {brume::gpu::gpu_path::vulkan, brume::gpu::gpu_path::gles})
        if (const brume::gpu::error* e = gpus.failure(p)) throw *e;
    brume::gpu::vulkan_context& vk = *gpus.vulkan();
    brume::gpu::gles_context& gl = *gpus.gles();
    const std::string machine = "Vulkan " + gpus.device_name(brume::gpu::gpu_path::vulkan) +
                                ", GLES " + gpus.device_name(brume::gpu::gpu_path::gles) + ", " +
                                std::to_string(width) + " × " + std::to_string(height) +
                                " pixels, median of " + std::to_string(runs) +
                                " frames after a warm-up";
    std::printf("%s.\n\n", machine.c_str());
    emit("%s", brume_bench::scene_table::shader_header);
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
        emit(
            "| %s | %zu / %zu | %zu / %zu | %.2f / %.2f | %.2f× | %.2f / %.2f | %.2f× | %.1f dB "
            "|\n",
            f.stem().string().c_str(), a.generated, b.generated, a.optimized, b.optimized, vs * 1e3,
            vg * 1e3, vg / vs, gs * 1e3, gg * 1e3, gg / gs, c.psnr);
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
            emit("\n%s", brume_bench::scene_table::grid_header);
            header = true;
        }
        const render::image native = render::render_scene_native(s);
        const sc::grid_filter filters[] = {sc::grid_filter::exact, sc::grid_filter::linear_r16f,
                                           sc::grid_filter::linear_r8};
        for (std::size_t k = 0; k < std::size(filters); ++k) {
            const sc::grid_filter filter = filters[k];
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
            const render::comparison cv =
                render::compare(native, render::run_scene_vulkan(vk, p, s));
            const render::comparison cg = render::compare(native, render::run_scene_gles(gl, p, s));
            emit("| %s | %s | %.2f | %.2f | %.1f / %.1f dB | %.2g |\n", f.stem().string().c_str(),
                 brume_bench::scene_table::grid_reads[k], tv * 1e3, tg * 1e3, cv.psnr, cg.psnr,
                 std::max(cv.max_abs, cg.max_abs));
        }
    }
    if (!doc.empty()) {
        char date[16];
        const std::time_t now = std::time(nullptr);
        std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
        update_doc(doc, "\n" + std::string(brume_bench::scene_table::generated_by) + " on " + date +
                            ": " + machine + ".\n\n" + tables + "\n");
        std::printf("\nbrume-bench-scenes: updated the tables of %s\n", doc.string().c_str());
    }
    return 0;
}

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brume-bench-scenes: %s\n", e.what());
        return 2;
    }
}
