// brume/codegen/shader_tools.hpp - in-process validation and compilation of emitted shaders.
//
// Wraps the glslang library (GLSL front end and SPIR-V back end) and SPIRV-Tools (validator,
// linker). Only src/glslang_backend.cpp includes their headers. glslang::InitializeProcess
// runs once per process, on first use or through initialize().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace brume::codegen::shader_tools {

enum class Stage { Vertex, Fragment, Compute };

struct Check {
    bool ok = false;
    std::string log;  ///< glslang's or SPIRV-Tools' messages (empty when clean)
};

/// Runs glslang::InitializeProcess once for the process; returns the seconds this call spent
/// doing so (0 when it had already run).
double initialize();

/// Parses and links a complete GLSL ES shader (its #version line, e.g. 300 es) with glslang's
/// front end, as an OpenGL ES driver would.
Check check_glsl_es(const std::string& source, Stage stage);

/// Parses and links a complete Vulkan GLSL shader (#version 450) with Vulkan rules.
Check check_vulkan_glsl(const std::string& source, Stage stage);

/// Compiles Vulkan GLSL to SPIR-V 1.0 for Vulkan 1.0; the entry point `main` is renamed to
/// `entry_point`. Returns false (and the log) on error.
bool compile_spirv(const std::string& source, Stage stage, const std::string& entry_point,
                   std::vector<std::uint32_t>& words, std::string& log);

/// SPIRV-Tools validator (spvtools::SpirvTools::Validate) for the Vulkan 1.0 environment.
Check validate_spirv(const std::vector<std::uint32_t>& words);

/// Links modules into one (spvtools::Link); each keeps its entry points.
bool link_spirv(const std::vector<std::vector<std::uint32_t>>& modules,
                std::vector<std::uint32_t>& out, std::string& log);

/// spirv-opt -O in process: SPIRV-Tools' performance passes (spvtools::Optimizer::
/// RegisterPerformancePasses, what `spirv-opt -O` runs). Returns false (and the log) on error.
bool optimize_spirv(const std::vector<std::uint32_t>& words, std::vector<std::uint32_t>& out,
                    std::string& log);

/// Instructions of a SPIR-V module (after the 5-word header; each instruction's first word
/// holds its word count in the upper 16 bits).
std::size_t instruction_count(const std::vector<std::uint32_t>& words);

/// SPIRV-Tools disassembly (for diagnostics and tests).
std::string disassemble(const std::vector<std::uint32_t>& words);

/// Entry point names of a SPIR-V module (OpEntryPoint), in order.
std::vector<std::string> entry_points(const std::vector<std::uint32_t>& words);

}  // namespace brume::codegen::shader_tools
