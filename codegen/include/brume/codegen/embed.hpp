// brume/codegen/embed.hpp - the outputs of brume_add_shaders: shader files and the C++ header
// that embeds them with their interfaces (the types of brume/embedded_shader.hpp).
//
// Shared by `brume embed` (scenes and brume's kernels) and the generator program that
// brume_add_shaders builds for a user's own kernels (cmake/brume_shader_driver.cpp), so that
// both write the same header shape (docs/codegen.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shader_interface.hpp"

namespace brume::codegen::embed {

/// One generated file.
struct item {
    std::string name;  ///< scene stem, kernel name or set name
    std::string file;  ///< file name written next to the header: name + ".frag", ".spv", ...
    /// The brume::embedded::kind enumerator: "es_fragment", "spirv_compute", "snippet",
    /// "spirv_kernels".
    std::string kind;
    std::string glsl;                  ///< GLSL kinds
    std::vector<std::uint32_t> spirv;  ///< SPIR-V kinds
    ShaderInterface interface;         ///< empty for a snippet
    /// Values the uniforms start with (a scene's), by uniform name: up to 4 floats.
    std::vector<std::pair<std::string, std::vector<float>>> values;
};

/// The formats brume_add_shaders accepts: "glsl" and "spirv". Throws Error naming them for
/// any other.
void check_formats(const std::vector<std::string>& formats);
bool has_format(const std::vector<std::string>& formats, const std::string& f);

/// The generated header: `namespace <ns> { ... }` with one brume::embedded::shader per item,
/// named after the item's file ("cloud.frag" -> cloud_frag), and `all`. Throws Error for a
/// namespace that is not a C++ identifier path or two items whose names collide. A `part`
/// leaves `all` out (brume_add_shaders' header includes the parts and defines it).
std::string header(const std::string& ns, const std::vector<item>& items, bool part = false);

/// The file's bytes: GLSL text, or SPIR-V little-endian words.
std::string file_bytes(const item& it);

/// brume's library kernels `kernels` (none: the whole library) as a snippet set named `name`
/// (`<name>.glsl`, when formats has glsl) and one SPIR-V module with an entry point per
/// kernel (`<name>.spv`, when it has spirv), each validated. Kernels registered with
/// register_kernel count as library kernels; external definitions registered with
/// register_extern_definition are part of the snippet (a user density defines brume_density).
std::vector<item> kernel_set(const std::string& name, const std::vector<std::string>& kernels,
                             const std::vector<std::string>& formats);

/// A registered kernel whose description is a pixel entry (parameters int x, int y, int
/// width, int height; at most 4 floats out) as full shaders: `<kernel>.frag` (GLSL ES 3.00
/// pixel fragment shader) and `<kernel>.spv` (Vulkan pixel compute module), compiled and
/// validated. Its external functions must all have registered definitions (Error naming
/// those that do not).
std::vector<item> pixel_kernel(const std::string& kernel, const std::vector<std::string>& formats);

/// Whether a registered kernel's description is a pixel entry (see pixel_kernel).
bool is_pixel_kernel(const std::string& kernel);

/// The kernels registered after brume's own (a user's, register_kernel), in order.
std::vector<std::string> registered_user_kernels();

/// Writes every item's file into `out_dir` and the header to `header_path` (each replaced
/// whole: written to a temporary file, then renamed). Throws Error naming a file it cannot
/// write.
void write_outputs(const std::string& out_dir, const std::string& header_path,
                   const std::string& ns, const std::vector<item>& items, bool part = false);

/// The generator program that brume_add_shaders builds for a user's kernels
/// (cmake/brume_shader_driver.cpp calls it after registering them):
///   --out-dir D --header H --namespace NS [--part] [--format glsl|spirv]...
///   [--set NAME [--kernel K]...]   snippet set (and SPIR-V module) of brume kernels K and
///                                  every registered user kernel
///   [--entry E]...                 registered pixel kernel E as whole shaders
/// Errors go to stderr as "<argv[0]>: error: ..." with exit status 2.
int run_generator(int argc, const char* const* argv);

}  // namespace brume::codegen::embed
