// scene_commands.hpp - the scene side of `brume`: glsl/spirv of a scene file, render.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace brume::tools {

struct glsl_scene_args {
    std::string scene;  ///< the scene file; empty: the kernel form of `brume glsl`
    bool fragment_only = false;
    std::string out = "-";
    bool any_grid_path = false;  ///< --allow-any-grid-path
};
/// `brume glsl SCENE.json`: the WebGL2 program (vertex + fragment shader), or the fragment
/// shader alone.
int run_glsl_scene(const glsl_scene_args& a);
/// `brume spirv SCENE.json -o F.spv`: the scene's compute module.
int run_spirv_scene(const std::string& scene, const std::string& out, bool any_grid_path = false);

/// Adds `brume render` to `app`; the returned function runs it once parsed.
struct render_command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
render_command add_render(CLI::App& app);

}  // namespace brume::tools
