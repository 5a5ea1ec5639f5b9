// brume/codegen/scene_shader.hpp - a scene's pixel entry, traced from brume/scene_render.hpp.
//
// trace_scene traces brume::scenes::render_scene_pixel with F = Float for one scene: the
// scene's choices are made while tracing (an isotropic scene traces no Henyey–Greenstein call,
// a scene without emission no blackbody table, without a sun no shadow loop), each tweakable
// path becomes a module uniform named scene_uniform_name(path), every other value a literal.
// The entry is a pixel entry (emit.hpp): inputs x, y, width, height; output "pixel" =
// (radiance + transmittance·background, transmittance).
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <brume/scene.hpp>
#include <brume/scene_render.hpp>

#include "ir.hpp"

namespace brume::codegen {

/// The uniform that carries the tweakable value at `path`: "brume_" + the path with '.'
/// replaced by '_' ("medium.scale_height" -> "brume_medium_scale_height"). Paths come from
/// scenes::tweakable_paths, so the name is a valid GLSL identifier built from fixed text.
std::string scene_uniform_name(const std::string& path);

/// One value a uniform receives: the scene's value at `path`, `width` floats (an int for
/// integer paths).
struct scene_uniform_value {
    std::string path;
    std::string uniform;
    bool integer = false;
    int int_value = 0;
    std::vector<float> floats;  ///< 1 or 3 components (empty for integers)
};

/// The uniform values of the scene's tweakables, in path order.
std::vector<scene_uniform_value> scene_uniform_values(const scenes::scene& s);

/// The name of the density grid's sampler in a scene shader (a 3D texture of one channel).
inline constexpr const char* scene_grid_sampler = "brume_density";
/// The emission table's sampler: a 2D RGBA32F texture of lut_size × 1 texels, entry k of
/// scenes::emission_table at texel (k, 0) (alpha unused), read with texelFetch.
inline constexpr const char* scene_emission_sampler = "brume_emission";

/// The factor a linear_r8 grid's texels are scaled by: the largest density (1 when all are
/// 0), so that the bytes round(255·ρ/max) span the range; the shader multiplies it back.
float r8_grid_scale(const scenes::density_grid& g);

/// Traces the pixel entry "render_scene" of `s` into `m` (a validated scene) and returns it.
/// Emission reads its table from scene_emission_sampler. A grid medium is read from the 3D sampler scene_grid_sampler: texelFetch and
/// brume::sample_grid_exact for grid_filter::exact (bind an R32F texture), the hardware filter
/// (brume::sample_grid_filtered, times r8_grid_scale for r8) for the others.
/// Throws Error for what the GPU path cannot express.
Function& trace_scene(Module& m, const scenes::scene& s, scenes::form f = scenes::form::closed);

/// The general shader (scenes::render_pixel with uniform switches, marched with brume's
/// integrator: scenes::pixel_method{form::marched, integrator::brume}): the pixel entry "render_general" with
/// every scene value a uniform (scene_uniform_name of its path) and every choice a uniform
/// switch ("switch.medium" -> brume_switch_medium, booleans as int 0 / 1); a grid and the
/// emission table are its textures. `s` supplies the uniforms' values and decides whether the
/// two samplers are declared (a scene without a grid or emission binds no texture for them).
/// An angle's tangent of half is its own uniform there, computed by the host ("camera.fov_y"
/// -> "camera.tan_half_fov_y", tan_half_angle_path), so the general shader takes no tan() the
/// native render does not.
Function& trace_general_scene(Module& m, const scenes::scene& s);
/// "a.b.angle" -> "a.b.tan_half_angle": the general shader's uniform of an angle's tangent.
std::string tan_half_angle_path(const std::string& path);
/// The values of every uniform of the general shader for `s`, in path order.
std::vector<scene_uniform_value> general_uniform_values(const scenes::scene& s);

/// What a traced entry holds, from its IR after dead-code elimination (not from the text):
/// the functions it reaches, its live loops (the entry's and its callees'), the constant
/// tables, uniforms and samplers it reads and its live node count.
struct ir_summary {
    std::set<std::string> functions;  ///< names of the reachable traced functions
    std::size_t loops = 0;
    std::size_t tables = 0;
    std::set<std::string> uniforms;
    std::set<std::string> samplers;  ///< textures it reads
    std::size_t nodes = 0;
};
ir_summary summarize(const Module& m, const Function& entry);

}  // namespace brume::codegen
