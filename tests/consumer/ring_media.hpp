// ring_media.hpp - the consumer's own medium, written once as C++ templates: the native code
// calls them with F = float, and brume_add_shaders traces them into its shaders
// (BRUME_SHADER_KERNELS below; docs/codegen.md, "Your own kernels").
#pragma once

#include <brume/brume.hpp>
#include <brume/shader_kernels.hpp>

namespace consumer {

/// A smoke ring of the consumer's own: density 3·e^(−12 d²), d the distance from the circle of
/// radius 0.6 in the y = 0 plane, plus a ripple along the ring.
template <class F>
F ring_density(const brume::vec3<F>& p) {
    using brume::cos;
    using brume::exp;
    using brume::sqrt;
    F r = sqrt(p.x * p.x + p.z * p.z) - F(0.6);
    F d2 = r * r + p.y * p.y;
    F ripple = F(1) + F(0.3) * cos(F(6) * p.x);
    return F(3) * ripple * exp(-F(12) * d2);
}

/// The ring seen from above-front, lit from the side: march_density_box over the density
/// callable. Natively the callable is ring_density<float>; traced, it is the external
/// brume_density, which ring_medium below defines.
template <class F, class Density>
brume::vec4<F> ring_pixel(brume::int_t<F> x, brume::int_t<F> y, brume::int_t<F> width,
                          brume::int_t<F> height, const Density& density) {
    using V = brume::vec3<F>;
    brume::pinhole_camera<F> cam{V(F(0), F(1.2), F(2.4)), V(F(0)), V(F(0), F(1), F(0)), F(0.5)};
    brume::ray<F> view = brume::camera_ray(cam, x, y, width, height);
    brume::march_settings<F> settings{brume::int_t<F>(32), F(0.5), F(0.01)};
    brume::density_medium<F> medium{F(0.2), F(4), F(0.3), brume::int_t<F>(6)};
    brume::directional_light<F> sun{V(F(-0.6), F(0.64), F(0.48)), V(F(6))};
    brume::march_result<F> m = brume::march_density_box(
        view, V(F(-1), F(-0.5), F(-1)), V(F(1), F(0.5), F(1)), settings, medium, sun, density);
    return brume::vec4<F>(m.radiance.x, m.radiance.y, m.radiance.z, m.transmittance);
}

/// ring_density as the definition of the external function brume_density.
struct ring_medium {
    using external = brume::ext::density;
    template <class F>
    static F evaluate(const brume::vec3<F>& p) {
        return ring_density<F>(p);
    }
};

namespace describe {
/// ring_pixel as a described kernel (brume/kernel.hpp): a pixel entry (int x, y, width,
/// height), so brume_add_shaders(... ENTRIES ring_pixel) emits it as whole shaders.
struct ring_pixel {
    static constexpr const char* name = "ring_pixel";
    static constexpr bool boundary = false;
    static brume::kernel::description describe() {
        namespace k = brume::kernel;
        return {.params = {k::integer("x", 0, 63), k::integer("y", 0, 47),
                           k::integer("width", 64, 64), k::integer("height", 48, 48)}};
    }
    static void evaluate(auto& a) {
        using F = brume::kernel::scalar_of<decltype(a)>;
        auto x = a.i();
        auto y = a.i();
        auto w = a.i();
        auto h = a.i();
        a.out(consumer::ring_pixel<F>(x, y, w, h, a.external(brume::ext::density{})));
    }
};
}  // namespace describe

using shader_kernels = brume::kernel::list<ring_medium, describe::ring_pixel>;
BRUME_SHADER_KERNELS(shader_kernels);

}  // namespace consumer
