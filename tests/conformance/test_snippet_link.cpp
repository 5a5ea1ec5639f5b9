// Every snippet the generator emits links on real drivers the way a user pastes it: after a
// `#version` and precision line, with definitions of exactly the external functions the user
// chose to provide, compiled and linked by Mesa's GLES (EGL, llvmpipe) and run by Vulkan
// (lavapipe). glslang prunes functions that main does not reach before it resolves calls; a
// driver's linker need not, so glslang alone missed a snippet that needed every external.
// Without a device the GPU cases exit 77 (CTest: Skipped) with the reason.
#include <doctest/doctest.h>

#include "gpu_test.hpp"  // tests/runtime

#include <type_traits>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "brume/codegen/passes.hpp"
#include "brume/codegen/shader_tools.hpp"

namespace cg = brume::codegen;

namespace {

// The GPU contexts: one gpu::session per path and process, a missing device a skip (77).
template <class Context>
Context& context() {
    if constexpr (std::is_same_v<Context, brume::gpu::gles_context>)
        return brume::gpu::test::gles();
    else
        return brume::gpu::test::vulkan();
}

/// What a user adds around the pasted snippet.
struct Paste {
    std::vector<std::string> defines;  ///< macros defined before the snippet
    std::vector<std::string> externs;  ///< external functions the user defines
    bool call_every_root = false;      ///< main calls every kernel present in the text (else none)
};

/// The user's definitions and the statements of main that add up what the calls return.
std::pair<std::string, std::string> user_code(const cg::Library& lib, const Paste& p) {
    const cg::Module& m = *lib.module;
    std::string defs, body = "    float sum = 0.0;\n";
    for (const std::string& name : p.externs)
        for (const cg::ExternDecl& d : m.externs)
            if (d.name == name) {
                defs += cg::glsl_type(d.result) + " brume_" + d.name + "(";
                for (std::size_t k = 0; k < d.params.size(); ++k)
                    defs += (k ? ", " : "") + cg::glsl_type(d.params[k].shape) + " a" +
                            std::to_string(k);
                defs += ") { return " + cg::glsl_type(d.result) + "(0.5); }\n";
                break;
            }
    if (p.call_every_root)
        for (std::uint32_t f : lib.roots) {
            // Every kernel that is in the text: those whose external functions the user
            // defines (the whole library leaves out the others behind their guards).
            bool present = true;
            for (std::uint32_t e : cg::module_uses(m, cg::reachable_functions(m, {f})).externs)
                present = present && std::find(p.externs.begin(), p.externs.end(),
                                               m.externs[e].name) != p.externs.end();
            if (!present) continue;
            body += cg::glsl_call_with_zeros(m, *m.functions[f], "sum", "o" + std::to_string(f));
        }
    return {defs, body};
}

std::string defines_text(const Paste& p) {
    std::string s;
    for (const std::string& d : p.defines) s += "#define " + d + "\n";
    return s;
}

std::string es_paste(const cg::Library& lib, const Paste& p) {
    auto [defs, body] = user_code(lib, p);
    return "#version 300 es\nprecision highp float;\nprecision highp int;\n" + defines_text(p) +
           lib.glsl + "\n" + defs + "layout(location = 0) out vec4 colour;\nvoid main() {\n" +
           body + "    colour = vec4(sum);\n}\n";
}

std::string vulkan_paste(const cg::Library& lib, const Paste& p) {
    auto [defs, body] = user_code(lib, p);
    return "#version 450\nlayout(local_size_x = 1) in;\n"
           "layout(std430, set = 0, binding = 0) writeonly buffer Out { float result[]; };\n" +
           defines_text(p) + lib.glsl + "\n" + defs + "void main() {\n" + body +
           "    result[0] = sum;\n    result[1] = 1.0;\n}\n";
}

/// Links and draws one pixel on GLES; throws gpu::shader_error when the driver refuses.
void link_gles(const std::string& source) {
    brume::gpu::fragment_job job;
    job.source = source;
    job.width = job.height = 1;
    (void)context<brume::gpu::gles_context>().run(job);
}

/// Compiles with glslang and runs one invocation on Vulkan.
void link_vulkan(const std::string& source) {
    std::vector<std::uint32_t> words;
    std::string log;
    REQUIRE_MESSAGE(cg::shader_tools::compile_spirv(source, cg::shader_tools::Stage::Compute,
                                                    "main", words, log),
                    log << source);
    std::vector<float> out(2, 0.0f);  // starts zero-filled on the device
    brume::gpu::compute_job job;
    job.spirv = words;
    job.buffers = {brume::gpu::out(out)};
    context<brume::gpu::vulkan_context>().run(job);
    CHECK(out[1] == 1.0f);  // the shader ran
}

/// The external functions the library's kernels call, by name.
std::vector<std::string> used_externs(const cg::Library& lib) {
    std::vector<std::string> names;
    const cg::Module& m = *lib.module;
    for (std::uint32_t e : cg::module_uses(m, cg::reachable_functions(m, lib.roots)).externs)
        names.push_back(m.externs[e].name);
    return names;
}

/// The guard macros of every external function the library calls.
std::vector<std::string> all_macros(const cg::Library& lib) {
    std::vector<std::string> macros;
    for (const std::string& e : used_externs(lib)) macros.push_back(cg::extern_guard_macro(e));
    return macros;
}

}  // namespace

TEST_CASE("the whole snippet links on GLES as pasted, with no external function defined") {
    const cg::Library lib = cg::build_library();
    REQUIRE(!used_externs(lib).empty());  // there is something to guard
    CHECK_NOTHROW(link_gles(es_paste(lib, {})));
    CHECK_NOTHROW(link_gles(es_paste(lib, {{}, {}, true})));  // main calling every kernel
}

TEST_CASE("the whole snippet links on GLES with each external function defined alone or all") {
    const cg::Library lib = cg::build_library();
    const std::vector<std::string> externs = used_externs(lib);
    for (const std::string& e : externs) {
        CAPTURE(e);
        CHECK_NOTHROW(link_gles(es_paste(lib, {{cg::extern_guard_macro(e)}, {e}, true})));
    }
    CHECK_NOTHROW(link_gles(es_paste(lib, {all_macros(lib), externs, true})));
}

TEST_CASE("a guard macro without its function is refused by the driver, naming the function") {
    // The defect the guards fix, shown by the driver itself: a defined kernel that calls an
    // undefined external function fails to link even though main never calls it.
    const cg::Library lib = cg::build_library();
    try {
        link_gles(es_paste(lib, {{cg::extern_guard_macro("lut_entry")}, {}, false}));
        FAIL("linked without brume_lut_entry");
    } catch (const brume::gpu::shader_error& e) {
        CHECK(e.log().find("brume_lut_entry") != std::string::npos);
    }
}

TEST_CASE("every kernel's own snippet links on GLES with the externals it declares") {
    for (const cg::KernelInfo& k : cg::kernels()) {
        CAPTURE(k.name);
        const cg::Library lib = cg::build_library({k.name});
        CHECK_NOTHROW(link_gles(es_paste(lib, {{}, used_externs(lib), false})));
        CHECK_NOTHROW(link_gles(es_paste(lib, {{}, used_externs(lib), true})));
    }
}

TEST_CASE("the whole snippet and every kernel's snippet run on Vulkan as pasted") {
    const cg::Library lib = cg::build_library();
    link_vulkan(vulkan_paste(lib, {}));
    link_vulkan(vulkan_paste(lib, {{}, {}, true}));
    link_vulkan(vulkan_paste(lib, {all_macros(lib), used_externs(lib), true}));
    for (const cg::KernelInfo& k : cg::kernels()) {
        CAPTURE(k.name);
        const cg::Library one = cg::build_library({k.name});
        link_vulkan(vulkan_paste(one, {{}, used_externs(one), true}));
    }
}
