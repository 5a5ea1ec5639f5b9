// scene_commands.cpp - `brume glsl SCENE`, `brume spirv SCENE`, `brume render SCENE`.
//
// Every output is validated before it is written and written whole or not at all
// (brume::io::write_file); a scene file that cannot be read is an error naming the file, the
// JSON path and what is allowed (brume::scene_io::load_error), exit status 2.
#include "scene_commands.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <brume/codegen/generate.hpp>
#include <brume/codegen/shader_tools.hpp>
#include <brume/gpu/session.hpp>
#include <brume/io/file.hpp>
#include <brume/render/image.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "cli.hpp"

namespace brume::tools {

namespace {

void emit(const std::string& path, const std::string& bytes) {
    if (path == "-") {
        std::cout << bytes;
        std::cout.flush();
        if (!std::cout) throw std::runtime_error("cannot write to standard output");
        return;
    }
    brume::io::write_file(path, bytes);
}

std::string uniform_comment(const std::vector<codegen::scene_uniform_value>& uniforms) {
    if (uniforms.empty()) return "// Uniforms: none (every scene value is a literal).\n";
    std::string s = "// Uniforms (the scene's tweakables; set them before drawing):\n";
    for (const codegen::scene_uniform_value& u : uniforms) {
        s += "//   " + u.uniform + " = ";
        if (u.integer) {
            s += std::to_string(u.int_value);
        } else {
            s += u.floats.size() == 3 ? "vec3(" : "";
            for (std::size_t k = 0; k < u.floats.size(); ++k)
                s += (k ? ", " : "") + scenes::format_number(u.floats[k]);
            s += u.floats.size() == 3 ? ")" : "";
        }
        s += "   (" + u.path + ")\n";
    }
    return s;
}

/// A progress bar on stderr: shown once a render has run for a second, when stderr is a
/// terminal or `forced`.
class progress_bar {
public:
    explicit progress_bar(bool forced) : on_(forced || ::isatty(2) == 1), forced_(forced) {}
    void operator()(double fraction) {
        if (!on_) return;
        const double t = std::chrono::duration<double>(clock::now() - start_).count();
        if (t < 1.0 && !(forced_ && fraction >= 1.0)) return;
        const int percent = int(fraction * 100.0);
        if (percent == last_) return;
        last_ = percent;
        const int filled = percent * 40 / 100;
        std::fprintf(stderr, "\rbrume render: [%s%s] %3d%%  %.1f s",
                     std::string(filled, '#').c_str(), std::string(40 - filled, '.').c_str(),
                     percent, t);
        if (fraction >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
        shown_ = true;
    }
    bool shown() const { return shown_; }

private:
    using clock = std::chrono::steady_clock;
    bool on_, forced_;
    bool shown_ = false;
    int last_ = -1;
    clock::time_point start_ = clock::now();
};

struct render_args {
    std::string scene;
    std::string backend = "native";
    std::string out;
    int width = 0, height = 0;
    unsigned threads = 0;
    bool progress = false;
    bool marched = false;
    bool any_grid_path = false;
};

int run_render(const render_args& a) {
    const std::string ext = std::filesystem::path(a.out).extension().string();
    if (ext != ".png" && ext != ".pfm")
        throw std::runtime_error("-o " + a.out +
                                 ": the output must end in .png (tonemapped sRGB) or .pfm "
                                 "(linear radiance)");
    brume::io::check_writable(a.out);
    scenes::scene s = scene_io::load_scene(a.scene, {a.any_grid_path});
    if (a.width > 0) s.image.width = a.width;
    if (a.height > 0) s.image.height = a.height;
    scenes::validate(s);  // the --width / --height limits, as the file's
    const scenes::form f = a.marched ? scenes::form::marched : scenes::form::closed;
    const auto t0 = std::chrono::steady_clock::now();
    render::image img;
    if (a.backend == "native") {
        progress_bar bar(a.progress);
        img = render::render_scene_native(
            s, a.threads, [&](double f_) { bar(f_); }, f);
    } else {
        const render::scene_program p = render::scene_shaders(s, f);
        gpu::session_options so;
        so.vulkan = a.backend == "vulkan";
        so.gles = !so.vulkan;
        gpu::session gpus(so);
        const gpu::gpu_path path = so.vulkan ? gpu::gpu_path::vulkan : gpu::gpu_path::gles;
        if (const gpu::error* e = gpus.failure(path)) throw *e;
        img = so.vulkan ? render::run_scene_vulkan(*gpus.vulkan(), p, s)
                        : render::run_scene_gles(*gpus.gles(), p, s);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t k = 0; k < img.rgba.size(); ++k)
        if (!std::isfinite(img.rgba[k]))
            throw std::runtime_error(
                "the " + a.backend + " render produced a non-finite value at pixel " +
                std::to_string(k / 4 % std::size_t(img.width)) + ", " +
                std::to_string(k / 4 / std::size_t(img.width)) + "; nothing written");
    render::tonemap t;
    t.sky = glm::vec3(0.0f);  // the scene's background is in the image already
    t.exposure = 1.0f;
    emit(a.out, ext == ".png" ? render::encode_png(img, t) : render::encode_pfm_radiance(img));
    std::fprintf(stderr, "brume render: %s %dx%d on %s in %.3f s -> %s\n", a.scene.c_str(),
                 img.width, img.height, a.backend.c_str(), seconds, a.out.c_str());
    return 0;
}

}  // namespace

int run_glsl_scene(const glsl_scene_args& a) {
    const scenes::scene s = scene_io::load_scene(a.scene, {a.any_grid_path});
    const render::webgl2_program p = render::scene_webgl2(s);
    std::string text;
    if (a.fragment_only) {
        text = p.fragment;
    } else {
        text = "// ---- vertex shader ----\n" + p.vertex + "// ---- fragment shader ----\n" +
               uniform_comment(p.uniforms) + p.fragment;
    }
    emit(a.out, text);
    return 0;
}

int run_spirv_scene(const std::string& scene, const std::string& out, bool any_grid_path) {
    const scenes::scene s = scene_io::load_scene(scene, {any_grid_path});
    const render::scene_program p = render::scene_shaders(s);  // compiled and validated
    emit(out, codegen::spirv_bytes(p.shaders.spirv));
    return 0;
}

render_command add_render(CLI::App& app) {
    auto a = std::make_shared<render_args>();
    CLI::App* c = app.add_subcommand(
        "render", "render a scene file natively or on the GPU path to a PNG or PFM file");
    c->add_option("scene", a->scene, "the scene file (docs/scenes.md)")
        ->required()
        ->check(non_empty_path);
    c->add_option("-b,--backend", a->backend, "native (all cores), vulkan or gles (default native)")
        ->check(CLI::IsMember({"native", "vulkan", "gles"}));
    c->add_option("-o,--output", a->out, "output file: .png (tonemapped sRGB) or .pfm (linear)")
        ->required()
        ->check(non_empty_path);
    c->add_option("--width", a->width, "image width in pixels (default: the scene's)")
        ->check(brume::tools::integer_in(1, scenes::max_image_size));
    c->add_option("--height", a->height, "image height in pixels (default: the scene's)")
        ->check(brume::tools::integer_in(1, scenes::max_image_size));
    c->add_option("--threads", a->threads, "native threads (default 0: every core)")
        ->check(brume::tools::integer_in(0, 1024));
    c->add_flag("--progress", a->progress,
                "show the progress bar even when stderr is not a terminal");
    add_any_grid_path_flag(c, a->any_grid_path);
    c->add_flag("--marched", a->marched,
                "march every medium (no closed forms): the reference the closed forms match");
    return {c, [a] { return run_render(*a); }};
}

}  // namespace brume::tools
