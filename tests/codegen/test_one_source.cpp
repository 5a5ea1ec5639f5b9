// One source: the GLSL is a rendering of the traced C++ kernel, nothing else. Changing the
// kernel changes the text, and the text's structure is the IR's.
#include <doctest/doctest.h>

#include <cctype>
#include <map>

#include <brume/brume.hpp>

#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "helpers.hpp"

using namespace codegen_test;

namespace {

/// A test kernel with a compile-time parameter: Σ_{k<Terms} x^k/k!, traced as the shader
/// function brume_exp_series.
template <class F, int Terms>
F exp_series(F x) {
    return brume::codegen::function(
        "exp_series", {"x"},
        [](auto x_) {
            using G = decltype(x_);
            G sum = G(1), term = G(1);
            for (int k = 1; k < Terms; ++k) {
                term = term * x_ / G(k);
                sum = sum + term;
            }
            return sum;
        },
        x);
}

template <int Terms>
std::string emit_exp_series() {
    Module m;
    Entry e(m, "t");
    Float x = e.input<Float>("x");
    e.output("result", exp_series<Float, Terms>(x));
    e.finish();
    return emit_library(m, {m.order.at(0)});
}

/// Occurrences of `name(` not preceded by an identifier character.
std::size_t count_calls(const std::string& text, const std::string& name) {
    std::size_t n = 0;
    const std::string needle = name + "(";
    for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) {
        const char before = p == 0 ? ' ' : text[p - 1];
        if (!(std::isalnum(static_cast<unsigned char>(before)) || before == '_')) ++n;
    }
    return n;
}

}  // namespace

TEST_CASE("changing a kernel changes the emitted GLSL") {
    const std::string three = emit_exp_series<3>(), five = emit_exp_series<5>();
    CHECK(three != five);
    CHECK(three ==
          "float brume_exp_series(float x) {\n"
          "    return 1.0 + x + x * x / 2.0;\n"
          "}\n");
    CHECK(count_substr(five, "/ 4.0") == 1);
    // Both instantiations in one module are two functions, never one trace reused.
    Module m;
    Entry e(m, "t");
    Float x = e.input<Float>("x");
    Float a = exp_series<Float, 3>(x), b = exp_series<Float, 5>(x);
    CHECK(a.node() != b.node());
    e.output("a", a);
    e.output("b", b);
    e.finish();
    const std::string both = emit_library(m, m.order);
    CHECK(both.find("float brume_exp_series(float x)") != std::string::npos);
    CHECK(both.find("float brume_exp_series_2(float x)") != std::string::npos);
}

TEST_CASE("the emitted text of every library function has exactly the IR's operations") {
    const Library lib = build_library();
    const Module& m = *lib.module;
    for (std::uint32_t id : reachable_functions(m, lib.roots)) {
        const Function& fn = *m.functions[id];
        const std::string text = emit_function(m, fn);
        const std::string body = text.substr(text.find('{'));
        for (Op op : {Op::Abs, Op::Sqrt, Op::InverseSqrt, Op::Exp, Op::Exp2, Op::Log, Op::Log2,
                      Op::Pow, Op::Sin, Op::Cos, Op::Floor, Op::Ceil, Op::Fract, Op::Min, Op::Max,
                      Op::Clamp, Op::Mix, Op::Step}) {
            CHECK_MESSAGE(count_calls(body, op_name(op)) == count_live(fn, op),
                          fn.name << ": " << std::string(op_name(op)));
        }
        CHECK_MESSAGE(count_substr(body, " ? ") == count_live(fn, Op::Select), fn.name);
        CHECK_MESSAGE(count_substr(body, "for (") == count_live(fn, Op::Loop), fn.name);
        // Calls: one per live call node, to the callee's emitted name.
        std::map<std::string, std::size_t> calls;
        const Liveness lv = dead_code(fn);
        for (std::uint32_t n = 0; n < fn.nodes.size(); ++n) {
            if (!lv.node[n]) continue;
            if (fn.nodes[n].op == Op::Call)
                ++calls[glsl_function_name(m, *m.functions[fn.nodes[n].index])];
            if (fn.nodes[n].op == Op::Extern) ++calls["brume_" + m.externs[fn.nodes[n].index].name];
        }
        for (const auto& [name, count] : calls)
            CHECK_MESSAGE(count_calls(body, name) == count, fn.name << " -> " << name);
    }
}

TEST_CASE("the series length in the GLSL is the kernel's own constexpr choice") {
    // transmittance.hpp picks the Taylor length from scalar_traits<F>::mantissa_bits (24 for
    // the symbolic type, as for float): the Horner chain in brume_one_minus_exp has that many
    // coefficients, each multiplied by x once.
    const Library lib = build_library({"one_minus_exp"});
    const Function* fn = lib.module->find_by_name("one_minus_exp");
    REQUIRE(fn != nullptr);
    const std::size_t terms = static_cast<std::size_t>(brume::detail::series_terms<Float>());
    CHECK(terms == static_cast<std::size_t>(brume::detail::series_terms<float>()));
    CHECK(count_live(*fn, Op::Mul) == terms);  // x·s, then x·(...) for each of the terms − 1 steps
}
