// brume::if_stmt: natively a C++ `if`, traced into a conditional region and a GLSL `if`.
// Checked here: interpretation equals the native float kernel, constant conditions fold to the
// taken branch, work inside a branch is never hoisted or shared outside it, dead state is
// dropped, the emitted text and its validity in both dialects.
#include <doctest/doctest.h>

#include <cmath>
#include <tuple>

#include <brume/brume.hpp>

#include "brume/codegen/shader_tools.hpp"
#include "helpers.hpp"

using namespace codegen_test;
namespace st = brume::codegen::shader_tools;

// The kernels live in namespace brume and call the math unqualified, as library kernels do.
namespace brume::branch_test {

// If/else on tuple state: each branch changes a different subset of the state.
template <class F>
F two_armed(F x, F y) {
    auto s = std::make_tuple(x, y, F(0));
    s = if_stmt<F>(
        x > y, s,
        [&](std::tuple<F, F, F>& t) {
            auto& [a, b, c] = t;
            c = exp(a - b);
            a = a * F(2);
        },
        [&](std::tuple<F, F, F>& t) {
            auto& [a, b, c] = t;
            c = log(b - a + F(1));
            b = b * F(0.5);
        });
    return std::get<0>(s) + std::get<1>(s) * F(3) + std::get<2>(s);
}

// A march-like loop that skips the costly part of a step where the density is zero; the
// skipped part contains a loop of its own.
template <class F>
F skip_in_loop(F x, F k) {
    auto s = std::make_tuple(F(0), F(1));
    s = bounded_loop<F>(int_t<F>(12), s, [&](int_t<F> i, std::tuple<F, F>& t) {
        F p = x + F(i) * F(0.25);
        F density = max(sin(p * F(3)), F(0));
        t = if_stmt<F>(density > F(0), t, [&](std::tuple<F, F>& u) {
            auto& [sum, tr] = u;
            // Inner loop: loop-invariant exp(k) must stay inside the branch.
            auto inner = bounded_loop<F>(
                int_t<F>(4), std::make_tuple(F(0)), [&](int_t<F> j, std::tuple<F>& w) {
                    std::get<0>(w) = std::get<0>(w) + exp(k) * density * F(j);
                    return bool_t<F>(true);
                });
            sum = sum + tr * std::get<0>(inner);
            tr = tr * exp(-density);
        });
        return std::get<1>(t) > F(0.01);
    });
    return std::get<0>(s) + std::get<1>(s);
}

// A loop nested in a branch nested in a loop, and a branch nested in a branch.
template <class F>
F nested_branches(F x, F y) {
    auto s = std::make_tuple(x, F(0));
    s = if_stmt<F>(
        x < F(0.5), s,
        [&](std::tuple<F, F>& t) {
            auto& [a, b] = t;
            t = if_stmt<F>(
                y < F(0), t, [&](std::tuple<F, F>& u) { std::get<1>(u) = sqrt(-y); },
                [&](std::tuple<F, F>& u) { std::get<1>(u) = y * y; });
            a = a + b;
        },
        [&](std::tuple<F, F>& t) { std::get<0>(t) = floor(x * F(7)); });
    return std::get<0>(s) - std::get<1>(s);
}

}  // namespace brume::branch_test

using namespace brume::branch_test;

namespace {

std::vector<float> sample_values() {
    return {-3.5f, -1.0f, -0.25f, -0.0f, 0.0f, 0.1f, 0.3f, 0.5f, 0.75f, 1.0f, 2.5f, 7.0f};
}

template <class Kernel>
void check_against_native(const char* name, Kernel kernel_of_float) {
    Module m;
    Function& f = trace<Float, Float>(m, name, {"x", "y"},
                                      [&](Float x, Float y) { return kernel_of_float(x, y); });
    Interpreter in(m);
    int checked = 0;
    for (float x : sample_values())
        for (float y : sample_values()) {
            const float native = kernel_of_float(x, y);
            const float traced = in.run_floats(f, {x, y}).at(0);
            CHECK_MESSAGE(same_float(native, traced), name << "(" << x << ", " << y << ")");
            ++checked;
        }
    CHECK(checked == 144);
}

std::size_t count_op(const Function& f, Op op) {
    std::size_t n = 0;
    for (const Node& nd : f.nodes) n += nd.op == op;
    return n;
}

}  // namespace

TEST_CASE("if_stmt natively is a plain if on the state") {
    auto s = brume::if_stmt<float>(true, std::make_tuple(1.0f, 2.0f),
                                   [](std::tuple<float, float>& t) { std::get<0>(t) = 5.0f; });
    CHECK(std::get<0>(s) == 5.0f);
    CHECK(std::get<1>(s) == 2.0f);
    int then_runs = 0, else_runs = 0;
    auto r = brume::if_stmt<double>(
        false, 3.0, [&](double& v) { ++then_runs, v = -1.0; },
        [&](double& v) { ++else_runs, v *= 2; });
    CHECK(r == 6.0);
    CHECK(then_runs == 0);  // a real branch: the other body never runs
    CHECK(else_runs == 1);
}

TEST_CASE("if_stmt: interpreted IR equals the native float kernel bit for bit") {
    check_against_native("two_armed", [](auto x, auto y) { return two_armed(x, y); });
    check_against_native("skip_in_loop", [](auto x, auto y) { return skip_in_loop(x, y); });
    check_against_native("nested_branches", [](auto x, auto y) { return nested_branches(x, y); });
}

TEST_CASE("if_stmt: the interpreter evaluates only the branch taken") {
    // A branch that would divide by zero and produce NaN when evaluated: only taken when safe.
    Module m;
    Function& f = trace<Float>(m, "guarded", {"x"}, [](Float x) {
        auto r =
            brume::if_stmt<Float>(x != Float(0), Float(0), [&](Float& v) { v = Float(1) / x; });
        return r;
    });
    Interpreter in(m);
    CHECK(in.run_floats(f, {0.0f}).at(0) == 0.0f);
    CHECK(in.run_floats(f, {4.0f}).at(0) == 0.25f);
    CHECK(count_live(f, Op::If) == 1);
}

TEST_CASE("if_stmt: a constant condition traces only the taken branch") {
    Module m;
    Function& f = trace<Float>(m, "constant_cond", {"x"}, [](Float x) {
        auto s = std::make_tuple(x);
        s = brume::if_stmt<Float>(
            Float(2) > Float(1), s, [&](std::tuple<Float>& t) { std::get<0>(t) = exp(x); },
            [&](std::tuple<Float>& t) { std::get<0>(t) = log(x); });
        s = brume::if_stmt<Float>(Bool(false), s,
                                  [&](std::tuple<Float>& t) { std::get<0>(t) = sin(x); });
        return std::get<0>(s);
    });
    CHECK(count_op(f, Op::If) == 0);
    CHECK(count_op(f, Op::Exp) == 1);
    CHECK(count_op(f, Op::Log) == 0);  // the branch not taken is not even traced
    CHECK(count_op(f, Op::Sin) == 0);
    CHECK(f.regions.size() == 1);
    CHECK(emit_function(m, f) ==
          "float brume_constant_cond(float x) {\n"
          "    return exp(x);\n"
          "}\n");
}

TEST_CASE("if_stmt: a condition folding to a constant with folding off still branches") {
    Module m;
    m.options.fold = false;
    Function& f = trace<Float>(m, "unfolded", {"x"}, [](Float x) {
        return brume::if_stmt<Float>(Bool(true), x, [&](Float& v) { v = exp(v); });
    });
    CHECK(count_live(f, Op::If) == 1);
    Interpreter in(m);
    CHECK(in.run_floats(f, {0.0f}).at(0) == 1.0f);
}

TEST_CASE("if_stmt: work inside a branch is never hoisted out of it") {
    Module m;
    Function& f = trace<Float, Float>(m, "no_hoist", {"c", "k"}, [](Float c, Float k) {
        return brume::if_stmt<Float>(c > Float(0), c, [&](Float& v) {
            // exp(k) * 3 reads nothing of the branch, yet must only run when c > 0.
            v = v * (exp(k) * Float(3));
        });
    });
    REQUIRE(count_live(f, Op::If) == 1);
    std::uint32_t if_node = none;
    for (std::uint32_t n = 0; n < f.nodes.size(); ++n)
        if (f.nodes[n].op == Op::If) if_node = n;
    const std::uint32_t then_region = f.nodes[if_node].index;
    for (const Node& nd : f.nodes)
        if (nd.op == Op::Exp || nd.op == Op::Mul) CHECK(nd.region == then_region);
    CHECK(f.regions[then_region].kind == RegionKind::Then);
    const std::string text = emit_function(m, f);
    CHECK(text.find("exp(k)") > text.find("if ("));
}

TEST_CASE("if_stmt: hoisting out of a loop inside a branch stops at the branch") {
    Module m;
    Function& f = trace<Float, Float>(m, "loop_in_branch", {"x", "k"}, skip_in_loop<Float>);
    std::uint32_t exp_region = none;
    for (const Node& nd : f.nodes)
        if (nd.op == Op::Exp && f.nodes[f.operands[nd.first]].op == Op::Param)
            exp_region = nd.region;
    REQUIRE(exp_region != none);
    CHECK(f.regions[exp_region].kind == RegionKind::Then);  // out of the inner loop, not further
    const std::string text = emit_function(m, f);
    const std::size_t exp_at = text.find("exp(k)");
    const std::size_t if_at = text.find("if (");
    const std::size_t inner_for = text.find("for (", text.find("for (") + 1);
    CHECK(if_at < exp_at);
    CHECK(exp_at < inner_for);
    // Hoisting out of a loop still works: sin(...) of the outer counter is in the loop, but
    // the constant step 0.25 is folded and nothing of the loop body moves into the branch.
    CHECK(count_substr(text, "exp(k)") == 1);
}

TEST_CASE("if_stmt: hash-consing never reuses a node from inside a branch outside it") {
    Module m;
    Entry e(m, "t");
    Float x = e.input<Float>("x");
    Float inside_then, inside_else;
    Float r = brume::if_stmt<Float>(
        x > Float(1), x,
        [&](Float& v) {
            inside_then = exp(x);
            v = inside_then;
        },
        [&](Float& v) {
            inside_else = exp(x);  // equal to the then branch's node, but not visible here
            v = inside_else + Float(1);
        });
    CHECK(inside_then.node() != inside_else.node());
    Float after = exp(x);
    CHECK(after.node() != inside_then.node());
    CHECK(after.node() != inside_else.node());
    CHECK(e.function().nodes[after.node()].region == 0);
    // A node computed before the branch is visible inside it and shared.
    Float before = sin(x);
    Float r2 = brume::if_stmt<Float>(x > Float(2), r, [&](Float& v) { v = v + sin(x); });
    e.output("r", r2 + after + before);
    e.finish();
    std::size_t sins = 0;
    for (const Node& nd : e.function().nodes) sins += nd.op == Op::Sin;
    CHECK(sins == 1);
    Interpreter in(m);
    for (float v : {0.5f, 1.5f, 2.5f}) {
        const float then_part = v > 1.0f ? std::exp(v) : std::exp(v) + 1.0f;
        const float r2v = v > 2.0f ? then_part + std::sin(v) : then_part;
        CHECK(same_float(in.run_floats(e.function(), {v}).at(0), r2v + std::exp(v) + std::sin(v)));
    }
}

TEST_CASE("if_stmt: a value computed inside a branch cannot escape it") {
    Module m;
    Entry e(m, "t");
    Float x = e.input<Float>("x");
    Float leaked;
    Float r = brume::if_stmt<Float>(x > Float(0), x, [&](Float& v) {
        leaked = sqrt(x);
        v = leaked;
    });
    CHECK_THROWS_WITH_AS((void)(leaked + r), doctest::Contains("conditional branch"), Error);
}

TEST_CASE("if_stmt: dead state variables are neither declared nor assigned") {
    Module m;
    Function& f = trace<Float>(m, "dead_state", {"x"}, [](Float x) {
        auto s = brume::if_stmt<Float>(x > Float(0), std::make_tuple(x, x),
                                       [&](std::tuple<Float, Float>& t) {
                                           std::get<0>(t) = exp(x);
                                           std::get<1>(t) = log(x);  // never used
                                       });
        return std::get<0>(s);
    });
    CHECK(count_live(f, Op::Log) == 0);
    CHECK(emit_function(m, f) ==
          "float brume_dead_state(float x) {\n"
          "    float s0 = x;\n"
          "    if (x > 0.0) {\n"
          "        s0 = exp(x);\n"
          "    }\n"
          "    return s0;\n"
          "}\n");
}

TEST_CASE("golden: if/else with state declared before the if") {
    Module m;
    Function& f = trace<Float, Float>(m, "two_armed", {"x", "y"}, two_armed<Float>);
    CHECK(emit_function(m, f) ==
          "float brume_two_armed(float x, float y) {\n"
          "    float s0 = x;\n"
          "    float s1 = y;\n"
          "    float s2;\n"
          "    if (x > y) {\n"
          "        s0 = x * 2.0;\n"
          "        s2 = exp(x - y);\n"
          "    } else {\n"
          "        s1 = y * 0.5;\n"
          "        s2 = log(y - x + 1.0);\n"
          "    }\n"
          "    return s0 + s1 * 3.0 + s2;\n"
          "}\n");
}

TEST_CASE("if_stmt inside a loop and loops inside it are valid GLSL ES 3.00 and Vulkan GLSL") {
    Module m;
    Entry e(m, "branches");
    Float x = e.input<Float>("x"), y = e.input<Float>("y");
    e.output("a", function("skip_in_loop", {"x", "k"}, skip_in_loop<Float>, x, y));
    e.output("b", function("nested_branches", {"x", "y"}, nested_branches<Float>, x, y));
    e.output("c", function("two_armed", {"x", "y"}, two_armed<Float>, x, y));
    e.finish();
    const std::string es = emit_es_fragment_shader(m, e.function()).glsl;
    const st::Check ces = st::check_glsl_es(es, st::Stage::Fragment);
    CHECK_MESSAGE(ces.ok, ces.log << es);
    const std::string vk = emit_compute_shader(m, e.function()).glsl;
    std::vector<std::uint32_t> words;
    std::string log;
    REQUIRE_MESSAGE(st::compile_spirv(vk, st::Stage::Compute, "main", words, log), log << vk);
    const st::Check v = st::validate_spirv(words);
    CHECK_MESSAGE(v.ok, v.log);
    CHECK(count_substr(es, "if (") >= 4);
    CHECK(count_substr(es, "} else {") == 3);
}
