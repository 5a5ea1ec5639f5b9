// brume-render - renders the default cloud natively, on Vulkan and on GLES, and compares.
//
//   brume-render [--out-dir DIR] [--width W --height H] [--backend native,vulkan,gles]
//
// Every backend renders brume::render_cloud_pixel over the default scene (scene.hpp); the GPU
// backends run the shaders the code generator emits from the same template and are compared
// with the native float render (RMSE over all four channels, PSNR with the native maximum as
// peak), and run the integer-hash probe (probe.hpp), which must match natively bit for bit.
// Writes <DIR>/<backend>.png (tonemapped), <backend>.pfm (linear radiance) and
// <backend>_transmittance.pfm, and the emitted shaders render_cloud.comp / render_cloud.frag.
// Prints one line per backend and "N passed, M failed" last (", K skipped" appended when a GPU
// API is unavailable).
// Exit status: 1 when a backend failed, 77 when none failed but one was skipped (no device),
// 2 on a usage or I/O error, 0 otherwise.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <brume/codegen/ir.hpp>
#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>
#include <brume/io/file.hpp>
#include <brume/render/renderer.hpp>
#include <brume/render/scene.hpp>

#include "cli.hpp"

namespace fs = std::filesystem;
using namespace brume::render;

namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t) {
    return std::chrono::duration<double>(clock_type::now() - t).count();
}

constexpr int probe_width = 400, probe_height = 250;  // 10^5 hashed values

std::string files_text(const std::vector<fs::path>& paths) {
    std::string s;
    for (const fs::path& p : paths) s += (s.empty() ? "" : ", ") + p.string();
    return s;
}

struct Tally {
    int passed = 0, failed = 0, skipped = 0;
};

/// One GPU backend: render, compare, probe the hashes, write the files.
template <class Run>
void gpu_backend(const char* name, const std::string& device, Run&& run, const image& native,
                 const image& native_probe, const fs::path& out_dir, Tally& tally) {
    const auto t0 = clock_type::now();
    double dispatch = -1;
    const image img = run(false, &dispatch);
    const double total = seconds_since(t0);
    const image probe = run(true, nullptr);
    const comparison c = compare(native, img);
    const std::size_t bad = hash_mismatches(native_probe, probe);
    const bool ok = passes(c) && bad == 0;
    const std::vector<fs::path> files = write_image_files(out_dir, name, img);
    char dispatch_text[48] = "";
    if (dispatch >= 0)
        std::snprintf(dispatch_text, sizeof dispatch_text, " (dispatch %.3f s)", dispatch);
    std::printf(
        "%s: %s | render %.3f s%s | RMSE %.3g, PSNR %.1f dB (peak %.4g), max |diff| %.3g"
        " | hashes %zu/%d differ | %s\n  -> %s\n",
        name, device.c_str(), total, dispatch_text, c.rmse, c.psnr, c.peak, c.max_abs, bad,
        probe_width * probe_height, ok ? "PASS" : "FAIL", files_text(files).c_str());
    if (!ok) {
        const thresholds t;
        std::printf("  thresholds: RMSE <= %.3g, PSNR >= %.1f dB, 0 hash mismatches\n", t.max_rmse,
                    t.min_psnr_db);
    }
    (ok ? tally.passed : tally.failed)++;
}

void skipped(const char* name, const brume::gpu::error& e, Tally& tally) {
    std::printf("%s: SKIPPED (%s)\n", name, e.what());
    ++tally.skipped;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Renders brume's procedural cloud natively, on Vulkan and on GLES, compares the "
        "GPU images with the native float render and writes PNG and PFM files.",
        "brume-render"};
    std::string out_dir = "brume-render-out";
    int width = default_width, height = default_height;
    std::vector<std::string> backends = {"native", "vulkan", "gles"};
    app.add_option("--out-dir", out_dir, "directory for <backend>.png/.pfm/_transmittance.pfm")
        ->check(brume::tools::non_empty_path)
        ->capture_default_str();
    app.add_option("--width", width, "image width in pixels")
        ->check(brume::tools::integer_in(1, 4096))
        ->capture_default_str();
    app.add_option("--height", height, "image height in pixels")
        ->check(brume::tools::integer_in(1, 4096))
        ->capture_default_str();
    app.add_option("--backend", backends, "comma-separated: native, vulkan, gles")
        ->delimiter(',')
        ->check(CLI::IsMember({"native", "vulkan", "gles"}))
        ->capture_default_str();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return brume::tools::report_parse_error(app, e);  // or prints the help
    }
    auto wants = [&](const std::string& b) {
        for (const std::string& x : backends)
            if (x == b) return true;
        return false;
    };

    Tally tally;
    try {
        const brume::cloud_scene<float> scene = default_cloud_scene<float>();

        // The native float render is the reference of every comparison: always computed.
        auto t0 = clock_type::now();
        const image native = render_native(scene, width, height);
        const double native_s = seconds_since(t0);
        const image native_probe = hash_probe_native(probe_width, probe_height);
        bool native_ok = true;
        for (std::size_t k = 0; k < native.rgba.size(); ++k) {
            const float v = native.rgba[k];
            native_ok = native_ok && std::isfinite(v) && v >= 0.0f && (k % 4 != 3 || v <= 1.0f);
        }
        if (wants("native")) {
            const std::vector<fs::path> files = write_image_files(out_dir, "native", native);
            std::printf(
                "native: CPU float, %dx%d | render %.3f s | finite, radiance >= 0, 0 <= T "
                "<= 1: %s\n  -> %s\n",
                width, height, native_s, native_ok ? "PASS" : "FAIL", files_text(files).c_str());
            (native_ok ? tally.passed : tally.failed)++;
        }

        std::optional<pixel_shaders> cloud, probe;
        auto shaders = [&] {
            if (!cloud) {
                t0 = clock_type::now();
                cloud = cloud_shaders(scene);
                probe = hash_probe_shaders();
                std::printf(
                    "shaders: traced, emitted and compiled (SPIR-V validated, GLSL ES "
                    "checked) in %.3f s\n",
                    seconds_since(t0));
                // For inspection: the emitted sources next to the images.
                fs::create_directories(out_dir);
                const fs::path comp = fs::path(out_dir) / "render_cloud.comp";
                const fs::path frag = fs::path(out_dir) / "render_cloud.frag";
                brume::io::write_file(comp, cloud->compute.glsl);
                brume::io::write_file(frag, cloud->es_fragment.glsl);
                std::printf("  -> %s, %s\n", comp.string().c_str(), frag.string().c_str());
            }
        };

        // The GPU paths asked for, opened once; one the machine lacks is skipped.
        brume::gpu::session_options so;
        so.vulkan = wants("vulkan");
        so.gles = wants("gles");
        brume::gpu::session gpus(so);
        const auto opened = [&](brume::gpu::gpu_path p) {
            if (const brume::gpu::error* e = gpus.failure(p)) throw *e;
        };
        if (wants("vulkan")) {
            try {
                opened(brume::gpu::gpu_path::vulkan);
                shaders();
                brume::gpu::vulkan_context& vk = *gpus.vulkan();
                gpu_backend(
                    "vulkan", vk.device().name + " (Vulkan " + vk.device().api_version + ")",
                    [&](bool is_probe, double* dispatch) {
                        return is_probe ? run_vulkan(vk, *probe, probe_width, probe_height)
                                        : run_vulkan(vk, *cloud, width, height, dispatch);
                    },
                    native, native_probe, out_dir, tally);
            } catch (const brume::gpu::error& e) {
                if (!e.unavailable()) throw;
                skipped("vulkan", e, tally);
            }
        }
        if (wants("gles")) {
            try {
                opened(brume::gpu::gpu_path::gles);
                shaders();
                brume::gpu::gles_context& gl = *gpus.gles();
                gpu_backend(
                    "gles", gl.info().renderer + " (" + gl.info().version + ")",
                    [&](bool is_probe, double*) {
                        return is_probe ? run_gles(gl, *probe, probe_width, probe_height)
                                        : run_gles(gl, *cloud, width, height);
                    },
                    native, native_probe, out_dir, tally);
            } catch (const brume::gpu::error& e) {
                if (!e.unavailable()) throw;
                skipped("gles", e, tally);
            }
        }
    } catch (const brume::gpu::error& e) {
        std::printf("error: %s\n", e.what());
        ++tally.failed;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brume-render: %s\n", e.what());
        return brume::tools::exit_usage;
    }

    std::printf("%d passed, %d failed", tally.passed, tally.failed);
    if (tally.skipped) std::printf(", %d skipped", tally.skipped);
    std::printf("\n");
    return tally.failed ? 1 : tally.skipped ? 77 : 0;
}
