// benchmarks/handwritten.hpp - the cloud march written out by hand, as a baseline to time the
// kernels against. Not a second source: nothing but the benchmark and its identity test uses
// it, and the test (benchmarks/test_handwritten.cpp) proves it computes the kernels' bits.
//
// It performs the operations of brume_bench::kernel_pixel (brume::camera_ray, then
// brume::march_density_box of brume::cloud_density: march.hpp, geometry.hpp, noise.hpp,
// transmittance.hpp) in the same order, as one would
// write them without templates: plain loops, std:: math, ternaries for the kernels' select and
// a real `if` where the kernels have if_stmt (samples with zero extinction skip the shadow
// ray and the source). That includes the kernels' domain guards, although they never fire in
// this scene (the ±2^30 clamp of value_noise's coordinates, optical_depth's σt > 0 && d > 0,
// intersect_box's ordered-box and per-axis tests): without them the baseline does less work.
// The per-pixel set-up outside the march (brume::camera_ray and brume::hg_phase, once per
// pixel) calls the kernels. Two baselines: `pixel` as GCC compiles it by default, and
// `pixel_flattened`, everything inlined, which GCC's inlining limits cannot slow down.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <brume/camera.hpp>
#include <brume/march.hpp>
#include <brume/noise.hpp>

namespace brume_bench {

/// What brume::march_density_box takes besides the ray: a pinhole camera, the box bounding the
/// density, how the view ray is sampled, the medium per unit density and the sun.
template <class F>
struct cloud_scene {
    brume::pinhole_camera<F> camera;
    brume::vec3<F> box_min, box_max;
    brume::march_settings<F> settings;  ///< primary steps, sample offset, early-exit transmittance
    brume::density_medium<F> medium;    ///< σa, σs per unit density, HG g, shadow steps
    brume::directional_light<F> light;  ///< unit direction toward the sun, irradiance
};

/// The kernels' pixel: brume::camera_ray, then brume::march_density_box of `density`.
template <class F, class Density>
brume::vec4<F> kernel_pixel(int x, int y, int width, int height, const cloud_scene<F>& sc,
                            Density&& density) {
    brume::ray<F> view = brume::camera_ray(sc.camera, x, y, width, height);
    brume::march_result<F> m = brume::march_density_box(view, sc.box_min, sc.box_max, sc.settings,
                                                        sc.medium, sc.light, density);
    return brume::vec4<F>(m.radiance.x, m.radiance.y, m.radiance.z, m.transmittance);
}

}  // namespace brume_bench

namespace brume_bench::hand {

template <class F>
using vec3 = glm::vec<3, F>;

inline std::uint32_t hash_pcg(std::uint32_t v) {
    std::uint32_t state = v * 747796405u + 2891336453u;
    std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

template <class F>
F lattice(int x, int y, int z) {
    std::uint32_t h =
        hash_pcg(std::uint32_t(x) + hash_pcg(std::uint32_t(y) + hash_pcg(std::uint32_t(z))));
    return F(h >> 8u) * F(5.9604644775390625e-8);
}

template <class F>
F lerp(F a, F b, F t) {
    return a * (F(1) - t) + b * t;
}

/// x clamped to [−2^30, 2^30], NaN to −2^30 (brume::clamp_to_domain in value_noise).
template <class F>
F lattice_coordinate(F x) {
    const F limit = F(1073741824.0);
    return x > -limit ? (limit < x ? limit : x) : -limit;
}

template <class F>
F value_noise(const vec3<F>& p) {
    F px = lattice_coordinate(p.x), py = lattice_coordinate(p.y), pz = lattice_coordinate(p.z);
    F fx = std::floor(px), fy = std::floor(py), fz = std::floor(pz);
    int ix = int(fx), iy = int(fy), iz = int(fz);
    F ux = px - fx, uy = py - fy, uz = pz - fz;
    ux = ux * ux * (F(3) - F(2) * ux);
    uy = uy * uy * (F(3) - F(2) * uy);
    uz = uz * uz * (F(3) - F(2) * uz);
    F x00 = lerp(lattice<F>(ix, iy, iz), lattice<F>(ix + 1, iy, iz), ux);
    F x10 = lerp(lattice<F>(ix, iy + 1, iz), lattice<F>(ix + 1, iy + 1, iz), ux);
    F x01 = lerp(lattice<F>(ix, iy, iz + 1), lattice<F>(ix + 1, iy, iz + 1), ux);
    F x11 = lerp(lattice<F>(ix, iy + 1, iz + 1), lattice<F>(ix + 1, iy + 1, iz + 1), ux);
    return lerp(lerp(x00, x10, uy), lerp(x01, x11, uy), uz);
}

template <class F>
F length(const vec3<F>& p) {
    return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
}

/// brume::cloud_density.
template <class F>
F cloud_density(const vec3<F>& p) {
    F sum = F(0), amplitude = F(0.5), total = F(0);
    vec3<F> q = p * F(2.5);
    for (int k = 0; k < 4; ++k) {
        sum = sum + amplitude * value_noise(q);
        total = total + amplitude;
        q = q * F(2) + vec3<F>(F(17.13), F(-3.71), F(9.29));
        amplitude = amplitude * F(0.5);
    }
    F shape = sum / total - F(0.3) - F(0.9) * (length(p) - F(0.55));
    return (shape > F(0) ? shape : F(0)) * F(4);
}

/// A soft sphere: 3·(1 − |p|) inside the unit sphere, 0 outside.
template <class F>
F sphere_density(const vec3<F>& p) {
    F falloff = F(1) - length(p);
    return (falloff < F(0) ? F(0) : falloff) * F(3);
}

/// The same sphere written with the kernels' math, for the kernel path.
template <class F>
F sphere_density_kernel(const brume::vec3<F>& p) {
    using brume::max;
    return max(F(1) - length(p), F(0)) *
           F(3);  // length by argument-dependent lookup, as in kernels
}

template <class F>
F small_normal() {
    return sizeof(F) > 4 ? F(2.2250738585072014e-308) : F(1.1754943508222875e-38);
}

/// Far end of the ray's overlap with the box (the slab method as brume::intersect_box).
template <class F>
void box_span(const vec3<F>& o, const vec3<F>& d, const vec3<F>& lo, const vec3<F>& hi, F& t_enter,
              F& t_exit, bool& hit) {
    const F big = F(3.4028234663852886e38);
    F near[3], far[3];
    for (int a = 0; a < 3; ++a) {
        bool parallel = std::fabs(d[a]) < small_normal<F>();
        F inv = F(1) / (parallel ? F(1) : d[a]);
        F t_lo = (lo[a] - o[a]) * inv;
        F t_hi = (hi[a] - o[a]) * inv;
        bool inside = o[a] >= lo[a] && o[a] <= hi[a];
        near[a] = parallel ? (inside ? -big : big) : (t_hi < t_lo ? t_hi : t_lo);
        far[a] = parallel ? (inside ? big : -big) : (t_lo < t_hi ? t_hi : t_lo);
    }
    F n01 = near[0] < near[1] ? near[1] : near[0];
    t_enter = n01 < near[2] ? near[2] : n01;
    F f01 = far[1] < far[0] ? far[1] : far[0];
    t_exit = far[2] < f01 ? far[2] : f01;
    const bool ordered = lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2];
    const bool axes = near[0] <= far[0] && near[1] <= far[1] && near[2] <= far[2];
    hit = ordered && axes && t_enter <= t_exit && t_exit >= F(0);
}

/// 1 − e^(−x) as brume::one_minus_exp: both forms evaluated, the series below ln 2.
template <class F>
F one_minus_exp(F x) {
    constexpr int n = sizeof(F) > 4 ? 17 : 10;
    static constexpr std::array<double, n + 1> inv_factorial = [] {
        std::array<double, n + 1> c{};
        double factorial = 1.0;
        for (int k = 1; k <= n; ++k) {
            factorial *= k;
            c[k] = 1.0 / factorial;
        }
        return c;
    }();
    F s = F(inv_factorial[n]);
    for (int k = n - 1; k >= 1; --k) s = F(inv_factorial[k]) - x * s;
    F small = x * s;
    F large = F(1) - std::exp(-x);
    return std::fabs(x) < F(0.693147180559945309417232121458176568) ? small : large;
}

/// sum + err += x, the double-word sum of brume::detail::compensated_add.
template <class T>
void add(T& sum, T& err, const T& x) {
    T total = sum + x;
    T x_part = total - sum;
    T e = ((sum - (total - x_part)) + (x - x_part)) + err;
    sum = total + e;
    err = e - (sum - total);
}

template <class F>
F depth(F sigma_t, F distance) {
    F x = sigma_t > F(0) && distance > F(0) ? sigma_t * distance : F(0);
    return F(65536) < x ? F(65536) : x;
}

template <class F>
F scaled(F rho, F k) {
    return rho == F(0) ? F(0) : rho * k;
}

/// brume_bench::kernel_pixel with `density` for its density.
template <class F, class Density>
glm::vec<4, F> pixel(int px, int py, int width, int height, const cloud_scene<F>& sc,
                     Density&& density) {
    const brume::ray<F> view = brume::camera_ray(sc.camera, px, py, width, height);
    const F phase = brume::hg_phase(glm::dot(sc.light.to_light, view.direction), sc.medium.hg_g);
    F t_enter, t_exit;
    bool hit;
    box_span(view.origin, view.direction, sc.box_min, sc.box_max, t_enter, t_exit, hit);
    const F t_min = hit ? (t_enter < F(0) ? F(0) : t_enter) : F(0);
    const F t_max = hit ? t_exit : F(0);
    const F sigma_a = sc.medium.sigma_a, sigma_s = sc.medium.sigma_s;
    const F sigma_t_unit = sigma_a + sigma_s;
    const int steps = sc.settings.steps < 1 ? 1 : sc.settings.steps;
    const int shadow_steps = sc.medium.shadow_steps < 1 ? 1 : sc.medium.shadow_steps;
    const F span = t_max - t_min;
    const F dt = (span > F(0) ? span : F(0)) / F(steps);
    const F o = sc.settings.offset;
    const F offset = o >= F(0) ? (o <= F(1) ? o : F(1)) : (o < F(0) ? F(0) : F(0.5));
    const F e = sc.settings.exit_transmittance;
    const F exit_t = e > F(0) ? (F(1) < e ? F(1) : e) : F(0);

    vec3<F> radiance(F(0)), radiance_err(F(0));
    F tau = F(0), tau_err = F(0), transmittance = F(1);
    for (int i = 0; i < steps; ++i) {
        const F t = t_min + (F(i) + offset) * dt;
        const vec3<F> p = view.origin + view.direction * t;
        const F rho = density(p);
        const F s_a = scaled(rho, sigma_a), s_s = scaled(rho, sigma_s);
        const F x = depth(s_a + s_s, dt);
        if (s_a + s_s != F(0)) {
            // Shadow ray to the box exit.
            F n, exit_light;
            bool h;
            box_span(p, sc.light.to_light, sc.box_min, sc.box_max, n, exit_light, h);
            const F to_exit = exit_light < F(0) ? F(0) : exit_light;
            const F ds = (to_exit > F(0) ? to_exit : F(0)) / F(shadow_steps);
            F s_tau = F(0), s_err = F(0);
            for (int j = 0; j < shadow_steps; ++j) {
                const vec3<F> q = p + sc.light.to_light * ((F(j) + F(0.5)) * ds);
                add(s_tau, s_err, depth(scaled(density(q), sigma_t_unit), ds));
            }
            const vec3<F> in_scattered = sc.light.irradiance * (phase * std::exp(-s_tau));
            // Albedo weights of the larger and the smaller coefficient.
            const bool scattering_larger = s_s >= s_a;
            const F larger = scattering_larger ? s_s : s_a;
            const F smaller = scattering_larger ? s_a : s_s;
            const F q = smaller == larger ? F(1) : smaller / (larger > F(0) ? larger : F(1));
            const F w_larger = F(1) / (F(1) + q);
            const F w_smaller = q * w_larger;
            const F w_s = scattering_larger ? w_larger : w_smaller;
            const F w_a = scattering_larger ? w_smaller : w_larger;
            const vec3<F> source = in_scattered * w_s + vec3<F>(F(0)) * w_a;
            add(radiance, radiance_err, source * (transmittance * one_minus_exp(x)));
        }
        add(tau, tau_err, x);
        transmittance = std::exp(-tau);
        if (!(transmittance >= exit_t)) break;
    }
    return {radiance.x, radiance.y, radiance.z, transmittance};
}

/// pixel with every call in it inlined, recursively (GCC's and Clang's flatten, the attribute
/// of the kernels' native loop, BRUME_FLATTEN).
template <class F, class Density>
#if defined(__GNUC__) || defined(__clang__)
[[gnu::flatten]]
#endif
glm::vec<4, F>
pixel_flattened(int px, int py, int width, int height, const cloud_scene<F>& sc,
                Density&& density) {
    return pixel(px, py, width, height, sc, density);
}

}  // namespace brume_bench::hand

namespace brume_bench {

/// RGBA image, row-major, top row first.
template <class F>
using image = std::vector<F>;

template <class F, class Pixel>
image<F> render(int width, int height, Pixel&& pixel) {
    image<F> img(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec<4, F> v = pixel(x, y);
            F* out = &img[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          4];
            out[0] = v.x;
            out[1] = v.y;
            out[2] = v.z;
            out[3] = v.w;
        }
    return img;
}

enum class field { cloud, sphere };

/// The image through the kernels (kernel_pixel) of brume::cloud_density or the soft sphere.
template <class F>
image<F> kernel_image(const cloud_scene<F>& scene, field f, int width, int height) {
    if (f == field::cloud)
        return render<F>(width, height, [&](int x, int y) {
            return kernel_pixel<F>(x, y, width, height, scene, [](const brume::vec3<F>& p) {
                return brume::cloud_density<F>(p);
            });
        });
    return render<F>(width, height, [&](int x, int y) {
        return kernel_pixel<F>(x, y, width, height, scene, [](const brume::vec3<F>& p) {
            return hand::sphere_density_kernel<F>(p);
        });
    });
}

/// The same image through the hand-written loop (hand::pixel, or hand::pixel_flattened).
template <class F>
image<F> hand_image(const cloud_scene<F>& scene, field f, int width, int height,
                    bool flattened = false) {
    auto cloud = [](const hand::vec3<F>& p) { return hand::cloud_density<F>(p); };
    auto sphere = [](const hand::vec3<F>& p) { return hand::sphere_density<F>(p); };
    if (flattened) {
        if (f == field::cloud)
            return render<F>(width, height, [&](int x, int y) {
                return hand::pixel_flattened(x, y, width, height, scene, cloud);
            });
        return render<F>(width, height, [&](int x, int y) {
            return hand::pixel_flattened(x, y, width, height, scene, sphere);
        });
    }
    if (f == field::cloud)
        return render<F>(width, height, [&](int x, int y) {
            return hand::pixel(x, y, width, height, scene, cloud);
        });
    return render<F>(width, height,
                     [&](int x, int y) { return hand::pixel(x, y, width, height, scene, sphere); });
}

/// The values of examples/scenes/noise.json, whose noise medium is brume::cloud_density
/// (tests/scene/test_examples.cpp holds them equal), marched with 64 primary and 8 shadow steps:
///   camera  eye (0, 0.3, 3.2) -> target (0, 0, 0), up +y, tan(fov_y / 2) = 0.42 (~45.56°)
///   box     [-1, 1]^3
///   medium  σa = 0.2, σs = 6 per unit density, Henyey-Greenstein g = 0.2
///   sun     toward (-0.48, 0.6, 0.64), irradiance (24, 22.8, 21)
template <class F>
cloud_scene<F> bench_scene() {
    cloud_scene<F> s{
        brume::pinhole_camera<F>{brume::vec3<F>(F(0), F(0.3), F(3.2)),
                                 brume::vec3<F>(F(0), F(0), F(0)), brume::vec3<F>(F(0), F(1), F(0)),
                                 F(0.42)},
        brume::vec3<F>(F(-1), F(-1), F(-1)),
        brume::vec3<F>(F(1), F(1), F(1)),
        brume::march_settings<F>{brume::int_t<F>(64), F(0.5), F(0.01)},
        brume::density_medium<F>{F(0.2), F(6), F(0.2), brume::int_t<F>(8)},
        brume::directional_light<F>{brume::vec3<F>(F(-0.48), F(0.6), F(0.64)),
                                    brume::vec3<F>(F(24), F(22.8), F(21))},
    };
    return s;
}

}  // namespace brume_bench
