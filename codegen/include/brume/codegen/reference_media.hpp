// brume/codegen/reference_media.hpp - the definitions of the external functions used by the
// SPIR-V kernel modules.
//
// The snippet library (shaders/brume.glsl) only declares its external functions (the medium a
// march samples, the LUT a lookup reads); the user's shader defines them. A SPIR-V module must
// be complete, so each kernel module that needs them carries the definitions below, traced from
// these templates. They are simple, smooth and positive, chosen so a GPU runtime can evaluate
// the same templates natively (F = float) and compare. They are test media, not physics.
//
// Declared in namespace brume::reference_media (not under brume::codegen) so that, natively,
// unqualified math finds brume's float overloads and, symbolically, the codegen ones by ADL.
#pragma once

#include <brume/kernel.hpp>
#include <brume/math.hpp>

namespace brume::reference_media {

/// float brume_density(vec3 p): a Gaussian blob of unit peak density at the origin.
template <class F>
F density(const vec3<F>& p) {
    return exp(-(p.x * p.x + p.y * p.y + p.z * p.z));
}

/// float brume_sigma_t(vec3 p): extinction 1/(1 + |p|²) [1/scene unit].
template <class F>
F sigma_t(const vec3<F>& p) {
    return F(1) / (F(1) + (p.x * p.x + p.y * p.y + p.z * p.z));
}

/// vec2 brume_medium_coefficients(vec3 p): (σa, σs) = (0.25, 0.75)·density(p).
template <class F>
vec2<F> medium_coefficients(const vec3<F>& p) {
    F rho = density<F>(p);
    return vec2<F>(F(0.25) * rho, F(0.75) * rho);
}

/// vec3 brume_medium_emission(vec3 p): emitted radiance (0.5, 0.25, 0.125)·density(p).
template <class F>
vec3<F> medium_emission(const vec3<F>& p) {
    F rho = density<F>(p);
    return vec3<F>(F(0.5) * rho, F(0.25) * rho, F(0.125) * rho);
}

/// vec3 brume_in_scattering(vec3 p): in-scattered radiance (1, 0.9, 0.8)/(1 + |p|²).
template <class F>
vec3<F> in_scattering(const vec3<F>& p) {
    F w = sigma_t<F>(p);
    return vec3<F>(w, F(0.9) * w, F(0.8) * w);
}

/// vec3 brume_lut_entry(int k): entry k = (k, k/2, 1).
template <class F>
vec3<F> lut_entry(int_t<F> k) {
    F x = F(k);
    return vec3<F>(x, F(0.5) * x, F(1));
}

/// float brume_grid_voxel(int i, int j, int k): voxel (i, j, k) = (1 + i² + 2j + 3k²)/16, exact
/// in every type for the grids the checks use, positive, and not trilinear (so interpolating
/// it tests the weights, not just the corners).
template <class F>
F grid_voxel(int_t<F> i, int_t<F> j, int_t<F> k) {
    using I = int_t<F>;
    return F(I(1) + i * i + I(2) * j + I(3) * (k * k)) * F(0.0625);
}

/// The reference media as the external functions of the kernel descriptions
/// (brume/kernel.hpp): `externals::get<F>(ext::density{})` is a callable evaluating density<F>.
struct externals {
    template <class F>
    static auto get(ext::density) {
        return [](const vec3<F>& p) { return density<F>(p); };
    }
    template <class F>
    static auto get(ext::sigma_t) {
        return [](const vec3<F>& p) { return sigma_t<F>(p); };
    }
    template <class F>
    static auto get(ext::medium_coefficients) {
        return [](const vec3<F>& p) { return medium_coefficients<F>(p); };
    }
    template <class F>
    static auto get(ext::medium_emission) {
        return [](const vec3<F>& p) { return medium_emission<F>(p); };
    }
    template <class F>
    static auto get(ext::in_scattering) {
        return [](const vec3<F>& p) { return in_scattering<F>(p); };
    }
    template <class F>
    static auto get(ext::lut_entry) {
        return [](int_t<F> k) { return lut_entry<F>(k); };
    }
    template <class F>
    static auto get(ext::grid_voxel) {
        return [](int_t<F> i, int_t<F> j, int_t<F> k) { return grid_voxel<F>(i, j, k); };
    }
};

}  // namespace brume::reference_media
