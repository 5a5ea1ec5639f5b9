// brume::recipe_march and one_sample_shadow reproduce the common shader recipe they stand for.
//
// The reference here is a line-by-line transcription of that recipe's GLSL fragment shader
// (a uniform-density fog lit by one directional light) into C++, kept in this test only: the
// same loop, the same `continue` below the density cut-off, the same single shadow sample at
// 0.3 units toward the light, the same product of per-step exponentials and the same early
// exit below T = 0.01. The kernel, given the recipe's density and source, must return what the
// transcription returns, in float and in double.
#include <doctest/doctest.h>

#include <brume/recipe.hpp>

#include <cmath>
#include <utility>

namespace {

template <class T>
using V3 = glm::vec<3, T>;

/// A smooth blob in texture space [0, 1]^3 (the recipe's `texture(u_density, uvw).r`), with a
/// thin rim below the recipe's cut-off so that the `continue` is taken.
template <class T>
T blob_texture(const V3<T>& uvw) {
    const V3<T> d = uvw - V3<T>(T(0.5));
    const T r2 = d.x * d.x + d.y * d.y + d.z * d.z;
    const T v = T(1.2) - T(6) * r2;
    return v > T(0) ? v : T(0.0005);
}

/// The recipe, transcribed: returns (colour, 1 − transmit) as vec4(color, 1.0 - transmit).
template <class T>
std::pair<V3<T>, T> recipe_transcribed(V3<T> ro, V3<T> rd, T tMin, T tMax, int u_steps, T u_sigma_t,
                                       V3<T> u_lightDir) {
    T stepSize = (tMax - tMin) / T(u_steps);
    T transmit = T(1.0);
    V3<T> color = V3<T>(T(0.0));
    for (int i = 0; i < u_steps; ++i) {
        T t = tMin + (T(i) + T(0.5)) * stepSize;
        V3<T> pos = ro + rd * t;
        T density = blob_texture(pos * T(0.5) + T(0.5));
        if (density < T(0.001)) continue;
        T extinction = u_sigma_t * density * stepSize;
        T stepTransmit = std::exp(-extinction);
        T shadowDensity = blob_texture((pos + u_lightDir * T(0.3)) * T(0.5) + T(0.5));
        T shadow = std::exp(-u_sigma_t * shadowDensity * T(0.3));
        V3<T> scatter = V3<T>(T(0.82), T(0.90), T(1.0)) * shadow;
        color += transmit * (T(1.0) - stepTransmit) * scatter;
        transmit *= stepTransmit;
        if (transmit < T(0.01)) break;
    }
    return {color, T(1.0) - transmit};
}

/// The same through the kernels.
template <class T>
std::pair<V3<T>, T> recipe_kernel(V3<T> ro, V3<T> rd, T tMin, T tMax, int steps, T sigma_t,
                                  V3<T> to_light) {
    auto density = [](const V3<T>& p) { return blob_texture(p * T(0.5) + T(0.5)); };
    auto source = [&](const V3<T>& p, T) {
        const T shadow = brume::one_sample_shadow(
            p, to_light, T(0.3), [&](const V3<T>& q) { return sigma_t * density(q); });
        return V3<T>(T(0.82), T(0.90), T(1.0)) * shadow;
    };
    const brume::march_result<T> m = brume::recipe_march(
        brume::ray<T>{ro, rd}, tMin, tMax, brume::march_settings<T>{steps, T(0.5), T(0.01)},
        sigma_t, T(0.001), density, source);
    return {m.radiance, T(1) - m.transmittance};
}

template <class T>
void check_case(int steps, T sigma_t, T tolerance) {
    const V3<T> ro(T(-0.1), T(0.05), T(-3)), rd = glm::normalize(V3<T>(T(0.03), T(-0.02), T(1)));
    const V3<T> light = glm::normalize(V3<T>(T(-0.48), T(0.6), T(0.64)));
    const auto want = recipe_transcribed<T>(ro, rd, T(2), T(4), steps, sigma_t, light);
    const auto got = recipe_kernel<T>(ro, rd, T(2), T(4), steps, sigma_t, light);
    CAPTURE(steps);
    CAPTURE(double(sigma_t));
    for (int c = 0; c < 3; ++c) {
        CHECK(double(want.first[c]) > 1e-3);
        CHECK(std::abs(double(got.first[c] - want.first[c])) <=
              double(tolerance) * double(want.first[c]));
    }
    CHECK(std::abs(double(got.second - want.second)) <= double(tolerance));
    if (sigma_t > T(20)) CHECK(double(want.second) > 0.99);  // the early exit was reached
}

}  // namespace

TEST_CASE_TEMPLATE("recipe_march reproduces the transcribed recipe shader", T, float, double) {
    const T tol = std::is_same_v<T, float> ? T(2e-6) : T(1e-14);
    check_case<T>(64, T(4), tol);  // the recipe's 64 steps, to the far side
    check_case<T>(16, T(4), tol);
    check_case<T>(64, T(30), tol);  // dense: the early exit below T = 0.01 ends the loop
}

TEST_CASE_TEMPLATE("the recipe's density cut-off drops thin medium that brume's march keeps", T,
                   float, double) {
    // A uniform density of 0.0005 (below the cut-off of 0.001) over two units: the recipe sees
    // nothing, brume::march the medium's whole transmittance e^(-σt·ρ·2).
    using brume::ray;
    const ray<T> view{V3<T>(T(0), T(0), T(-1)), V3<T>(T(0), T(0), T(1))};
    const brume::march_settings<T> settings{32, T(0.5), T(0)};
    const T sigma_t = T(50), rho = T(0.0005);
    auto density = [&](const V3<T>&) { return rho; };
    auto source = [](const V3<T>&, T) { return V3<T>(T(1)); };
    const auto recipe =
        brume::recipe_march(view, T(0), T(2), settings, sigma_t, T(0.001), density, source);
    CHECK(recipe.transmittance == T(1));
    CHECK(recipe.radiance.x == T(0));
    const auto kept =
        brume::recipe_march(view, T(0), T(2), settings, sigma_t, T(0), density, source);
    CHECK(double(kept.transmittance) ==
          doctest::Approx(std::exp(-50.0 * 0.0005 * 2)).epsilon(1e-5));
    // Light added + light transmitted = 1 for a unit source, as in any march of this form.
    CHECK(double(kept.radiance.x + kept.transmittance) == doctest::Approx(1.0).epsilon(1e-5));
}

TEST_CASE_TEMPLATE("one_sample_shadow reads one sample at the given distance", T, float, double) {
    int calls = 0;
    V3<T> seen(T(0));
    const T shadow = brume::one_sample_shadow(V3<T>(T(1), T(2), T(3)), V3<T>(T(0), T(1), T(0)),
                                              T(0.5), [&](const V3<T>& q) {
                                                  ++calls;
                                                  seen = q;
                                                  return T(2);
                                              });
    CHECK(calls == 1);
    CHECK(seen == V3<T>(T(1), T(2.5), T(3)));
    CHECK(double(shadow) == doctest::Approx(std::exp(-1.0)).epsilon(1e-6));
}
