// brume/render/scene_renderer.hpp - a brume::scene rendered natively, on Vulkan and on GLES.
//
// All three evaluate brume::scenes::render_pixel (brume/scene_render.hpp): natively in
// float, on the GPU as the pixel shaders traced from it for this one scene
// (codegen/include/brume/codegen/scene_shader.hpp), holding only the code the scene needs;
// tweakable values are uniforms (a readonly storage buffer on Vulkan, default-block uniforms
// on GLES) set from the scene, every other value is a literal.
//
// Images hold (radiance + transmittance·background, transmittance) per pixel, top row first
// (image.hpp); write them with tonemap{.sky = {0, 0, 0}}, the background being in already.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <brume/codegen/scene_shader.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>
#include <brume/scene.hpp>
#include <brume/scene_render.hpp>

#include "image.hpp"
#include "pixel_shaders.hpp"

namespace brume::render {

/// Called with the fraction of rows done (0 < f ≤ 1), from the rendering threads, serialised.
using progress_callback = std::function<void(double fraction)>;

/// Native float render of `s` at s.image's size, rows over `threads` threads (0 = all cores).
image render_scene_native(const scenes::scene& s, unsigned threads = 0,
                          const progress_callback& progress = {},
                          scenes::form f = scenes::form::closed);

/// The exact image where the scene has one: a homogeneous box (its single scattering, sky
/// light, emission and transmittance in closed form) evaluated in double; nullopt otherwise.
std::optional<image> render_scene_exact(const scenes::scene& s, unsigned threads = 0);

/// The pixels of `s` in double: its values bound as literals, the emission table widened to
/// double, a grid's densities widened to double and read exactly (voxel 0 of a one-voxel grid
/// without one). What render_scene_double, the report's probes and the tests' references
/// evaluate. Holds a reference to `s`, which must outlive it.
class double_pixels {
public:
    explicit double_pixels(const scenes::scene& s);
    double_pixels(const double_pixels&) = delete;
    double_pixels& operator=(const double_pixels&) = delete;
    /// (radiance + transmittance·background, transmittance) of pixel (x, y) at s.image's size.
    glm::dvec4 operator()(int x, int y, scenes::form f = scenes::form::closed) const;

private:
    const scenes::scene& s_;
    scenes::scene_values<double> v_;
    std::vector<glm::vec3> table_;
    std::vector<double> voxels_;
    dense_grid_view<double> view_;
};

/// `s` rendered natively in double (double_pixels), stored as float: the converged reference
/// of `brume report`.
image render_scene_double(const scenes::scene& s, unsigned threads = 0,
                          scenes::form f = scenes::form::closed,
                          const progress_callback& progress = {});

/// The scene's pixel shaders (traced, emitted, compiled and validated) and its uniforms.
struct scene_program {
    pixel_shaders shaders;
    std::vector<codegen::scene_uniform_value> uniforms;
    /// GLES: every uniform given must be active. Off for the general shader, whose unused
    /// features' uniforms a driver may fold away (a zero table makes the emission dead code).
    bool strict_uniforms = true;
};
/// Throws codegen::Error when the scene cannot be traced or a shader fails validation.
scene_program scene_shaders(const scenes::scene& s, scenes::form f = scenes::form::closed,
                            const codegen::PixelComputeLayout& layout = {});

/// The general shader (codegen::trace_general_scene) with the uniform values of `s`: every
/// feature behind uniforms and switches, the baseline of the specialised shaders.
scene_program general_scene_shaders(const scenes::scene& s,
                                    const codegen::PixelComputeLayout& layout = {});

/// The textures a scene shader samples, in the order of iface.samplers, as both GPU paths
/// upload them: the grid in the format of its medium.filter (R32F floats, R16F from floats,
/// R8 bytes round(255·ρ / codegen::r8_grid_scale)), the emission table as RGBA32F
/// (lut_size × 1, alpha 1). The spans point into `s`, `bytes` and `table`, which must outlive
/// them. Throws codegen::Error for a sampler the scene does not provide.
std::vector<gpu::texture_image> scene_textures(const codegen::ShaderInterface& iface,
                                               const scenes::scene& s,
                                               std::vector<std::uint8_t>& bytes,
                                               std::vector<float>& table);

/// Runs the programs over s.image's pixels; `seconds` receives the GPU time when not null and
/// `method` how it was measured: Vulkan "timestamp" (the dispatch between two timestamp
/// queries, where vk.timestamps()) or "wall" (vkQueueSubmit to its fence); GLES "timer_query"
/// (GL_TIME_ELAPSED_EXT, where the context has EXT_disjoint_timer_query and no disjoint event
/// spoilt it) or "wall" (the draw call until glFinish returns); a device time that is not
/// plausible is replaced by the wall time, method "wall (... implausible: ...)"
/// (brume/gpu/device_time.hpp). Throws gpu::error.
image run_scene_vulkan(gpu::vulkan_context& vk, const scene_program& p, const scenes::scene& s,
                       double* seconds = nullptr, const char** method = nullptr);
image run_scene_gles(gpu::gles_context& gl, const scene_program& p, const scenes::scene& s,
                     double* seconds = nullptr, const char** method = nullptr);

/// A complete WebGL2 program: a GLSL ES 3.00 vertex shader drawing one full-screen triangle
/// and the scene's fragment shader, which on a canvas shows row 0 of the image at the top.
struct webgl2_program {
    std::string vertex;
    std::string fragment;
    /// The fragment shader's interface: the uniforms it reads (the image size and the scene's
    /// live tweakables) and its samplers, in declaration order.
    codegen::ShaderInterface interface;
    std::vector<codegen::scene_uniform_value> uniforms;
};
webgl2_program scene_webgl2(const scenes::scene& s);

}  // namespace brume::render
