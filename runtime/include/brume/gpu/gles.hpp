// brume::gpu::gles_context: run a GLSL ES 3.00 fragment shader over a W x H RGBA32F target
// through EGL + OpenGL ES 3, and read the floats back.
//
//     brume::gpu::gles_context gl;                    // EGL display + ES 3 context, once
//     brume::gpu::fragment_job job;
//     job.source = "#version 300 es\n...";            // the whole shader, caller's #version
//     job.width = 64; job.height = 32;
//     job.textures = {{"u_input", 64, 32, texels}};   // RGBA32F, read with texelFetch
//     brume::gpu::texture_image grid;                  // a sampled 3D texture (image.hpp)
//     grid.width = grid.height = grid.depth = 32;
//     grid.format = brume::gpu::texel_format::r16f;    // floats, halved on upload
//     grid.filter = brume::gpu::texel_filter::linear;
//     grid.floats = density;                          // 32 * 32 * 32 floats, x fastest
//     job.sampled = {{"u_grid", grid}};                // uniform highp sampler3D u_grid;
//     job.uniforms = {{"u_scale", 2.0f}, {"u_offset", std::array{1.0f, 2.0f}}};
//     std::vector<float> rgba = gl.run(job);          // width * height * 4 floats
//
// Platform. BRUME_EGL_PLATFORM (or gles_options::platform, which wins) is one of
//   surfaceless  EGL_MESA_platform_surfaceless (Mesa: llvmpipe, or the GPU Mesa drives),
//   device       EGL_EXT_platform_device on the first hardware EGL device (NVIDIA, Mesa DRM),
//   default      eglGetDisplay(EGL_DEFAULT_DISPLAY),
//   auto         (the default) device if a hardware EGL device exists, else surfaceless,
//                else any EGL device, else default; the first that initialises wins.
// A forced platform that is missing or fails to initialise is error::kind::not_found; no
// display at all on `auto` is error::kind::unavailable. No EGL surface is used when the
// display has EGL_KHR_surfaceless_context (a 1x1 pbuffer otherwise).
//
// Shader interface:
//   * the vertex shader is the runtime's: one triangle covering the viewport, no varyings, so
//     the fragment shader reads its pixel from gl_FragCoord (pixel centres: x + 0.5, y + 0.5);
//   * fragment_job::targets `out vec4`s at locations 0..targets-1 (declare
//     `layout(location = i) out vec4 colour_i;`, or a single output when targets = 1), each
//     written to its own RGBA32F colour buffer; at most min(GL_MAX_DRAW_BUFFERS,
//     GL_MAX_COLOR_ATTACHMENTS), 4 or more on every ES 3 device. Needs EXT_color_buffer_float
//     (core in ES 3.2). Without it run() throws error::kind::unsupported;
//   * each texture is an RGBA32F 2D texture with NEAREST filtering and no mipmaps, bound to the
//     `uniform highp sampler2D <name>;` given; read it with texelFetch(name, ivec2(x, y), 0).
//     Texel (x, y) is rgba[(y * width + x) * 4 + c] of the uploaded data;
//   * each sampled texture (image.hpp: format, filter, 1D/2D/3D) is bound to the
//     `uniform highp sampler2D <name>;` (1D and 2D; a 1D image is a 2D texture of height 1,
//     read at t = 0.5 or texelFetch row 0) or `uniform highp sampler3D <name>;` (3D) given.
//     Clamp-to-edge on every axis, one mip level, uploaded with GL_UNPACK_ALIGNMENT 1. Linear
//     filtering of r32f/rgb32f/rgba32f needs OES_texture_float_linear (gles_info::float_linear;
//     not core in GLSL ES 3.00 / WebGL2) and is refused with error::kind::unsupported without
//     it, or always with gles_options::allow_float_linear = false. r8 and r16f filter in core.
//     Units: textures on 0..T-1 in job order, then sampled textures on T..T+S-1;
//   * uniforms are set by name with the type the shader declares (float, int, uint, bool, and
//     their 2/3/4-vectors; an array element as "name[2]"). A value of the wrong type is refused.
// With `strict` (the default) every active sampler must get a texture, every active uniform a
// value, and every given name must be an active uniform of the program: the compiler removes
// unused uniforms, so a name it does not know is either a typo or dead code. `strict = false`
// ignores names that are not active and sets every uniform the job leaves out to 0 (an unset
// sampler reads a unit with no texture: (0, 0, 0, 1)), whatever an earlier run set.
//
// Output: rgba[((t * height + y) * width + x) * 4 + c] is channel c of target t at the pixel
// whose gl_FragCoord is (x + 0.5, y + 0.5), i.e. row 0 is the bottom row in GL's convention,
// as glReadPixels returns; the targets follow one another.
//
// Compile and link failures throw gpu::shader_error carrying the driver's info log and the
// line numbers it names, quoted from the source in what().
//
// Threads: EGL makes a context current per thread; run() makes this one current on the calling
// thread. Calls are serialised, but use one context from one thread at a time in practice.
// Linked programs are cached per context by source text.
// The EGL display is initialised once per process and never terminated (Mesa's eglTerminate
// unloads its driver and leaks on the way); each context is destroyed with its gles_context.
#pragma once

#include <brume/gpu/device_time.hpp>
#include <brume/gpu/error.hpp>
#include <brume/gpu/image.hpp>

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace brume::gpu {

struct gles_info {
    std::string platform;             // "surfaceless", "device" or "default"
    std::string egl_device;           // the EGL device's DRM node or "software", for "device"
    std::string egl_vendor;           // eglQueryString(EGL_VENDOR)
    std::string egl_version;          // eglQueryString(EGL_VERSION)
    std::string vendor;               // GL_VENDOR
    std::string renderer;             // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version;              // GL_VERSION, e.g. "OpenGL ES 3.2 Mesa 22.3.6"
    std::string glsl_version;         // GL_SHADING_LANGUAGE_VERSION
    bool color_buffer_float = false;  // RGBA32F is colour-renderable (extension or ES 3.2)
    bool float_linear = false;        // OES_texture_float_linear: 32-bit float textures filter
    bool timer_query = false;         // run() times its draw with EXT_disjoint_timer_query
};

struct gles_options {
    // "" (the default): use BRUME_EGL_PLATFORM when set and non-empty, else "auto".
    std::string platform;
    // false: refuse linear filtering of 32-bit float textures even where the context has
    // OES_texture_float_linear, as a core GLSL ES 3.00 / WebGL2 context would.
    bool allow_float_linear = true;
    // Time each draw with a GL_TIME_ELAPSED_EXT query where the context has
    // EXT_disjoint_timer_query (fragment_stats::gpu_s). false: never.
    bool timer_queries = true;
};

// An RGBA32F input texture: `rgba` holds width * height * 4 floats, row by row from y = 0.
struct texture {
    std::string sampler;  // the sampler2D uniform's name in the shader
    int width = 0;
    int height = 0;
    std::span<const float> rgba;
};

// A sampled 1D/2D/3D texture (image.hpp) bound to the sampler2D or sampler3D `sampler`.
struct sampled_texture {
    std::string sampler;
    texture_image image;
};

using uniform_value =
    std::variant<float, std::array<float, 2>, std::array<float, 3>, std::array<float, 4>,  //
                 int, std::array<int, 2>, std::array<int, 3>, std::array<int, 4>,          //
                 unsigned, std::array<unsigned, 2>, std::array<unsigned, 3>,
                 std::array<unsigned, 4>, bool>;

struct uniform {
    std::string name;
    uniform_value value;
};

struct fragment_job {
    std::string source;  // the complete GLSL ES 3.00 fragment shader, "#version 300 es" first
    int width = 0;
    int height = 0;
    std::vector<texture> textures;         // RGBA32F 2D, nearest, units 0..T-1
    std::vector<sampled_texture> sampled;  // any format and filter, units T..T+S-1
    std::vector<uniform> uniforms;
    bool strict = true;
    int targets = 1;  // render targets (locations 0..targets-1)
};

// Seconds of one run()'s draw.
struct fragment_stats {
    // Wall time from the draw call until glFinish returns (the draw done, before the
    // read-back).
    double finish_s = 0;
    // The draw's GL_TIME_ELAPSED_EXT query where it is plausible (brume/gpu/device_time.hpp:
    // not above finish_s, not zero); NaN without a timer query (gles_info::timer_query), when
    // the GPU reported a disjoint event (GL_GPU_DISJOINT_EXT) during it, or when implausible.
    double gpu_s = std::numeric_limits<double>::quiet_NaN();
    // The query's answer as the driver gave it (NaN: no query, or a disjoint event) and the
    // verdict on it; timing_method(gpu_verdict, device_clock::gles_timer_query) names the
    // method of the time to use.
    double gpu_query_s = std::numeric_limits<double>::quiet_NaN();
    device_time_verdict gpu_verdict = device_time_verdict::absent;
};

class gles_context {
public:
    explicit gles_context(const gles_options& options = {});
    ~gles_context();
    gles_context(gles_context&&) noexcept;
    gles_context& operator=(gles_context&&) noexcept;
    gles_context(const gles_context&) = delete;
    gles_context& operator=(const gles_context&) = delete;

    const gles_info& info() const noexcept;

    // Renders and returns targets * width * height * 4 floats (layout above).
    std::vector<float> run(const fragment_job& job);
    // The same into caller memory of exactly targets * width * height * 4 floats.
    fragment_stats run(const fragment_job& job, std::span<float> rgba);

private:
    struct impl;
    std::unique_ptr<impl> impl_;
};

}  // namespace brume::gpu
