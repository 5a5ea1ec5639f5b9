// brume/codegen/generate.hpp - what the `brume` tool produces: the snippet library, the
// per-kernel SPIR-V modules, shaders/README.md, and their validation.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "emit.hpp"
#include "ir.hpp"
#include "shader_interface.hpp"
#include "shader_tools.hpp"

namespace brume::codegen {

/// The snippet library for some kernels (all when `kernels` is empty), traced into one module.
struct Library {
    std::unique_ptr<Module> module;
    std::vector<std::string> kernels;  ///< kernel names, library order
    std::vector<std::uint32_t> roots;  ///< their functions (module ids)
    std::string glsl;                  ///< shaders/brume.glsl (or the --kernel subset)
};

/// Traces and emits; throws Error naming the valid kernels for an unknown name. `header`
/// replaces brume.glsl's heading comment (a project's snippet set, embed.hpp).
Library build_library(const std::vector<std::string>& kernels = {},
                      const std::vector<std::string>& header = {});

/// `#define BRUME_HAS_<NAME>` for every external function the library's kernels call: the
/// lines that bring every guarded kernel of the whole library in (emit.hpp, guard_externals).
std::vector<std::string> extern_guard_defines(const Library& lib);

/// A complete shader around the snippet that calls every function once, with stub
/// definitions of the external functions: `#version 300 es` fragment, or `#version 450`
/// compute. Used to validate the snippet in each dialect.
std::string es_validation_shader(const Library& lib);
std::string vulkan_validation_shader(const Library& lib);

/// glslang checks of the snippet as GLSL ES 3.00 and as Vulkan GLSL (compiled to SPIR-V and
/// validated). `what` names the failing dialect.
shader_tools::Check validate_library(const Library& lib, std::string* what = nullptr);

/// One kernel behind a compute entry point (see shaders/README.md for the buffer layout) and
/// behind a GLSL ES 3.00 fragment shader, each with its interface.
struct KernelModule {
    std::string kernel;
    EmittedShader compute;             ///< Vulkan GLSL source and its interface
    std::vector<std::uint32_t> spirv;  ///< validated SPIR-V, entry point named after the kernel
    EmittedShader es_fragment;         ///< GLSL ES 3.00 fragment shader and its interface
    std::vector<std::string> externs;  ///< external functions defined by reference media
};

/// Vulkan GLSL compute shader and GLSL ES 3.00 fragment shader for one kernel (external
/// functions defined by codegen/include/brume/codegen/reference_media.hpp).
std::string kernel_compute_glsl(const std::string& kernel);
std::string kernel_es_fragment_glsl(const std::string& kernel);

/// Compiles and validates; throws Error with glslang's / SPIRV-Tools' log on failure.
/// shaders/ uses the default layout; another one changes only the module's interface.
KernelModule build_kernel_module(const std::string& kernel, const ComputeLayout& layout = {});

/// The same module with the kernel called `calls` (>= 1) times per invocation in a dependent
/// chain (trace_kernel's `calls`): the same interface, for measuring the cost of one call as
/// the difference between two call counts (brume report --kernels). calls = 1 is
/// build_kernel_module.
KernelModule build_cost_module(const std::string& kernel, int calls,
                               const ComputeLayout& layout = {});

/// One SPIR-V module with a compute entry point per kernel (all when empty): the kernel's own
/// module for one kernel, the modules linked (spvtools::Link) for several. Validated.
std::vector<std::uint32_t> build_spirv(const std::vector<std::string>& kernels);

/// Every generated file under shaders/, as path (relative to shaders/) and bytes.
struct GeneratedFile {
    std::string path;
    std::string bytes;
};
struct Generated {
    std::vector<GeneratedFile> files;
    std::vector<std::pair<std::string, double>> timings;  ///< step, seconds
};
/// Traces, emits, validates every output and renders shaders/README.md. Throws Error.
Generated generate_shaders();

/// shaders/README.md for the library and the kernel modules.
std::string shaders_readme(const Library& lib, const std::vector<KernelModule>& modules);

/// SPIR-V words as bytes (little endian, as .spv files are stored).
std::string spirv_bytes(const std::vector<std::uint32_t>& words);

/// The command that regenerates shaders/ (printed by the up-to-date check).
inline constexpr const char* regenerate_command =
    "cmake --preset release && cmake --build --preset release --target brume_cli && "
    "build/release/tools/brume generate --out-dir shaders";

}  // namespace brume::codegen
