// brume-demo: every public kernel at a few representative inputs, in float and in double,
// with their relative difference: a quick look at what the library computes and how much
// precision float keeps.
#include <brume/brume.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace {

struct row {
    std::string kernel;
    std::string inputs;
    std::vector<double> as_float;
    std::vector<double> as_double;
};

std::vector<double> components(double v) { return {v}; }
std::vector<double> components(float v) { return {v}; }
template <class F>
std::vector<double> components(const glm::vec<3, F>& v) {
    return {double(v.x), double(v.y), double(v.z)};
}

// Evaluates `kernel` in float and double; the callable takes a tag value of the scalar type.
template <class Kernel>
row evaluate(std::string name, std::string inputs, Kernel&& kernel) {
    return {std::move(name), std::move(inputs), components(kernel(0.0f)), components(kernel(0.0))};
}

std::string format_values(const std::vector<double>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.7g", i ? ", " : "", v[i]);
        s += buf;
    }
    return s;
}

double relative_difference(const std::vector<double>& f, const std::vector<double>& d) {
    double worst = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        double scale = std::max(std::abs(d[i]), 1e-300);
        worst = std::max(worst, f[i] == d[i] ? 0.0 : std::abs(f[i] - d[i]) / scale);
    }
    return worst;
}

}  // namespace

int main() {
    using namespace brume;
    std::vector<row> rows;
    auto add = [&](row r) { rows.push_back(std::move(r)); };

    add(evaluate("transmittance", "sigma_t=0.8, d=2.5", [](auto f) {
        using F = decltype(f);
        return transmittance(F(0.8), F(2.5));
    }));
    add(evaluate("transmittance", "sigma_t=1e-9, d=1", [](auto f) {
        using F = decltype(f);
        return transmittance(F(1e-9), F(1));
    }));
    add(evaluate("one_minus_exp", "x=1e-7", [](auto f) {
        using F = decltype(f);
        return one_minus_exp(F(1e-7));
    }));
    add(evaluate("one_minus_exp", "x=0.5", [](auto f) {
        using F = decltype(f);
        return one_minus_exp(F(0.5));
    }));
    add(evaluate("one_minus_exp", "x=30", [](auto f) {
        using F = decltype(f);
        return one_minus_exp(F(30));
    }));
    add(evaluate("one_minus_exp_over_x", "x=1e-4", [](auto f) {
        using F = decltype(f);
        return one_minus_exp_over_x(F(1e-4));
    }));
    add(evaluate("extinction", "sigma_a=0.1, sigma_s=0.9", [](auto f) {
        using F = decltype(f);
        return extinction(F(0.1), F(0.9));
    }));
    add(evaluate("single_scatter_albedo", "sigma_s=0.9, sigma_t=1", [](auto f) {
        using F = decltype(f);
        return single_scatter_albedo(F(0.9), F(1));
    }));
    add(evaluate("isotropic_phase", "", [](auto f) { return isotropic_phase<decltype(f)>(); }));
    add(evaluate("hg_phase", "cos=0.5, g=0.8", [](auto f) {
        using F = decltype(f);
        return hg_phase(F(0.5), F(0.8));
    }));
    add(evaluate("hg_phase", "cos=1, g=0.9999", [](auto f) {
        using F = decltype(f);
        return hg_phase(F(1), F(0.9999));
    }));
    add(evaluate("hg_phase", "cos=-1, g=-0.999", [](auto f) {
        using F = decltype(f);
        return hg_phase(F(-1), F(-0.999));
    }));
    add(evaluate("dual_lobe_hg_phase", "cos=0.3, g1=0.8, g2=-0.3, w=0.2", [](auto f) {
        using F = decltype(f);
        return dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.3), F(0.2));
    }));
    add(evaluate("sample_hg", "g=0.8, u=0.3", [](auto f) {
        using F = decltype(f);
        return sample_hg(F(0.8), F(0.3));
    }));
    add(evaluate("sample_hg", "g=1e-4, u=0.75", [](auto f) {
        using F = decltype(f);
        return sample_hg(F(1e-4), F(0.75));
    }));
    add(evaluate("direction_from_cos_theta", "axis=(0,0,1), cos=0.6, u=0.125", [](auto f) {
        using F = decltype(f);
        return direction_from_cos_theta(glm::vec<3, F>(F(0), F(0), F(1)), F(0.6), F(0.125));
    }));
    add(evaluate("planck", "483 nm, 6000 K", [](auto f) {
        using F = decltype(f);
        return planck(F(483), F(6000));
    }));
    add(evaluate("planck", "360 nm, 1 K", [](auto f) {
        using F = decltype(f);
        return planck(F(360), F(1));
    }));
    add(evaluate("blackbody_xyz", "1800 K", [](auto f) {
        using F = decltype(f);
        return blackbody_xyz(F(1800));
    }));
    add(evaluate("blackbody_rgb", "6500 K", [](auto f) {
        using F = decltype(f);
        return blackbody_rgb(F(6500));
    }));
    add(evaluate("blackbody_luminance", "3000 K", [](auto f) {
        using F = decltype(f);
        return blackbody_luminance(F(3000));
    }));
    add(evaluate("density_to_temperature", "rho=0.6 in [0.2,1] -> [500,2500] K", [](auto f) {
        using F = decltype(f);
        return density_to_temperature(F(0.6), F(0.2), F(1), F(500), F(2500));
    }));
    add(evaluate("lut_lookup", "1234 K in 32-entry LUT over [1000,3000] K", [](auto f) {
        using F = decltype(f);
        auto lut = build_blackbody_lut<F>(32, F(1000), F(3000));
        return lut_lookup(F(1234), F(1000), F(3000), 32,
                          [&](int i) { return lut[static_cast<std::size_t>(i)]; });
    }));
    add(evaluate("intersect_box", "o=(0.2,0.1,-3), d=+z, box [-1,1]^3 (t_enter)", [](auto f) {
        using F = decltype(f);
        using V = glm::vec<3, F>;
        return intersect_box(ray<F>{V(F(0.2), F(0.1), F(-3)), V(F(0), F(0), F(1))}, V(F(-1)),
                             V(F(1)))
            .t_enter;
    }));
    add(evaluate("shadow_transmittance", "sigma_t=1+y, 8 steps over 1.5", [](auto f) {
        using F = decltype(f);
        using V = glm::vec<3, F>;
        return shadow_transmittance(V(F(0)), V(F(0), F(1), F(0)), F(1.5), 8,
                                    [](const V& p) { return F(1) + p.y; });
    }));
    add(evaluate("march_density_box", "64 steps, sigma_s=2, g=0.6, sun (0.3,0.9,0.3)", [](auto f) {
        using F = decltype(f);
        using V = glm::vec<3, F>;
        ray<F> view{V(F(0.1), F(0.2), F(-3)), glm::normalize(V(F(0.02), F(-0.05), F(1)))};
        auto density = [](const V& p) {
            return F(0.5) + F(0.5) * sin(F(3) * p.x) * cos(F(2) * p.y);
        };
        auto r = march_density_box(
            view, V(F(-1)), V(F(1)), march_settings<F>{64, F(0.5), F(0.01)},
            density_medium<F>{F(0.1), F(2), F(0.6), 8},
            directional_light<F>{glm::normalize(V(F(0.3), F(0.9), F(0.3))), V(F(1))}, density);
        return V(r.radiance.x, r.radiance.y, r.transmittance);
    }));

    std::printf("brume kernels: value in float and in double, and their relative difference\n\n");
    std::printf("%-26s %-46s %-38s %-38s %s\n", "kernel", "inputs", "float", "double", "rel.diff");
    for (const row& r : rows) {
        std::printf("%-26s %-46s %-38s %-38s %.2e\n", r.kernel.c_str(), r.inputs.c_str(),
                    format_values(r.as_float).c_str(), format_values(r.as_double).c_str(),
                    relative_difference(r.as_float, r.as_double));
    }
    std::printf(
        "\n(march_density_box shows radiance r, g and the transmittance; vectors list x, y, z.\n"
        " Part of each difference is the input itself: 0.9999 rounds to 0.99989998f, which moves\n"
        " 1 - g by 1.7e-4 and HG at cos = 1 by 3.3e-4. docs/numerics.md measures the kernels on\n"
        " identical inputs.)\n");
    return 0;
}
