// Every output is checked in-process: glslang for GLSL ES 3.00 and Vulkan GLSL, SPIRV-Tools
// for SPIR-V.
#include <doctest/doctest.h>

#include <sstream>

#include <brume/brume.hpp>

#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "brume/codegen/shader_tools.hpp"
#include "helpers.hpp"

using namespace codegen_test;
namespace st = brume::codegen::shader_tools;

TEST_CASE("the snippet library is valid GLSL ES 3.00 and compiles as Vulkan GLSL to valid SPIR-V") {
    const Library lib = build_library();
    const st::Check es = st::check_glsl_es(es_validation_shader(lib), st::Stage::Fragment);
    CHECK_MESSAGE(es.ok, es.log);
    std::vector<std::uint32_t> words;
    std::string log;
    REQUIRE_MESSAGE(
        st::compile_spirv(vulkan_validation_shader(lib), st::Stage::Compute, "main", words, log),
        log);
    const st::Check v = st::validate_spirv(words);
    CHECK_MESSAGE(v.ok, v.log);
    std::string what;
    CHECK(validate_library(lib, &what).ok);
}

TEST_CASE("the snippet has no #version, precision, uniforms or main") {
    const Library lib = build_library();
    std::string code;  // the text without // comments
    std::istringstream lines(lib.glsl);
    for (std::string line; std::getline(lines, line);)
        code += line.substr(0, line.find("//")) + "\n";
    CHECK(code.find("#version") == std::string::npos);
    CHECK(code.find("precision") == std::string::npos);
    CHECK(code.find("uniform") == std::string::npos);
    CHECK(code.find("main(") == std::string::npos);
    CHECK(code.find("layout") == std::string::npos);
    CHECK(code.find("\nin ") == std::string::npos);  // no stage inputs or outputs
    CHECK(code.find("\nout ") == std::string::npos);
}

TEST_CASE("every kernel's compute module is valid SPIR-V with an entry point named after it") {
    for (const KernelInfo& k : kernels()) {
        KernelModule km = build_kernel_module(k.name);  // throws on any glslang / spirv-val error
        CHECK(st::validate_spirv(km.spirv).ok);
        CHECK(st::entry_points(km.spirv) == std::vector<std::string>{k.name});
        CHECK(km.compute.glsl.rfind("#version 450\n", 0) == 0);
    }
}

TEST_CASE("every kernel's GLSL ES 3.00 fragment shader is valid") {
    for (const KernelInfo& k : kernels()) {
        const std::string text = kernel_es_fragment_glsl(k.name);
        CHECK(text.rfind("#version 300 es\n", 0) == 0);
        CHECK(text.find("precision highp float;") != std::string::npos);
        const st::Check c = st::check_glsl_es(text, st::Stage::Fragment);
        CHECK_MESSAGE(c.ok, k.name << "\n" << c.log);
    }
}

TEST_CASE("several kernels link into one module with one entry point each") {
    const std::vector<std::uint32_t> words =
        build_spirv({"hg_phase", "blackbody_rgb", "march_density_box"});
    CHECK(st::validate_spirv(words).ok);
    CHECK(st::entry_points(words) ==
          std::vector<std::string>{"hg_phase", "blackbody_rgb", "march_density_box"});
    CHECK(build_spirv({"planck"}) == build_kernel_module("planck").spirv);
}

TEST_CASE("uniforms survive into both dialects") {
    Module m;
    Entry e(m, "scene");
    Float x = e.input<Float>("x");
    Float g = uniform<Float>("anisotropy");
    Vec3 tint = uniform<Vec3>("tint");
    e.output("value", brume::hg_phase(x, g) * tint.y);
    e.finish();
    const std::string comp = emit_compute_shader(m, e.function()).glsl;
    CHECK(comp.find("uniform BrumeUniforms {\n    float anisotropy;\n    vec3 tint;\n};") !=
          std::string::npos);
    std::vector<std::uint32_t> words;
    std::string log;
    CHECK_MESSAGE(st::compile_spirv(comp, st::Stage::Compute, "scene", words, log), log);
    CHECK(st::validate_spirv(words).ok);
    const std::string frag = emit_es_fragment_shader(m, e.function()).glsl;
    CHECK(frag.find("uniform float anisotropy;") != std::string::npos);
    const st::Check c = st::check_glsl_es(frag, st::Stage::Fragment);
    CHECK_MESSAGE(c.ok, c.log);
}

TEST_CASE("invalid shaders and modules are reported") {
    const st::Check bad =
        st::check_glsl_es("#version 300 es\nprecision highp float;\nvoid main() { float x = ; }\n",
                          st::Stage::Fragment);
    CHECK_FALSE(bad.ok);
    CHECK(bad.log.find("ERROR") != std::string::npos);
    // A call of an undefined function fails at link time.
    CHECK_FALSE(st::check_glsl_es(
                    "#version 300 es\nprecision highp float;\nfloat f(float x);\nout vec4 c;\n"
                    "void main() { c = vec4(f(1.0)); }\n",
                    st::Stage::Fragment)
                    .ok);
    std::vector<std::uint32_t> words = build_kernel_module("extinction").spirv;
    words[words.size() / 2] = 0xdeadbeefu;
    CHECK_FALSE(st::validate_spirv(words).ok);
    std::string log;
    CHECK_FALSE(st::compile_spirv("#version 450\nvoid main() { undefined_call(); }\n",
                                  st::Stage::Compute, "main", words, log));
    CHECK_FALSE(log.empty());
}
