// The `bounded` scalar type applies the precision rules of tolerances.hpp, one operation at a
// time: each test checks one rule against a value derived by hand from the specification text.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <brume/brume.hpp>

#include "brume/conformance/bounded.hpp"

using brume::conformance::bounded;
using brume::conformance::bounded_int;
using brume::conformance::diagnostics;
using brume::conformance::ulp32;

namespace {
bounded in(float x) { return bounded::input(x); }
}  // namespace

TEST_CASE("ulp32 is the float spacing of the binade, 2^-149 below FLT_MIN") {
    CHECK(ulp32(1.0) == std::ldexp(1.0, -23));
    CHECK(ulp32(1.5) == std::ldexp(1.0, -23));
    CHECK(ulp32(0.75) == std::ldexp(1.0, -24));
    CHECK(ulp32(1e-40) == std::ldexp(1.0, -149));
    CHECK(ulp32(0) == std::ldexp(1.0, -149));
}

TEST_CASE("correctly rounded operations allow one ulp (either neighbour), none when exact") {
    const bounded s = in(0.1f) + in(0.2f);
    CHECK(s.e == ulp32(s.v));  // Vulkan: "either the value closest to and no less than x, or ..."
    CHECK((in(1.0f) + in(0.5f)).e == 0);  // exactly representable: returned exactly
    CHECK((in(3.0f) * in(0.25f)).e == 0);
    const bounded p = in(0.1f) * in(0.3f);
    CHECK(p.e == ulp32(p.v));
    // Propagation: |a|·eb + |b|·ea + ea·eb, then the rounding of the result.
    const bounded q = s * in(4.0f);
    CHECK(q.e == doctest::Approx(4 * s.e + ulp32(q.v + 4 * s.e)).epsilon(1e-12));
}

TEST_CASE("division: 2.5 ulp for divisors in [2^-126, 2^126], no bound outside") {
    const bounded q = in(1.0f) / in(3.0f);
    CHECK(q.e == doctest::Approx(2.5 * ulp32(1.0 / 3.0)).epsilon(1e-9));
    diagnostics().reset();
    CHECK(!(in(1.0f) / in(1e-39f)).finite_bound());  // subnormal divisor
    CHECK(!(in(1.0f) / in(std::ldexp(1.0f, 127))).finite_bound());
    CHECK(diagnostics().unbounded.find("division") != std::string::npos);
    CHECK((in(1.0f) / in(std::ldexp(1.0f, -126))).finite_bound());
}

TEST_CASE("exp and exp2 allow 3 + 2|x| ulp of the exact result") {
    for (float x : {-3.0f, -0.5f, 0.0f, 2.0f, 10.0f}) {
        const bounded e = brume::conformance::exp(in(x));
        CHECK(e.v == std::exp(double(x)));
        CHECK(e.e == doctest::Approx((3 + 2 * std::fabs(x)) * ulp32(e.v)).epsilon(1e-12));
        const bounded e2 = brume::conformance::exp2(in(x));
        CHECK(e2.e == doctest::Approx((3 + 2 * std::fabs(x)) * ulp32(e2.v)).epsilon(1e-12));
    }
    // An argument carrying error: exp turns an absolute error d into a relative e^d − 1.
    const bounded x = in(0.1f) * in(3.0f);  // 1 ulp of 0.3
    const bounded e = brume::conformance::exp(-x);
    CHECK(e.e > std::exp(-x.v) * std::expm1(x.e));
    // Underflow: the result may be any subnormal the rule allows, or 0.
    const bounded tiny = brume::conformance::exp(in(-1e6f));
    CHECK(tiny.v == 0);
    CHECK(tiny.e <= std::numeric_limits<float>::min());
}

TEST_CASE("log: 3 ulp outside [0.5, 2], 2^-21 absolute inside") {
    CHECK(brume::conformance::log(in(1.5f)).e == std::ldexp(1.0, -21));
    const bounded l = brume::conformance::log(in(10.0f));
    CHECK(l.e == doctest::Approx(3 * ulp32(std::log(10.0))).epsilon(1e-12));
    CHECK(!brume::conformance::log(in(0.0f)).finite_bound());
}

TEST_CASE("inversesqrt 2 ulp, sqrt inherited from 1/inversesqrt, sqrt(0) exact") {
    const bounded r = brume::conformance::inversesqrt(in(2.0f));
    CHECK(r.e == doctest::Approx(2 * ulp32(1 / std::sqrt(2.0))).epsilon(1e-12));
    const bounded s = brume::conformance::sqrt(in(2.0f));
    // 1/r: r's 2 ulp (relative ≤ 2^-22) carried through, plus 2.5 ulp of the quotient.
    CHECK(s.e > 2.5 * ulp32(std::sqrt(2.0)));
    CHECK(s.e < 6 * ulp32(std::sqrt(2.0)));
    CHECK(brume::conformance::sqrt(in(0.0f)).e == 0);
}

TEST_CASE("sin and cos: 2^-11 absolute, calls outside [-pi, pi] are counted") {
    diagnostics().reset();
    CHECK(brume::conformance::sin(in(1.0f)).e == std::ldexp(1.0, -11));
    CHECK(diagnostics().trig_outside_pi == 0);
    CHECK(brume::conformance::cos(in(5.0f)).e == std::ldexp(1.0, -11));
    CHECK(diagnostics().trig_outside_pi == 1);
}

TEST_CASE("a subnormal may be flushed: it reads as itself or 0, and compares as such") {
    const bounded d = in(1e-40f);
    CHECK(d.e == doctest::Approx(1e-40).epsilon(1e-6));
    const auto parallel = brume::conformance::abs(d) < bounded(brume::smallest_normal<bounded>());
    CHECK(parallel.v);
    CHECK(parallel.certain);  // 1e-40 and 0 are both below FLT_MIN
    // A result that may be subnormal gets at most FLT_MIN more.
    const bounded tiny = in(1e-20f) * in(1e-20f);
    CHECK(tiny.e <= 1e-40 + std::numeric_limits<float>::min());
}

TEST_CASE("literals are the floats the shader holds, their rounding is not an error") {
    const bounded c(0.1);
    CHECK(c.v == double(0.1f));
    CHECK(c.e == 0);
}

TEST_CASE("a select with an open condition covers both branches") {
    const bounded x = in(1.0f) / in(3.0f);   // 1/3 ± 2.5 ulp
    const bounded t = bounded(0.33333334f);  // within x's bound
    const auto c = x < t;
    CHECK(!c.certain);
    const bounded r = brume::conformance::select(c, in(10.0f), in(20.0f));
    CHECK(r.e >= 10);
    CHECK(brume::conformance::select(in(1.0f) < in(2.0f), in(10.0f), in(20.0f)).e == 0);
}

TEST_CASE("signs: exp is never negative, so T >= 0 is decided even where T may be 0") {
    const bounded t = brume::conformance::exp(in(-200.0f));  // underflows to a subnormal or 0
    CHECK(t.nonneg);
    const auto go = t >= bounded(0);
    CHECK(go.v);
    CHECK(go.certain);
}

TEST_CASE("floor within rounding of an integer gives an int range that a clamp can settle") {
    const bounded p = in(1.0f) / in(3.0f) * in(6.0f);  // 2, give or take a few ulp
    const bounded_int i(brume::conformance::floor(p));
    CHECK(!i.certain());
    CHECK(i.lo <= 1);
    CHECK(i.hi >= 2);
    const bounded_int c = brume::conformance::clamp(i, bounded_int(0), bounded_int(1));
    CHECK(c.certain());
    CHECK(c.v == 1);
}

TEST_CASE("a loop whose exit flag is open covers both: stopping there and going on") {
    using traits = brume::scalar_traits<bounded>;
    // Adds 1 per iteration; the exit flag is open after the first and nominally goes on.
    auto count_up = [](bounded_int i, std::tuple<bounded>& s) {
        std::get<0>(s) = std::get<0>(s) + bounded(1);
        return brume::conformance::bounded_bool::make(true, i.v != 0);
    };
    diagnostics().reset();
    const auto r = traits::loop(bounded_int(3), std::tuple<bounded>(bounded(0)), count_up);
    CHECK(diagnostics().ambiguous == 0);
    CHECK(std::get<0>(r).v == 3);          // the nominal run goes on to the end
    CHECK(std::get<0>(r).lower() <= 1.0);  // and the bound reaches the value it stops at
    CHECK(std::get<0>(r).upper() >= 3.0);
    // After the last iteration an open flag changes nothing.
    const auto one = traits::loop(bounded_int(1), std::tuple<bounded>(bounded(0)), count_up);
    CHECK(std::get<0>(one).e == 0);
}

TEST_CASE("min, max and clamp give the interval of their operands' intervals") {
    const bounded below = bounded::make(-3, 0.25);
    const bounded c = brume::conformance::clamp(below, bounded(0), bounded(7));
    CHECK(c.v == 0);
    CHECK(c.e == 0);  // every GPU value of `below` is under 0: the clamp gives 0 exactly
    const bounded near = bounded::make(0.1, 0.25);
    const bounded m = brume::conformance::max(near, bounded(0));
    CHECK(m.lower() == 0);
    CHECK(m.upper() == doctest::Approx(0.35));
}

TEST_CASE("explore_paths runs each integer an open floor may give and merges the results") {
    const bounded p = in(1.0f) / in(3.0f) * in(6.0f);  // 2, give or take a few ulp
    const brume::constant_table<3> table{"t", {10.0, 20.0, 40.0}};
    auto read = [&] {
        const bounded_int i(brume::conformance::floor(p));
        return brume::scalar_traits<bounded>::fetch(table, i);
    };
    diagnostics().reset();
    read();
    CHECK(diagnostics().ambiguous == 1);  // alone, the table index is open
    brume::conformance::path_count runs;
    const bounded r = brume::conformance::explore_paths(read, &runs);
    CHECK(diagnostics().ambiguous == 0);
    CHECK(runs.runs == 2);
    CHECK(runs.exhausted);
    CHECK(r.v == 40);                           // floor(2.00000006) = 2: the nominal entry
    CHECK(r.lower() == doctest::Approx(20.0));  // and entry 1, which a GPU may read
    CHECK(!brume::conformance::exploring().active);
}

TEST_CASE("transmittance's propagated bound is the hand-derived (3 + 2 tau) ulp of exp") {
    // sigma_t·d exact (2 · 0.5 = 1): the only allowance is exp's, at x = -1.
    const bounded t = brume::transmittance(in(2.0f), in(0.5f));
    CHECK(t.e == doctest::Approx(5 * ulp32(std::exp(-1.0))).epsilon(1e-12));
    // sigma_t·d rounded (1 ulp of tau, i.e. tau·2^-23 absolute): exp turns it into a relative
    // error of about tau·2^-23, i.e. about (3 + 2 tau) + tau ulp.
    const bounded u = brume::transmittance(in(3.0f), in(0.1f));
    const double tau = double(3.0f) * double(0.1f);
    const double ulps = u.e / ulp32(u.v);
    CHECK(ulps > 3 + 2 * tau);
    CHECK(ulps < 3 + 2 * tau + 2 * tau + 0.01);
}

TEST_CASE("bounded runs every kernel template (the third instantiation)") {
    using V = brume::vec3<bounded>;
    const V axis(in(0.0f), in(0.0f), in(1.0f));
    const V d = brume::direction_from_cos_theta(axis, in(0.5f), in(0.25f));
    CHECK(std::fabs(d.x.v * d.x.v + d.y.v * d.y.v + d.z.v * d.z.v - 1) < 1e-12);
    CHECK(d.x.e >= std::ldexp(1.0, -11) * 0.8);  // cos(phi) at 2^-11, times sin(theta) = 0.866
    const auto xyz = brume::blackbody_xyz(in(6504.0f));
    CHECK(xyz.y.v == 1);
    CHECK(xyz.x.finite_bound());
    CHECK(brume::hg_phase(in(1.0f), in(0.9999f)).finite_bound());
}

namespace {
/// A float whose + and − return either float neighbour of the exact result at random (the
/// exact result where it is a float): every evaluation Vulkan's "correctly rounded" allows.
struct faithful {
    float v = 0;
    static std::uint32_t& state() {
        static std::uint32_t s = 12345u;
        return s;
    }
    static float round(double exact) {
        const float near = static_cast<float>(exact);
        if (static_cast<double>(near) == exact) return near;
        const float other = static_cast<double>(near) < exact
                                ? std::nextafter(near, std::numeric_limits<float>::infinity())
                                : std::nextafter(near, -std::numeric_limits<float>::infinity());
        state() = state() * 1664525u + 1013904223u;
        return (state() >> 31) ? near : other;
    }
    friend faithful operator+(faithful a, faithful b) { return {round(double(a.v) + double(b.v))}; }
    friend faithful operator-(faithful a, faithful b) { return {round(double(a.v) - double(b.v))}; }
};
}  // namespace

TEST_CASE("the compensated sum's rule bounds every evaluation the rounding rules allow") {
    // Sums of 2000 non-negative terms over six decades, by the march's own compensated_add on
    // the faithful float above (20 random roundings of the same terms) and on bounded.
    std::uint32_t seed = 7u;
    auto next = [&seed] {
        seed = seed * 1103515245u + 12345u;
        return double(seed >> 8) / 16777216.0;
    };
    std::vector<float> terms(2000);
    for (float& t : terms) t = float(std::pow(10.0, -6 * next()) * next());
    double worst = 0;  // largest |faithful − v| / bound
    double largest_bound_ulps = 0;
    for (int trial = 0; trial < 20; ++trial) {
        faithful fs, fe;
        bounded bs(0), be(0);
        for (float t : terms) {
            brume::detail::compensated_add(fs, fe, faithful{t});
            brume::detail::compensated_add(bs, be, in(t));
            REQUIRE(std::fabs(double(fs.v) - bs.v) <= bs.e);
            REQUIRE(std::fabs(double(fe.v) - be.v) <= be.e);
            worst = std::max(worst, std::fabs(double(fs.v) - bs.v) / bs.e);
        }
        largest_bound_ulps = std::max(largest_bound_ulps, bs.e / ulp32(bs.v));
    }
    // Sound, and linear in the number of terms (a few ulp per term), not geometric.
    CHECK(worst > 0);
    CHECK(largest_bound_ulps < 20.0 * double(terms.size()));
    // One operation at a time (bounded's rules without the pair's rule), the same sum's bound
    // is useless after a few dozen terms.
    struct op_by_op {
        bounded b;
        op_by_op operator+(const op_by_op& o) const { return {b + o.b}; }
        op_by_op operator-(const op_by_op& o) const { return {b - o.b}; }
    };
    op_by_op s{bounded(0)}, e{bounded(0)};
    for (int k = 0; k < 64; ++k)
        brume::detail::compensated_add(s, e, op_by_op{in(terms[std::size_t(k)])});
    CHECK(s.b.e > 1e3 * std::fabs(s.b.v));
}
