// brume/codegen/emit.hpp - GLSL text from the IR.
//
// One statement emitter serves every output: a traced function becomes a GLSL function
// `brume_<name>` whose parameters carry the kernel's names; inside it, a node used once in
// its own region is written inline, every other node gets a temporary t0, t1, ... numbered in
// node order, loop-carried variables are s0, s1, ..., loop counters i, j, k. A loop becomes
//     float s0 = <init>; ...
//     for (int i = 0; i < <count>; ++i) { <body>; s0 = <next>; ...; if (!<active>) break; }
// with every next value computed from the previous iteration's variables (a next value that
// would read a variable already reassigned is first copied to a temporary). The text is a
// function of the IR alone, so the same kernels give byte-identical output on every run.
//
// Outputs:
//   emit_library        the snippet: tables, prototypes of external functions, functions;
//                       no #version, precision, uniforms or main (valid in GLSL ES 3.00 and
//                       in #version 450, pasted after the user's own header)
//   emit_compute_shader Vulkan GLSL (#version 450) compute shader around an entry function,
//                       with the buffer layout documented in shaders/README.md
//   emit_es_fragment_shader  GLSL ES 3.00 fragment shader around an entry function, reading
//                       inputs from RGBA32F textures and writing RGBA32F render targets
// Every shader entry comes back with its interface (shader_interface.hpp): the bindings,
// names, offsets and workgroup size the text declares, for the runtime to bind.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ir.hpp"
#include "shader_interface.hpp"

namespace brume::codegen {

/// Shortest round-trip decimal for a float (std::to_chars), always with '.' or an exponent,
/// independent of the locale: 0.5 -> "0.5", 3 -> "3.0", 1e20 -> "1e+20". Non-finite values
/// have no GLSL literal; the emitter writes them as uintBitsToFloat(bits).
std::string format_float(float v);

struct LibraryOptions {
    /// Lines written as `// ` comments at the top of the text.
    std::vector<std::string> header;
    /// Comment lines written before the function `brume_<name>` (key: name).
    std::map<std::string, std::vector<std::string>> docs;
    /// Comment lines written before the prototypes of external functions.
    std::vector<std::string> externs_header;
    /// Comment lines written before the prototype of the external function `brume_<name>`.
    std::map<std::string, std::vector<std::string>> extern_docs;
    /// Wrap each function that reaches external functions in
    /// `#if defined(BRUME_HAS_<NAME>) && ...` / `#endif` (extern_guard_macro), so that the text
    /// links on drivers that resolve every call of every defined function, reached or not,
    /// when the user defines none of them; defining a macro and its function brings them in.
    bool guard_externals = false;
};

/// The macro a user defines, with the function brume_<name>, to include the guarded functions
/// that call it: BRUME_HAS_ + the name in upper case ("lut_entry" -> BRUME_HAS_LUT_ENTRY).
std::string extern_guard_macro(const std::string& extern_name);

/// The GLSL definition of one traced function (no comments).
std::string emit_function(const Module& m, const Function& fn);

/// The GLSL name of a function in `m` (brume_<name>, with a numeric suffix where two traced
/// functions would otherwise share name and parameter types).
std::string glsl_function_name(const Module& m, const Function& fn);

/// A GLSL expression of a port's type with every component zero (`vec3(0)`, and for a
/// struct its constructor of zeros), for validation shaders.
std::string glsl_zero_value(const Module& m, const Port& p);

/// GLSL statements for a validation or link-test `main`: call `fn` with zero arguments (its
/// out parameters and a struct result held in variables named `prefix`_k) and add every
/// scalar component of its results, as float, to the float variable `sum`, so that no part
/// of the function is dead code.
std::string glsl_call_with_zeros(const Module& m, const Function& fn, const std::string& sum,
                                 const std::string& prefix);

/// The snippet library for `roots` (function ids) and everything they call. Described
/// structs that the functions' interfaces use are declared first, each once, after the
/// structs it contains: `struct brume_ray { vec3 origin; vec3 direction; };`.
std::string emit_library(const Module& m, const std::vector<std::uint32_t>& roots,
                         const LibraryOptions& opts = {});

/// Buffer layout of a compute entry (see shaders/README.md).
struct ComputeLayout {
    std::uint32_t local_size_x = 64;
    std::uint32_t input_binding = 0;
    std::uint32_t output_binding = 1;
    std::uint32_t uniform_binding = 2;
    /// The first sampler's binding; the samplers the entry reaches take consecutive bindings
    /// in first-use order (ShaderInterface::samplers). Must lie above the other three.
    std::uint32_t first_sampler_binding = 3;
};

/// Vulkan GLSL compute shader for the entry function `entry`; external functions used are
/// defined by the module's definitions (extern_function::define), prototypes otherwise.
EmittedShader emit_compute_shader(const Module& m, const Function& entry,
                                  const ComputeLayout& layout = {},
                                  const std::vector<std::string>& header = {});

/// GLSL ES 3.00 fragment shader for `entry` (inputs from textures, outputs to render targets).
EmittedShader emit_es_fragment_shader(const Module& m, const Function& entry,
                                      const std::vector<std::string>& header = {});

// ---- Pixel entries: one invocation per pixel of a width x height image ----------------------
//
// A pixel entry is an Entry whose inputs are exactly four ints, in this order: the pixel's
// x and y (pixel (0, 0) first in memory, x fastest) and the image's width and height; its
// outputs are at most 4 floats in total (an int or bool output is converted as in the compute
// modules), stored as one vec4 per pixel, padded with 0.0. Both shaders compute the same
// image with the same memory order: pixel (x, y) is vec4 number y * width + x.

/// Layout of the Vulkan pixel compute shader:
///   layout(local_size_x, local_size_y): dispatch ceil(width / local_size_x) x
///       ceil(height / local_size_y) workgroups; x = gl_GlobalInvocationID.x, y = ...y;
///   push constants at offset 0: `int width; int height;` (8 bytes, std430);
///   set 0, binding `output_binding`: `writeonly buffer { vec4 brume_pixels[]; }` of at least
///       width * height vec4s; invocations outside the image, or beyond the buffer, write nothing.
///   module uniforms (when the entry reaches any): members of
///       `layout(std430, set = 0, binding = uniform_binding) readonly buffer BrumeUniforms`,
///       named as in the module, at the std430 byte offsets the interface's `uniforms` record
///       (the runtime binds storage buffers and push constants only, so uniforms travel in one).
///   set 0, bindings from `first_sampler_binding`: the samplers the entry reaches
///       (ShaderInterface::samplers).
struct PixelComputeLayout {
    std::uint32_t local_size_x = 8;
    std::uint32_t local_size_y = 8;
    std::uint32_t output_binding = 0;
    std::uint32_t uniform_binding = 1;
    /// The first sampler's binding (as ComputeLayout's); no sampler may take a buffer's
    /// binding (after the output and the uniforms' buffer).
    std::uint32_t first_sampler_binding = 2;
};

/// Vulkan GLSL (#version 450) compute shader for the pixel entry `entry` (see above). Throws
/// Error when `entry` is not a pixel entry or the two bindings coincide.
EmittedShader emit_pixel_compute_shader(const Module& m, const Function& entry,
                                        const PixelComputeLayout& layout = {},
                                        const std::vector<std::string>& header = {});

/// GLSL ES 3.00 fragment shader for the pixel entry `entry`, drawn over a width x height
/// RGBA32F target: x = int(gl_FragCoord.x), y = int(gl_FragCoord.y); `uniform int brume_width,
/// brume_height` carry the image size; `layout(location = 0) out vec4 brume_pixel`. GL's
/// read-back (glReadPixels) returns row gl_FragCoord.y = 0.5 first, so the floats read back are
/// in the same order as the Vulkan shader's buffer: pixel (x, y) at vec4 y * width + x, with
/// y = 0 the first row of the kernel's image (not flipped). Module uniforms are declared as
/// `uniform` by name. With `top_row_at_top`, y = height − 1 − int(gl_FragCoord.y) instead: on a
/// canvas or window (WebGL2), whose gl_FragCoord.y = 0.5 row is the bottom one, the image
/// appears the right way up.
EmittedShader emit_pixel_es_fragment_shader(const Module& m, const Function& entry,
                                            const std::vector<std::string>& header = {},
                                            bool top_row_at_top = false);

/// Functions the module defines for external declarations (extern_function::define), by name.
const Function* extern_definition(const Module& m, const std::string& name);

}  // namespace brume::codegen
