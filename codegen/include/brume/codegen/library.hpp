// brume/codegen/library.hpp - the registry of brume's public kernels as shader functions.
//
// Driven by the kernel descriptions (brume/kernel.hpp, the list brume::all_kernels): each
// kernel is traced as brume_<name> with the described parameter names and types, by its own
// call_function when the description makes it a function boundary, else wrapped here. Doc text
// is the kernel's `///` comment in its header; the external functions are those its trace
// calls. No formula and no per-kernel table is written here.
#pragma once

#include <string>
#include <vector>

#include "ir.hpp"

namespace brume::codegen {

struct KernelInfo {
    std::string name;                  ///< C++ name; the GLSL function is brume_<name>
    std::string header;                ///< where the kernel lives, e.g. "phase.hpp"
    std::vector<std::string> doc;      ///< its /// comment (brume.glsl and shaders/README.md)
    std::vector<std::string> externs;  ///< external functions it calls (without brume_)
    bool boundary = false;             ///< a function boundary inside other kernels
    std::vector<std::string> params;   ///< parameter names, in order
    std::vector<std::string> outputs;  ///< out parameter names after the return value
};

struct ExternInfo {
    std::string name;              ///< without brume_
    std::vector<std::string> doc;  ///< what the user's definition must compute
};

/// The C++ doc text of a described struct: the `///` comment in include/brume (embedded at
/// build time) that ends in the line `/// GLSL: struct brume_<name>`, and the header it is in.
/// Throws Error when the struct has no such comment.
struct StructDoc {
    std::string header;
    std::vector<std::string> lines;
};
StructDoc struct_doc(const std::string& name);

/// Every public kernel, in library order (brume::all_kernels).
const std::vector<KernelInfo>& kernels();
/// Every external function a kernel may call.
const std::vector<ExternInfo>& extern_functions();
const KernelInfo* find_kernel(const std::string& name);
/// "a, b, c" of all kernel names, for error messages.
std::string kernel_list();

struct TracedKernel {
    Function* function = nullptr;  ///< brume_<name>
    Function* entry = nullptr;     ///< main: reads the inputs, calls the function, writes outputs
};

/// Traces kernel `name` into `m` (throws Error for an unknown name). The entry's inputs and
/// outputs carry the function's parameter and output names (the return value is "result").
/// `calls` > 1: the entry calls the kernel that many times, each call's first input moved by
/// the previous call's outputs (a dependency chain, for cost measurement; build_cost_module).
TracedKernel trace_kernel(Module& m, const std::string& name, int calls = 1);

/// Calls the library kernel `name` (not a boundary kernel, which is called as itself) as
/// brume_<name>, traced into the current module once exactly as the registry traces it, on the
/// flattened traced arguments in the described parameter order; returns the result nodes.
std::vector<std::uint32_t> call_library_kernel(const std::string& name,
                                               const std::vector<std::uint32_t>& args);

/// Traces the reference definitions (reference_media.hpp) of the external functions `names`.
void define_reference_externs(Module& m, const std::vector<std::string>& names);

}  // namespace brume::codegen
