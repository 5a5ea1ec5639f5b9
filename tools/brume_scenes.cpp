// brume-scenes - the main job: every example scene generated, rendered on every backend,
// compared and written, with one table.
//
//   brume-scenes [--out-dir DIR] [SCENE.json ...]     (default: examples/scenes/*.json)
//
// For each scene: its WebGL2 program (<name>.vert, <name>.frag) and Vulkan compute module
// (<name>.spv), validated; the native render (all cores), the Vulkan and the GLES render of the
// scene's specialised shader, each written as <name>/<backend>.png (tonemapped sRGB) and
// <backend>.pfm (linear). The table: SPIR-V instructions of the specialised shader against the
// general one (the same pixel template with every choice a uniform switch, marched; a scene
// it cannot be made for is an error), native and GPU-path times, PSNR of each GPU render against the native one,
// and, where the scene has an exact answer (the homogeneous box's closed form in double), the
// native render's PSNR against it. GPU times are of a second run (the first compiles the
// pipeline), the device's own (Vulkan timestamps, the GLES timer query) where plausible, else
// the wall time (brume/gpu/device_time.hpp), marked * with the reason under the table.
// A GPU render passes at PSNR ≥ 90 dB against native, the bound tests/render/test_scenes.cpp
// uses (docs/render.md derives it).
// Exit status: 1 when a comparison failed, 77 when none failed but a GPU API is unavailable,
// 2 on a usage, scene or I/O error, 0 otherwise.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <brume/codegen/generate.hpp>
#include <brume/codegen/shader_tools.hpp>
#include <brume/gpu/error.hpp>
#include <brume/gpu/session.hpp>
#include <brume/io/file.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "cli.hpp"

namespace fs = std::filesystem;
namespace sc = brume::scenes;
using namespace brume::render;

namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t) {
    return std::chrono::duration<double>(clock_type::now() - t).count();
}

constexpr double min_psnr_db = 90.0;

std::string db(double v) {
    char b[32];
    if (std::isinf(v)) return "exact";
    std::snprintf(b, sizeof b, "%.1f dB", v);
    return b;
}
std::string ms(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f ms", s * 1e3);
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "brume-scenes: every example scene generated, rendered natively, on Vulkan and on "
        "GLES, compared and written",
        "brume-scenes"};
    std::string out_dir = "brume-scenes-out";
    std::vector<std::string> files;
    bool any_grid_path = false;
    brume::tools::add_any_grid_path_flag(&app, any_grid_path);
    app.add_option("-d,--out-dir", out_dir, "output directory (default brume-scenes-out)")
        ->check(brume::tools::non_empty_path);
    app.add_option("scenes", files, "scene files (default: examples/scenes/*.json)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return brume::tools::report_parse_error(app, e);
    }
    if (files.empty()) {
        for (const auto& e :
             fs::directory_iterator(fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes"))
            if (e.path().extension() == ".json") files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    }

    // Both GPU paths; one the machine lacks is skipped, any other failure to open is an error.
    brume::gpu::session gpus;
    for (const brume::gpu::gpu_path p : {brume::gpu::gpu_path::vulkan, brume::gpu::gpu_path::gles})
        if (gpus.failure(p) && !gpus.skipped(p)) throw *gpus.failure(p);
    const auto device = [&](brume::gpu::gpu_path p) {
        return gpus.open(p) ? gpus.device_name(p)
                            : "SKIPPED (" + std::string(gpus.failure(p)->what()) + ")";
    };
    std::printf("Vulkan: %s\nGLES:   %s\n\n", device(brume::gpu::gpu_path::vulkan).c_str(),
                device(brume::gpu::gpu_path::gles).c_str());
    struct {
        brume::gpu::vulkan_context* vk;
        brume::gpu::gles_context* gl;
    } g{gpus.vulkan(), gpus.gles()};

    int failed = 0;
    std::vector<std::string> rows, footnotes;
    std::set<std::string> methods[2];  // how each backend's times were taken
    try {
        for (const std::string& file : files) {
            const sc::scene s = brume::scene_io::load_scene(file, {any_grid_path});
            const std::string name = fs::path(file).stem().string();
            const fs::path dir = fs::path(out_dir) / name;
            std::error_code ec;
            fs::create_directories(dir, ec);
            if (ec)
                throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
            // Shaders: the WebGL2 program and the compute module.
            const webgl2_program web = scene_webgl2(s);
            brume::io::write_file(dir / (name + ".vert"), web.vertex);
            brume::io::write_file(dir / (name + ".frag"), web.fragment);
            const scene_program spec = scene_shaders(s);
            brume::io::write_file(dir / (name + ".spv"),
                                  brume::codegen::spirv_bytes(spec.shaders.spirv));
            const std::size_t spec_size =
                brume::codegen::shader_tools::instruction_count(spec.shaders.spirv);
            // The general shader renders every scene: a failure to make it is a failure.
            const scene_program gen = general_scene_shaders(s);
            const std::string general_size =
                std::to_string(brume::codegen::shader_tools::instruction_count(gen.shaders.spirv));
            tonemap t;
            t.sky = glm::vec3(0.0f);
            t.exposure = 1.0f;
            auto t0 = clock_type::now();
            const image native = render_scene_native(s);
            const double native_s = seconds_since(t0);
            write_image_files(dir, "native", native, t);
            std::string cells[2], times[2] = {"—", "—"};
            double gpu_s[2] = {0, 0};
            const char* how[2] = {"", ""};
            for (int b = 0; b < 2; ++b) {
                if ((b == 0 && !g.vk) || (b == 1 && !g.gl)) {
                    cells[b] = "skipped";
                    continue;
                }
                // Two runs, the second timed: lavapipe compiles a new pipeline at its first
                // dispatch, inside its timestamps, where Mesa's shader cache is cold (a fresh
                // machine: the cloud's 84 ms against 11 ms once cached).
                image img;
                for (int run = 0; run < 2; ++run) {
                    if (b == 0)
                        img = run_scene_vulkan(*g.vk, spec, s, &gpu_s[b], &how[b]);
                    else
                        img = run_scene_gles(*g.gl, spec, s, &gpu_s[b], &how[b]);
                }
                // A device time that was refused (brume/gpu/device_time.hpp) is replaced by the
                // wall time, marked, and the reason listed under the table.
                times[b] = ms(gpu_s[b]);
                methods[b].insert(how[b]);
                if (std::string(how[b]).rfind("wall (", 0) == 0) {
                    times[b] += " *";
                    footnotes.push_back("* " + name + ", " + (b == 0 ? "Vulkan" : "GLES") + ": " +
                                        how[b]);
                }
                write_image_files(dir, b == 0 ? "vulkan" : "gles", img, t);
                const comparison c = compare(native, img);
                const bool ok = c.non_finite == 0 && c.psnr >= min_psnr_db;
                failed += ok ? 0 : 1;
                cells[b] = db(c.psnr) + (ok ? "" : " FAIL");
            }
            std::string exact = "—";
            if (const std::optional<image> e = render_scene_exact(s))
                exact = db(compare(*e, native).psnr);
            char row[512];
            std::snprintf(row, sizeof row, "| %s | %zu / %s | %s | %s / %s | %s | %s | %s |",
                          name.c_str(), spec_size, general_size.c_str(), ms(native_s).c_str(),
                          times[0].c_str(), times[1].c_str(), cells[0].c_str(), cells[1].c_str(),
                          exact.c_str());
            rows.push_back(row);
            std::fprintf(stderr, "brume-scenes: %s done (%s)\n", name.c_str(),
                         dir.string().c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brume-scenes: error: %s\n", e.what());
        return brume::tools::exit_usage;
    }
    std::printf(
        "| scene | SPIR-V instructions, specialised / general | native | Vulkan / GLES time | "
        "Vulkan vs native | GLES vs native | native vs exact |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& r : rows) std::printf("%s\n", r.c_str());
    for (int b = 0; b < 2; ++b) {
        std::string m;
        for (const std::string& x : methods[b]) m += (m.empty() ? "" : ", ") + x;
        if (!m.empty()) std::printf("\n%s times: %s", b == 0 ? "Vulkan" : "GLES", m.c_str());
    }
    std::printf("\n");
    for (const std::string& f : footnotes) std::printf("%s\n", f.c_str());
    std::printf(
        "\nbrume-scenes: wrote %s/<scene>/{native,vulkan,gles}.{png,pfm} and the shaders; %d "
        "comparison(s) failed\n",
        out_dir.c_str(), failed);
    if (failed) return 1;
    return (g.vk && g.gl) ? 0 : 77;
}
