// Every public kernel instantiated with a stand-in scalar type that behaves like the code
// generator's symbolic type: no implicit conversion from double (literals must be F(...)),
// comparisons yield a Bool with no conversion to bool (a host `if` on a value fails to
// compile), and no conversion to double (a direct std:: math call fails to compile).
// The stand-in computes in double, so its results must equal the native double kernels
// bit for bit: the kernels take no shortcut that only the native type sees.
#include <doctest/doctest.h>

#include <brume/brume.hpp>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <tuple>

namespace standin {

struct Bool {
    bool v;
    explicit Bool(bool b) : v(b) {}
};
inline Bool operator&&(Bool a, Bool b) { return Bool(a.v && b.v); }
inline Bool operator||(Bool a, Bool b) { return Bool(a.v || b.v); }
inline Bool operator!(Bool a) { return Bool(!a.v); }

struct Real;
struct Int {
    int v;
    explicit Int(int i) : v(i) {}
    explicit Int(Real r);  // GLSL int(x): truncation toward zero
};
inline Int operator+(Int a, Int b) { return Int(a.v + b.v); }
inline Int operator-(Int a, Int b) { return Int(a.v - b.v); }
inline Int operator*(Int a, Int b) { return Int(a.v * b.v); }
inline Bool operator<(Int a, Int b) { return Bool(a.v < b.v); }
inline Bool operator<=(Int a, Int b) { return Bool(a.v <= b.v); }
inline Bool operator>(Int a, Int b) { return Bool(a.v > b.v); }
inline Bool operator>=(Int a, Int b) { return Bool(a.v >= b.v); }
inline Bool operator==(Int a, Int b) { return Bool(a.v == b.v); }
inline Int min(Int a, Int b) { return Int(b.v < a.v ? b.v : a.v); }
inline Int max(Int a, Int b) { return Int(a.v < b.v ? b.v : a.v); }
inline Int clamp(Int x, Int lo, Int hi) { return min(max(x, lo), hi); }
inline Int select(Bool c, Int a, Int b) { return c.v ? a : b; }

// Unsigned 32-bit with wrap-around, as GLSL highp uint.
struct UInt {
    std::uint32_t v;
    explicit UInt(std::uint32_t u) : v(u) {}
    explicit UInt(Int i) : v(static_cast<std::uint32_t>(i.v)) {}
};
inline UInt operator+(UInt a, UInt b) { return UInt(a.v + b.v); }
inline UInt operator*(UInt a, UInt b) { return UInt(a.v * b.v); }
inline UInt operator^(UInt a, UInt b) { return UInt(a.v ^ b.v); }
inline UInt operator>>(UInt a, UInt b) { return UInt(a.v >> b.v); }

struct Real {
    double v;
    Real() : v(0) {}
    explicit Real(double d) : v(d) {}
    explicit Real(Int i) : v(i.v) {}
    explicit Real(UInt u) : v(u.v) {}
};
inline Real operator+(Real a, Real b) { return Real(a.v + b.v); }
inline Real operator-(Real a, Real b) { return Real(a.v - b.v); }
inline Real operator*(Real a, Real b) { return Real(a.v * b.v); }
inline Real operator/(Real a, Real b) { return Real(a.v / b.v); }
inline Real operator-(Real a) { return Real(-a.v); }
inline Real& operator+=(Real& a, Real b) { return a = a + b; }
inline Real& operator-=(Real& a, Real b) { return a = a - b; }
inline Real& operator*=(Real& a, Real b) { return a = a * b; }
inline Real& operator/=(Real& a, Real b) { return a = a / b; }
inline Bool operator<(Real a, Real b) { return Bool(a.v < b.v); }
inline Bool operator<=(Real a, Real b) { return Bool(a.v <= b.v); }
inline Bool operator>(Real a, Real b) { return Bool(a.v > b.v); }
inline Bool operator>=(Real a, Real b) { return Bool(a.v >= b.v); }
inline Bool operator==(Real a, Real b) { return Bool(a.v == b.v); }
inline Bool operator!=(Real a, Real b) { return Bool(a.v != b.v); }
// The math a kernel may use, with brume's native (GLSL) meaning, on double.
inline Real abs(Real x) { return Real(brume::abs(x.v)); }
inline Real sqrt(Real x) { return Real(brume::sqrt(x.v)); }
inline Real inversesqrt(Real x) { return Real(brume::inversesqrt(x.v)); }
inline Real exp(Real x) { return Real(brume::exp(x.v)); }
inline Real exp2(Real x) { return Real(brume::exp2(x.v)); }
inline Real log(Real x) { return Real(brume::log(x.v)); }
inline Real log2(Real x) { return Real(brume::log2(x.v)); }
inline Real pow(Real x, Real y) { return Real(brume::pow(x.v, y.v)); }
inline Real sin(Real x) { return Real(brume::sin(x.v)); }
inline Real cos(Real x) { return Real(brume::cos(x.v)); }
inline Real floor(Real x) { return Real(brume::floor(x.v)); }
inline Real ceil(Real x) { return Real(brume::ceil(x.v)); }
inline Real fract(Real x) { return Real(brume::fract(x.v)); }
inline Real min(Real x, Real y) { return Real(brume::min(x.v, y.v)); }
inline Real max(Real x, Real y) { return Real(brume::max(x.v, y.v)); }
inline Real clamp(Real x, Real lo, Real hi) { return Real(brume::clamp(x.v, lo.v, hi.v)); }
inline Real mix(Real x, Real y, Real a) { return Real(brume::mix(x.v, y.v, a.v)); }
inline Real step(Real e, Real x) { return Real(brume::step(e.v, x.v)); }
inline Real select(Bool c, Real a, Real b) { return c.v ? a : b; }
inline Int::Int(Real r) : v(static_cast<int>(r.v)) {}

std::map<std::string, int>& function_calls() {
    static std::map<std::string, int> calls;
    return calls;
}

}  // namespace standin

template <>
struct brume::scalar_traits<standin::Real> {
    using bool_type = standin::Bool;
    using int_type = standin::Int;
    using uint_type = standin::UInt;
    using vec2 = brume::generic::generic_vec2<standin::Real>;
    using vec3 = brume::generic::generic_vec3<standin::Real>;
    using vec4 = brume::generic::generic_vec4<standin::Real>;
    static constexpr int mantissa_bits = 53;

    template <class State, class Body>
    static State loop(standin::Int count, State state, Body&& body) {
        for (int i = 0; i < count.v; ++i) {
            if (!body(standin::Int(i), state).v) break;
        }
        return state;
    }
    template <class State, class Then, class Else>
    static State branch(standin::Bool cond, State state, Then&& then_body, Else&& else_body) {
        if (cond.v) {
            then_body(state);
        } else {
            else_body(state);
        }
        return state;
    }
    template <std::size_t N>
    static standin::Real fetch(const brume::constant_table<N>& table, standin::Int index) {
        return standin::Real(table.values[static_cast<std::size_t>(index.v)]);
    }
    template <class Fn, class... Args>
    static auto call(const char* name, std::initializer_list<const char*>, Fn&& fn,
                     const Args&... args) {
        ++standin::function_calls()[name];
        return fn(args...);
    }
    template <class K, class Fn, class... Args>
    static auto call_kernel(Fn&& fn, const Args&... args) {
        ++standin::function_calls()[K::name];
        return fn(args...);
    }
};

namespace {

using standin::Real;
using V = brume::vec3<Real>;
using D = glm::dvec3;

V sv(D d) { return V(Real(d.x), Real(d.y), Real(d.z)); }

// Bitwise equality, so that -0 vs +0 and NaN payloads count as differences too.
bool same(double a, Real b) { return std::memcmp(&a, &b.v, sizeof a) == 0; }
bool same(D a, V b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }

}  // namespace

TEST_CASE("transmittance and medium kernels trace and match native double bit for bit") {
    for (double x : {0.0, 1e-12, 1e-7, 0.3, 0.6931, 0.6932, 2.0, 40.0, 1e6}) {
        CHECK(same(brume::one_minus_exp(x), brume::one_minus_exp(Real(x))));
        CHECK(same(brume::one_minus_exp_over_x(x), brume::one_minus_exp_over_x(Real(x))));
        CHECK(same(brume::transmittance(1.5, x), brume::transmittance(Real(1.5), Real(x))));
        CHECK(same(brume::optical_depth(x, 2.0), brume::optical_depth(Real(x), Real(2.0))));
        CHECK(same(brume::single_scatter_albedo(0.5 * x, x),
                   brume::single_scatter_albedo(Real(0.5 * x), Real(x))));
    }
    CHECK(same(brume::extinction(0.25, 0.5), brume::extinction(Real(0.25), Real(0.5))));
    CHECK(standin::function_calls()["one_minus_exp"] == 9);
}

TEST_CASE("phase kernels trace and match native double bit for bit") {
    CHECK(same(brume::isotropic_phase<double>(), brume::isotropic_phase<Real>()));
    for (double g : {-0.9999, -0.5, 0.0, 0.2, 0.25, 0.8, 0.9999}) {
        for (double c : {-1.0, -0.3, 0.0, 0.7, 1.0}) {
            CHECK(same(brume::hg_phase(c, g), brume::hg_phase(Real(c), Real(g))));
            CHECK(same(brume::dual_lobe_hg_phase(c, g, -0.3, 0.2),
                       brume::dual_lobe_hg_phase(Real(c), Real(g), Real(-0.3), Real(0.2))));
        }
        for (double u : {0.0, 0.1, 0.5, 0.999})
            CHECK(same(brume::sample_hg(g, u), brume::sample_hg(Real(g), Real(u))));
    }
    D axis = glm::normalize(D(0.3, -0.4, 0.8));
    CHECK(same(brume::direction_from_cos_theta(axis, 0.4, 0.7),
               brume::direction_from_cos_theta(sv(axis), Real(0.4), Real(0.7))));
}

TEST_CASE("geometry and march kernels trace and match native double bit for bit") {
    brume::ray<double> r{D(0.1, 0.2, -3.0), glm::normalize(D(0.05, -0.02, 1.0))};
    brume::ray<Real> rs{sv(r.origin), sv(r.direction)};
    auto bd = brume::intersect_box(r, D(-1), D(1));
    auto bs = brume::intersect_box(rs, sv(D(-1)), sv(D(1)));
    CHECK(same(bd.t_enter, bs.t_enter));
    CHECK(same(bd.t_exit, bs.t_exit));
    CHECK(bd.hit == bs.hit.v);

    auto density_d = [](const D& p) { return 1.0 + 0.5 * p.x * p.y; };
    auto density_s = [](const V& p) { return Real(1.0) + Real(0.5) * p.x * p.y; };
    brume::march_settings<double> sd{37, 0.5, 0.01};
    brume::march_settings<Real> ss{standin::Int(37), Real(0.5), Real(0.01)};
    brume::density_medium<double> md{0.2, 1.3, 0.6, 5};
    brume::density_medium<Real> ms{Real(0.2), Real(1.3), Real(0.6), standin::Int(5)};
    brume::directional_light<double> ld{glm::normalize(D(0.3, 0.8, -0.5)), D(1.0, 0.9, 0.8)};
    brume::directional_light<Real> ls{sv(ld.to_light), sv(ld.irradiance)};
    auto rd = brume::march_density_box(r, D(-1), D(1), sd, md, ld, density_d);
    auto rsr = brume::march_density_box(rs, sv(D(-1)), sv(D(1)), ss, ms, ls, density_s);
    CHECK(same(rd.radiance, rsr.radiance));
    CHECK(same(rd.transmittance, rsr.transmittance));
    CHECK(rd.transmittance < 1.0);  // the ray did cross the medium

    CHECK(same(brume::shadow_transmittance(r.origin, ld.to_light, 2.0, 7,
                                           [](const D& p) { return p.x * p.x; }),
               brume::shadow_transmittance(rs.origin, ls.to_light, Real(2.0), standin::Int(7),
                                           [](const V& p) { return p.x * p.x; })));
}

TEST_CASE("emission kernels trace and match native double bit for bit") {
    for (double t : {1.0, 800.0, 1500.0, 6500.0, 1e5, 1e7}) {
        CHECK(same(brume::planck(550.0, t), brume::planck(Real(550.0), Real(t))));
        CHECK(same(brume::blackbody_xyz(t), brume::blackbody_xyz(Real(t))));
        CHECK(same(brume::blackbody_rgb(t), brume::blackbody_rgb(Real(t))));
        CHECK(same(brume::blackbody_luminance(t), brume::blackbody_luminance(Real(t))));
        CHECK(same(brume::density_to_temperature(t * 1e-4, 0.1, 0.9, 300.0, 2000.0),
                   brume::density_to_temperature(Real(t * 1e-4), Real(0.1), Real(0.9), Real(300.0),
                                                 Real(2000.0))));
    }
    auto lut = brume::build_blackbody_lut<double>(16, 1000.0, 3000.0);
    auto fetch_d = [&](int i) { return lut[static_cast<std::size_t>(i)]; };
    auto fetch_s = [&](standin::Int i) { return sv(lut[static_cast<std::size_t>(i.v)]); };
    for (double t : {500.0, 1000.0, 1234.5, 2999.0, 4000.0}) {
        CHECK(same(
            brume::lut_lookup(t, 1000.0, 3000.0, 16, fetch_d),
            brume::lut_lookup(Real(t), Real(1000.0), Real(3000.0), standin::Int(16), fetch_s)));
    }
}

TEST_CASE("noise and camera kernels trace and match native double bit for bit") {
    for (std::uint32_t v : {0u, 1u, 12345u, 0xffffffffu})
        CHECK(brume::hash_pcg<double>(v) == brume::hash_pcg<Real>(standin::UInt(v)).v);
    for (D p : {D(0.1, 0.2, 0.3), D(-1.7, 2.25, 0.5), D(0.0, -0.0, 3.0)}) {
        CHECK(same(brume::value_noise<double>(p), brume::value_noise<Real>(sv(p))));
        CHECK(same(brume::fbm_noise<double>(p, 3), brume::fbm_noise<Real>(sv(p), standin::Int(3))));
        CHECK(same(brume::cloud_density<double>(p * 0.3), brume::cloud_density<Real>(sv(p * 0.3))));
    }
    brume::pinhole_camera<double> cd{D(0.5, 0.4, -3.0), D(0.0), D(0.0, 1.0, 0.0), 0.6};
    brume::pinhole_camera<Real> cs{sv(cd.eye), sv(cd.target), sv(cd.up), Real(0.6)};
    for (int y : {0, 7, 31}) {
        auto rd = brume::camera_ray(cd, 5, y, 48, 32);
        auto rs = brume::camera_ray(cs, standin::Int(5), standin::Int(y), standin::Int(48),
                                    standin::Int(32));
        CHECK(same(rd.direction, rs.direction));
        CHECK(same(rd.origin, rs.origin));
    }
}

static_assert(brume::scalar<Real>, "the stand-in satisfies brume::scalar");

TEST_CASE("generic vec2, vec3 and vec4 have the same arithmetic as GLM's, bit for bit") {
    using V2 = brume::vec2<Real>;
    using V4 = brume::vec4<Real>;
    const glm::dvec2 a2(0.3, -1.25), b2(2.5, 0.7);
    const glm::dvec4 a4(0.3, -1.25, 4.0, 0.125), b4(2.5, 0.7, -3.0, 9.0);
    const V2 s2a(Real(a2.x), Real(a2.y)), s2b(Real(b2.x), Real(b2.y));
    const V4 s4a(Real(a4.x), Real(a4.y), Real(a4.z), Real(a4.w));
    const V4 s4b(Real(b4.x), Real(b4.y), Real(b4.z), Real(b4.w));
    const Real k(1.5);
    auto eq2 = [](const glm::dvec2& d, const V2& s) { return same(d.x, s.x) && same(d.y, s.y); };
    auto eq4 = [](const glm::dvec4& d, const V4& s) {
        return same(d.x, s.x) && same(d.y, s.y) && same(d.z, s.z) && same(d.w, s.w);
    };
    CHECK(eq2(a2 + b2, s2a + s2b));
    CHECK(eq2(a2 - b2, s2a - s2b));
    CHECK(eq2(a2 * b2, s2a * s2b));
    CHECK(eq2(a2 / b2, s2a / s2b));
    CHECK(eq2(a2 * 1.5, s2a * k));
    CHECK(eq2(1.5 / a2, k / s2a));
    CHECK(eq2(-a2, -s2a));
    CHECK(same(glm::dot(a2, b2), dot(s2a, s2b)));
    CHECK(same(glm::length(a2), length(s2a)));
    CHECK(eq4(a4 + b4, s4a + s4b));
    CHECK(eq4(a4 - b4, s4a - s4b));
    CHECK(eq4(a4 * b4, s4a * s4b));
    CHECK(eq4(a4 / b4, s4a / s4b));
    CHECK(eq4(a4 - 1.5, s4a - k));
    CHECK(eq4(1.5 * a4, k * s4a));
    CHECK(eq4(-a4, -s4a));
    CHECK(same(glm::dot(a4, b4), dot(s4a, s4b)));
    CHECK(same(glm::length(a4), length(s4a)));
    V2 c2 = s2a;
    c2 += s2b;
    c2 *= k;
    CHECK(eq2((a2 + b2) * 1.5, c2));
    V4 c4 = s4a;
    c4 -= s4b;
    c4 /= k;
    CHECK(eq4((a4 - b4) / 1.5, c4));
    CHECK(eq4(glm::min(a4, b4), min(s4a, s4b)));
    CHECK(eq4(glm::max(a4, b4), max(s4a, s4b)));
    CHECK(eq2(glm::max(a2, b2), max(s2a, s2b)));
    CHECK(eq4(a4 * (1.0 - 0.25) + b4 * 0.25, mix(s4a, s4b, Real(0.25))));
    CHECK(eq2(a2 * (1.0 - 0.25) + b2 * 0.25, mix(s2a, s2b, Real(0.25))));
    CHECK(eq4(a4, select(standin::Bool(true), s4a, s4b)));
    CHECK(eq2(b2, select(standin::Bool(false), s2a, s2b)));
    // normalize is a * inversesqrt(dot(a, a)), brume's (GLSL's) definition.
    CHECK(eq4(a4 * brume::inversesqrt(glm::dot(a4, a4)), normalize(s4a)));
}

namespace brume::traceable_test {
// A kernel with a real branch, in brume's style (unqualified math, F(...) literals).
template <class F>
F skip_where_zero(F density, F k) {
    auto s = std::make_tuple(F(1), F(0));
    s = if_stmt<F>(
        density > F(0), s,
        [&](std::tuple<F, F>& t) {
            std::get<0>(t) = exp(-density * k);
            std::get<1>(t) = sqrt(density);
        },
        [&](std::tuple<F, F>& t) { std::get<1>(t) = F(-1); });
    return std::get<0>(s) + std::get<1>(s);
}
}  // namespace brume::traceable_test

TEST_CASE("if_stmt traces with the stand-in and matches native double bit for bit") {
    for (double d : {0.0, -0.0, 1e-300, 0.25, 3.0}) {
        CHECK(same(brume::traceable_test::skip_where_zero(d, 2.0),
                   brume::traceable_test::skip_where_zero(Real(d), Real(2.0))));
    }
    CHECK(brume::traceable_test::skip_where_zero(0.0, 2.0) == 0.0);
}
