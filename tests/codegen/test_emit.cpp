// GLSL emission: golden texts of small kernels, literals, names, determinism.
#include <doctest/doctest.h>

#include <clocale>
#include <cmath>
#include <limits>

#include <brume/brume.hpp>

#include "brume/codegen/generate.hpp"
#include "helpers.hpp"

using namespace codegen_test;

namespace {
inline constexpr brume::constant_table<3> test_weights{"test_weights", {{0.5, 0.25, 0.125}}};
}

TEST_CASE("float literals: shortest round trip, always with '.' or an exponent") {
    CHECK(format_float(0.5f) == "0.5");
    CHECK(format_float(3.0f) == "3.0");
    CHECK(format_float(-2.0f) == "-2.0");
    CHECK(format_float(0.1f) == "0.1");
    CHECK(format_float(1e20f) == "1e+20");
    CHECK(format_float(1.191042972e20f) == "1.191043e+20");
    CHECK(format_float(std::numeric_limits<float>::max()) == "3.4028235e+38");
    CHECK(format_float(std::numeric_limits<float>::denorm_min()) == "1e-45");
    CHECK(format_float(0.0f) == "0.0");
    CHECK(format_float(123456.0f) == "123456.0");
    // Every literal reads back as the same float.
    for (float f : {0.1f, 1.0f / 3.0f, 6.2831855f, 1e-30f, 14387769.0f, 2.7557319e-06f}) {
        CHECK(std::strtof(format_float(f).c_str(), nullptr) == f);
    }
}

TEST_CASE("float literals do not depend on the locale") {
    const char* before = std::setlocale(LC_ALL, nullptr);
    const std::string saved = before ? before : "C";
    const char* set = std::setlocale(LC_ALL, "de_DE.UTF-8");
    if (set == nullptr) set = std::setlocale(LC_ALL, "C.UTF-8");
    CHECK(format_float(0.5f) == "0.5");
    CHECK(format_float(1234.5f) == "1234.5");
    std::setlocale(LC_ALL, saved.c_str());
}

TEST_CASE("golden: arithmetic with minimal parentheses") {
    Module m;
    Function& f = trace<Float>(m, "poly", {"x"},
                               [](Float x) { return x * x * Float(3) - x / (Float(1) + x); });
    CHECK(emit_function(m, f) ==
          "float brume_poly(float x) {\n"
          "    return x * x * 3.0 - x / (1.0 + x);\n"
          "}\n");
    Function& g =
        trace<Float, Float, Float>(m, "prec", {"a", "b", "c"}, [](Float a, Float b, Float c) {
            return (a - (b - c)) * ((a - b) - c) / (a * (b / c)) + select(a < b, a, c) * -exp(b);
        });
    CHECK(emit_function(m, g) ==
          "float brume_prec(float a, float b, float c) {\n"
          "    return (a - (b - c)) * (a - b - c) / (a * (b / c)) - (a < b ? a : c) * exp(b);\n"
          "}\n");
}

TEST_CASE("golden: loop with early exit and loop-carried state") {
    Module m;
    Function& f = trace<Float, Float>(m, "series", {"x", "limit"}, [](Float x, Float limit) {
        auto r = brume::bounded_loop<Float>(Int(16), std::make_tuple(Float(0), Float(1)),
                                            [&](Int i, std::tuple<Float, Float>& s) {
                                                auto& [sum, w] = s;
                                                sum = sum + w * Float(i);
                                                w = w * x;
                                                return sum < limit;
                                            });
        return std::get<0>(r);
    });
    CHECK(emit_function(m, f) ==
          "float brume_series(float x, float limit) {\n"
          "    float s0 = 0.0;\n"
          "    float s1 = 1.0;\n"
          "    for (int i = 0; i < 16; ++i) {\n"
          "        float t0 = s0 + s1 * float(i);\n"
          "        s0 = t0;\n"
          "        s1 = s1 * x;\n"
          "        if (!(t0 < limit)) break;\n"
          "    }\n"
          "    return s0;\n"
          "}\n");
}

TEST_CASE("golden: next values are computed before any loop variable is reassigned") {
    Module m;
    Function& f = trace<Int>(m, "fibonacci", {"n"}, [](Int n) {
        auto r = brume::bounded_loop<Float>(n, std::make_tuple(Float(0), Float(1)),
                                            [](Int, std::tuple<Float, Float>& s) {
                                                auto [a, b] = s;
                                                s = std::make_tuple(b, a + b);
                                                return Bool(true);
                                            });
        return std::get<0>(r);
    });
    CHECK(emit_function(m, f) ==
          "float brume_fibonacci(int n) {\n"
          "    float s0 = 0.0;\n"
          "    float s1 = 1.0;\n"
          "    for (int i = 0; i < n; ++i) {\n"
          "        float t0 = s0 + s1;\n"
          "        s0 = s1;\n"
          "        s1 = t0;\n"
          "    }\n"
          "    return s0;\n"
          "}\n");
}

TEST_CASE("golden: vectors, calls, callees first") {
    Module m;
    Function& f = trace<Vec3>(m, "len2", {"p"}, [](Vec3 p) {
        Vec3 q = function(
            "scale", {"v", "k"}, [](Vec3 v, Float k) { return v * k; }, p, Float(2));
        return length(q);
    });
    CHECK(emit_library(m, {f.id}) ==
          "vec3 brume_scale(vec3 v, float k) {\n"
          "    return vec3(v.x * k, v.y * k, v.z * k);\n"
          "}\n"
          "\n"
          "float brume_len2(vec3 p) {\n"
          "    vec3 t0 = brume_scale(p, 2.0);\n"
          "    return sqrt(t0.x * t0.x + t0.y * t0.y + t0.z * t0.z);\n"
          "}\n");
}

TEST_CASE("golden: constant table, external function, out parameter") {
    Module m;
    Function& f = trace<Int, Float>(m, "lookup", {"i", "x", "scaled"}, [](Int i, Float x) {
        extern_function<Float(Float)> weight("weight", {"v"});
        Float w = brume::fetch<Float>(test_weights, i) * weight(x);
        return std::make_tuple(w > Float(0), w * Float(2));
    });
    CHECK(emit_library(m, {f.id}) ==
          "const float brume_test_weights[3] = float[3](\n"
          "    0.5, 0.25, 0.125);\n"
          "\n"
          "float brume_weight(float v);\n"
          "\n"
          "bool brume_lookup(int i, float x, out float scaled) {\n"
          "    float t0 = brume_test_weights[i] * brume_weight(x);\n"
          "    scaled = t0 * 2.0;\n"
          "    return t0 > 0.0;\n"
          "}\n");
}

TEST_CASE("golden: compute shader around a kernel") {
    Module m;
    trace<Float>(m, "poly", {"x"}, [](Float x) { return x * x * Float(3) - x / (Float(1) + x); });
    CHECK(emit_compute_shader(m, last_entry(m)).glsl ==
          "#version 450\n"
          "\n"
          "layout(local_size_x = 64) in;\n"
          "\n"
          "layout(std430, set = 0, binding = 0) readonly buffer BrumeInput {\n"
          "    float brume_in[];\n"
          "};\n"
          "layout(std430, set = 0, binding = 1) writeonly buffer BrumeOutput {\n"
          "    float brume_out[];\n"
          "};\n"
          "\n"
          "float brume_poly(float x) {\n"
          "    return x * x * 3.0 - x / (1.0 + x);\n"
          "}\n"
          "\n"
          "void main() {\n"
          "    uint id = gl_GlobalInvocationID.x;\n"
          "    if (id >= uint(brume_out.length()) / 1u) return;\n"
          "    float in0 = brume_in[id * 1u + 0u];\n"
          "    brume_out[id * 1u + 0u] = brume_poly(in0);\n"
          "}\n");
}

TEST_CASE("names: kernel parameter names are kept unless GLSL reserves them") {
    Module m;
    Function& f = trace<Float, Float, Float>(m, "names", {"active", "distance", "t0"},
                                             [](Float a, Float d, Float t) {
                                                 Float s = a * d;
                                                 return s * s + t;
                                             });
    // `active` is reserved in GLSL ES 3.00; `distance` only names a built-in the body does not
    // call; temporaries skip a parameter's name.
    CHECK(emit_function(m, f) ==
          "float brume_names(float active_, float distance, float t0) {\n"
          "    float t1 = active_ * distance;\n"
          "    return t1 * t1 + t0;\n"
          "}\n");
}

TEST_CASE("names: sibling loops count i, i_, i_2, ... and no name holds two underscores") {
    Module m;
    Function& f = trace<Float, Float>(m, "siblings", {"x", "y"}, [](Float x, Float y) {
        Float total = Float(0);
        for (int n = 0; n < 4; ++n)
            total = brume::bounded_loop<Float>(Int(3 + n), total, [&](Int i, Float& t) {
                t = t * x + Float(i) * y;
                return t < Float(100);
            });
        return total;
    });
    const std::string text = emit_function(m, f);
    CHECK(text.find("for (int i = 0;") != std::string::npos);
    CHECK(text.find("for (int i_ = 0;") != std::string::npos);
    CHECK(text.find("for (int i_2 = 0;") != std::string::npos);
    CHECK(text.find("for (int i_3 = 0;") != std::string::npos);
    // GLSL ES 3.00 §3.8 reserves identifiers with "__"; WebGL2's compiler refuses them.
    CHECK(text.find("__") == std::string::npos);
}

TEST_CASE("non-finite constants are written as bit patterns") {
    Module m;
    Function& f =
        trace<Float>(m, "inf", {"x"}, [](Float x) { return min(x, Float(1) / Float(0)); });
    CHECK(emit_function(m, f).find("min(x, uintBitsToFloat(0x7F800000u))") != std::string::npos);
}

TEST_CASE("the library text is deterministic and matches the kernel parameter names") {
    const Library a = build_library();
    const Library b = build_library();
    CHECK(a.glsl == b.glsl);
    CHECK(a.glsl.find("float brume_transmittance(float sigma_t, float distance)") !=
          std::string::npos);
    CHECK(a.glsl.find("float brume_one_minus_exp(float x)") != std::string::npos);
    CHECK(a.glsl.find("float brume_isotropic_phase()") != std::string::npos);
    CHECK(a.glsl.find("float brume_hg_phase(float cos_theta, float g)") != std::string::npos);
    CHECK(a.glsl.find(
              "float brume_dual_lobe_hg_phase(float cos_theta, float g1, float g2, float blend)") !=
          std::string::npos);
    CHECK(a.glsl.find("float brume_sample_hg(float g, float u)") != std::string::npos);
    CHECK(a.glsl.find("float brume_planck(float wavelength_nm, float kelvin)") !=
          std::string::npos);
    CHECK(a.glsl.find("vec3 brume_blackbody_xyz(float kelvin)") != std::string::npos);
    CHECK(a.glsl.find("vec3 brume_blackbody_rgb(float kelvin)") != std::string::npos);
    CHECK(count_substr(a.glsl, "const float brume_cie1931_y[95] = float[95](") == 1);
    CHECK(a.glsl.find("float brume_density(vec3 p);") != std::string::npos);
}

TEST_CASE("--kernel subsets carry their callees, tables and externals only") {
    const Library lib = build_library({"blackbody_rgb"});
    CHECK(lib.glsl.find("vec3 brume_blackbody_xyz(float kelvin)") <
          lib.glsl.find("vec3 brume_blackbody_rgb(float kelvin)"));
    CHECK(lib.glsl.find("brume_one_minus_exp(") != std::string::npos);
    CHECK(lib.glsl.find("brume_hg_phase") == std::string::npos);
    CHECK(lib.glsl.find("brume_density") == std::string::npos);
    CHECK_THROWS_WITH_AS(build_library({"no_such_kernel"}),
                         doctest::Contains("valid kernels: one_minus_exp"), Error);
}
