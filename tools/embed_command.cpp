// embed_command.cpp - `brume embed`: what brume_add_shaders runs for scenes and brume's kernels.
//
//   brume embed --out-dir D --header H --namespace NS [--part] [--format glsl|spirv]...
//               [--scene SCENE.json]... [--set NAME --kernel K...]
//
// Per scene (named by its file's stem): <stem>.frag, the GLSL ES 3.00 pixel fragment shader
// (row 0 of the image is the first row glReadPixels returns, as brume render's GLES path), and
// <stem>.spv, the Vulkan pixel compute module; with --set, the snippet set <NAME>.glsl and the
// SPIR-V module <NAME>.spv of kernels K. Then the header H embedding them with their interfaces
// and the scene's uniform values (codegen/include/brume/codegen/embed.hpp). Every output is
// validated before anything is written; errors exit 2.
#include "embed_command.hpp"

#include <filesystem>
#include <memory>
#include <set>

#include <brume/codegen/embed.hpp>
#include <brume/codegen/library.hpp>
#include <brume/codegen/scene_shader.hpp>
#if defined(BRUME_HAVE_SCENES)
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>
#endif

#include "cli.hpp"

namespace brume::tools {

namespace {

namespace embed = brume::codegen::embed;

struct embed_args {
    std::string out_dir, header, ns, set;
    std::vector<std::string> formats, scenes, kernels;
    bool part = false;
};

#if defined(BRUME_HAVE_SCENES)
std::vector<embed::item> scene_items(const std::string& path,
                                     const std::vector<std::string>& formats) {
    const scenes::scene s = scene_io::load_scene(path);
    const render::scene_program p = render::scene_shaders(s);  // compiled and validated
    const std::string stem = std::filesystem::path(path).stem().string();
    std::vector<std::pair<std::string, std::vector<float>>> values;
    for (const codegen::scene_uniform_value& u : p.uniforms)
        values.emplace_back(u.uniform,
                            u.integer ? std::vector<float>{float(u.int_value)} : u.floats);
    auto with_size = [&](const codegen::ShaderInterface& i) {
        auto v = values;
        for (const auto& u : i.uniforms) {
            if (u.role == codegen::ShaderInterface::Role::image_width)
                v.emplace_back(u.name, std::vector<float>{float(s.image.width)});
            if (u.role == codegen::ShaderInterface::Role::image_height)
                v.emplace_back(u.name, std::vector<float>{float(s.image.height)});
        }
        for (const auto& c : i.push_constants) {
            if (c.role == codegen::ShaderInterface::Role::image_width)
                v.emplace_back(c.name, std::vector<float>{float(s.image.width)});
            if (c.role == codegen::ShaderInterface::Role::image_height)
                v.emplace_back(c.name, std::vector<float>{float(s.image.height)});
        }
        return v;
    };
    std::vector<embed::item> items;
    if (embed::has_format(formats, "glsl")) {
        embed::item it;
        it.name = stem;
        it.file = stem + ".frag";
        it.kind = "es_fragment";
        it.glsl = p.shaders.es_fragment.glsl;
        it.interface = p.shaders.es_fragment.interface;
        it.values = with_size(it.interface);
        items.push_back(std::move(it));
    }
    if (embed::has_format(formats, "spirv")) {
        embed::item it;
        it.name = stem;
        it.file = stem + ".spv";
        it.kind = "spirv_compute";
        it.spirv = p.shaders.spirv;
        it.interface = p.shaders.compute.interface;
        it.values = with_size(it.interface);
        items.push_back(std::move(it));
    }
    return items;
}
#endif

int run_embed(const embed_args& a) {
    std::vector<std::string> formats = a.formats;
    if (formats.empty()) formats = {"glsl", "spirv"};
    embed::check_formats(formats);
    if (a.scenes.empty() && a.set.empty())
        throw codegen::Error("nothing to embed: give --scene FILE or --set NAME --kernel K");
    if (!a.kernels.empty() && a.set.empty()) throw codegen::Error("--kernel needs --set NAME");
    std::vector<embed::item> items;
#if defined(BRUME_HAVE_SCENES)
    for (const std::string& s : a.scenes)
        for (embed::item& it : scene_items(s, formats)) items.push_back(std::move(it));
#else
    if (!a.scenes.empty())
        throw codegen::Error("this brume was built without scene files (BRUME_BUILD_SCENE=OFF)");
#endif
    if (!a.set.empty()) {
        if (a.kernels.empty())
            throw codegen::Error("--set " + a.set +
                                 " names no --kernel; valid kernels: " + codegen::kernel_list());
        for (embed::item& it : embed::kernel_set(a.set, a.kernels, formats))
            items.push_back(std::move(it));
    }
    embed::write_outputs(a.out_dir, a.header, a.ns, items, a.part);
    return 0;
}

}  // namespace

embed_command add_embed(CLI::App& app) {
    auto a = std::make_shared<embed_args>();
    CLI::App* c = app.add_subcommand(
        "embed",
        "shader files and a C++ header embedding them with their interfaces (what "
        "brume_add_shaders runs; docs/codegen.md)");
    c->add_option("--out-dir", a->out_dir, "directory of the shader files")
        ->required()
        ->check(non_empty_path);
    c->add_option("--header", a->header, "the header to write")->required()->check(non_empty_path);
    c->add_option("--namespace", a->ns, "C++ namespace of the header's definitions")->required();
    c->add_option("--format", a->formats, "glsl and/or spirv (repeatable; default both)")
        ->delimiter(',')
        ->check(CLI::IsMember({"glsl", "spirv"}));
    c->add_option("--scene", a->scenes, "a scene file (repeatable): <stem>.frag and <stem>.spv")
        ->check(non_empty_path);
    c->add_flag("--part", a->part, "leave out `all` (brume_add_shaders' header defines it)");
    c->add_option("--set", a->set, "name of the snippet set of the --kernel kernels");
    c->add_option("-k,--kernel", a->kernels, "a brume kernel of the set (repeatable)")
        ->delimiter(',');
    return {c, [a] { return run_embed(*a); }};
}

}  // namespace brume::tools
