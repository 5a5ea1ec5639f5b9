// library.cpp - brume's public kernels as shader functions (see library.hpp).
#include "brume/codegen/library.hpp"

#include <functional>
#include <set>
#include <map>
#include <tuple>
#include <utility>

#include <brume/brume.hpp>

#include "brume/codegen/reference_media.hpp"
#include "brume/codegen/symbolic.hpp"

namespace brume::codegen {

namespace {

using brume::directional_light;
using brume::march_settings;
using brume::medium_sample;
using brume::ray;

// ---- helpers ---------------------------------------------------------------------------

/// The entry's inputs, created in order (braced initialisation is sequenced).
template <class... T, std::size_t... I>
std::tuple<T...> inputs_in_order(Entry& e, std::index_sequence<I...>) {
    return std::tuple<T...>{e.input<T>("in" + std::to_string(I))...};
}
template <class... T>
std::tuple<T...> inputs(Entry& e) {
    return inputs_in_order<T...>(e, std::index_sequence_for<T...>{});
}

template <class R>
void outputs(Entry& e, const R& r) {
    e.output("result", r);
}
template <class... Ts>
void outputs(Entry& e, const std::tuple<Ts...>& t) {
    int k = 0;
    std::apply(
        [&](const auto&... v) {
            ((e.output(k == 0 ? "result" : "out" + std::to_string(k), v), ++k), ...);
        },
        t);
}

/// The external functions, as the callables the kernels take.
extern_function<Float(Vec3)> density_fn() { return {"density", {"p"}}; }
extern_function<Float(Vec3)> sigma_t_fn() { return {"sigma_t", {"p"}}; }
extern_function<Vec2(Vec3)> medium_coefficients_fn() { return {"medium_coefficients", {"p"}}; }
extern_function<Vec3(Vec3)> medium_emission_fn() { return {"medium_emission", {"p"}}; }
extern_function<Vec3(Vec3)> in_scattering_fn() { return {"in_scattering", {"p"}}; }
extern_function<Vec3(Int)> lut_entry_fn() { return {"lut_entry", {"k"}}; }

Vec4 radiance_and_transmittance(const brume::march_result<Float>& r) {
    return Vec4(r.radiance.x, r.radiance.y, r.radiance.z, r.transmittance);
}

struct Kernel {
    KernelInfo info;
    std::function<void(Entry&)> trace;
};

void append_render_kernels(std::vector<Kernel>& k);  // noise, camera, cloud render (end of file)

std::vector<Kernel> make_kernels() {
    std::vector<Kernel> k;
    auto add = [&](std::string name, std::string header, std::vector<std::string> doc,
                   std::vector<std::string> externs, std::function<void(Entry&)> trace) {
        k.push_back(Kernel{
            KernelInfo{std::move(name), std::move(header), std::move(doc), std::move(externs)},
            std::move(trace)});
    };

    // ---- transmittance.hpp ----
    add("one_minus_exp", "transmittance.hpp",
        {"1 - exp(-x), the fraction of light a layer of optical depth x removes; accurate for",
         "small |x| (Taylor series below ln 2, no expm1 needed). Any x, including +inf (gives 1)."},
        {}, [](Entry& e) {
            auto [x] = inputs<Float>(e);
            outputs(e, brume::one_minus_exp(x));
        });
    add("one_minus_exp_over_x", "transmittance.hpp",
        {"(1 - exp(-x))/x, the mean transmittance across a layer of optical depth x; exactly 1",
         "at x = 0, 0 at +inf. The in-step factor of the energy-conserving march."},
        {}, [](Entry& e) {
            auto [x] = inputs<Float>(e);
            outputs(e, brume::one_minus_exp_over_x(x));
        });
    add("optical_depth", "transmittance.hpp",
        {"Optical depth sigma_t * distance of a homogeneous segment [dimensionless]; exactly 0",
         "when either factor is 0. sigma_t [1/scene unit] >= 0, distance [scene units] >= 0."},
        {}, [](Entry& e) {
            auto [s, d] = inputs<Float, Float>(e);
            outputs(e, function(
                           "optical_depth", {"sigma_t", "distance"},
                           [](Float a, Float b) { return brume::optical_depth(a, b); }, s, d));
        });
    add("transmittance", "transmittance.hpp",
        {"Beer-Lambert transmittance exp(-sigma_t * distance) of a homogeneous segment;",
         "exactly 1 when sigma_t or distance is 0. sigma_t [1/scene unit], distance [scene "
         "units]."},
        {}, [](Entry& e) {
            auto [s, d] = inputs<Float, Float>(e);
            outputs(e, brume::transmittance(s, d));
        });
    add("transmittance_from_optical_depth", "transmittance.hpp",
        {"Transmittance exp(-tau) of an accumulated optical depth tau >= 0."}, {}, [](Entry& e) {
            auto [t] = inputs<Float>(e);
            outputs(e, function(
                           "transmittance_from_optical_depth", {"tau"},
                           [](Float a) { return brume::transmittance_from_optical_depth(a); }, t));
        });
    add("accumulate_optical_depth", "transmittance.hpp",
        {"tau + optical_depth(sigma_t, distance): adds a homogeneous segment to a running optical "
         "depth."},
        {}, [](Entry& e) {
            auto [t, s, d] = inputs<Float, Float, Float>(e);
            outputs(e, function(
                           "accumulate_optical_depth", {"tau", "sigma_t", "distance"},
                           [](Float a, Float b, Float c) {
                               return brume::accumulate_optical_depth(a, b, c);
                           },
                           t, s, d));
        });

    // ---- phase.hpp ----
    add("isotropic_phase", "phase.hpp", {"Isotropic phase function 1/(4 pi) [1/sr]."}, {},
        [](Entry& e) { outputs(e, brume::isotropic_phase<Float>()); });
    add("hg_phase", "phase.hpp",
        {"Henyey-Greenstein phase function (1 - g^2) / (4 pi (1 + g^2 - 2 g cos_theta)^1.5) "
         "[1/sr],",
         "in a cancellation-free form accurate up to |g| = 0.9999 without clamping g.",
         "cos_theta: cosine between incident and scattered propagation directions (1 = forward);",
         "g in (-1, 1), g > 0 scatters forward."},
        {}, [](Entry& e) {
            auto [c, g] = inputs<Float, Float>(e);
            outputs(e, brume::hg_phase(c, g));
        });
    add("dual_lobe_hg_phase", "phase.hpp",
        {"(1 - blend) * hg_phase(cos_theta, g1) + blend * hg_phase(cos_theta, g2) [1/sr];",
         "typically g1 > 0 (forward lobe), g2 < 0 (back-scatter), blend in [0, 1]."},
        {}, [](Entry& e) {
            auto [c, g1, g2, w] = inputs<Float, Float, Float, Float>(e);
            outputs(e, brume::dual_lobe_hg_phase(c, g1, g2, w));
        });
    add("sample_hg", "phase.hpp",
        {"Samples cos_theta from Henyey-Greenstein by inversion: for u uniform in [0, 1] the "
         "result",
         "has density 2 pi hg_phase(cos_theta, g) on [-1, 1]; stable at g -> 0 and |g| -> 1."},
        {}, [](Entry& e) {
            auto [g, u] = inputs<Float, Float>(e);
            outputs(e, brume::sample_hg(g, u));
        });
    add("direction_from_cos_theta", "phase.hpp",
        {"Unit direction at angle acos(cos_theta) from the unit vector axis, azimuth",
         "2 pi (u - 1/2) in [-pi, pi] (branch-free orthonormal basis of Duff et al. 2017)."},
        {}, [](Entry& e) {
            auto [axis, c, u] = inputs<Vec3, Float, Float>(e);
            outputs(e, function(
                           "direction_from_cos_theta", {"axis", "cos_theta", "u"},
                           [](Vec3 a, Float b, Float d) {
                               return brume::direction_from_cos_theta(a, b, d);
                           },
                           axis, c, u));
        });

    // ---- medium.hpp ----
    add("extinction", "medium.hpp", {"Extinction sigma_a + sigma_s [1/scene unit]."}, {},
        [](Entry& e) {
            auto [a, s] = inputs<Float, Float>(e);
            outputs(e, function(
                           "extinction", {"sigma_a", "sigma_s"},
                           [](Float x, Float y) { return brume::extinction(x, y); }, a, s));
        });
    add("single_scatter_albedo", "medium.hpp",
        {"Single-scatter albedo sigma_s / sigma_t, 0 where sigma_t is 0 (never 0/0)."}, {},
        [](Entry& e) {
            auto [s, t] = inputs<Float, Float>(e);
            outputs(e,
                    function(
                        "single_scatter_albedo", {"sigma_s", "sigma_t"},
                        [](Float x, Float y) { return brume::single_scatter_albedo(x, y); }, s, t));
        });

    // ---- emission.hpp ----
    add("planck", "emission.hpp",
        {"Planck spectral radiance B(wavelength, T) [W sr^-1 m^-2 nm^-1] at wavelength_nm [nm] and",
         "kelvin [K]; never overflows (0 at low T, Rayleigh-Jeans at high T). SI 2019 constants."},
        {}, [](Entry& e) {
            auto [l, t] = inputs<Float, Float>(e);
            outputs(e, brume::planck(l, t));
        });
    add("blackbody_xyz", "emission.hpp",
        {"CIE 1931 XYZ of a blackbody at kelvin [K], normalised to Y = 1: a 95-band sum over the",
         "colour-matching functions (360-830 nm, 5 nm) with weights relative to the 830 nm band."},
        {}, [](Entry& e) {
            auto [t] = inputs<Float>(e);
            outputs(e, brume::blackbody_xyz(t));
        });
    add("blackbody_rgb", "emission.hpp",
        {"Linear sRGB (Rec. 709, D65) of a blackbody at kelvin [K], luminance Y = 1, every",
         "component >= 0 (out-of-gamut colours desaturated toward white)."},
        {}, [](Entry& e) {
            auto [t] = inputs<Float>(e);
            outputs(e, brume::blackbody_rgb(t));
        });
    add("blackbody_luminance", "emission.hpp",
        {"Integral of B(wavelength, kelvin) * ybar over 360-830 nm [W sr^-1 m^-2] (rectangle rule,",
         "5 nm); multiply by 683 lm/W for cd/m^2."},
        {}, [](Entry& e) {
            auto [t] = inputs<Float>(e);
            outputs(e, brume::blackbody_luminance(t));
        });
    add("density_to_temperature", "emission.hpp",
        {"Linear, clamped remap of density in [density_lo, density_hi] to a temperature in",
         "[kelvin_lo, kelvin_hi] [K]; density_hi == density_lo gives a step, never NaN."},
        {}, [](Entry& e) {
            auto [d, dl, dh, tl, th] = inputs<Float, Float, Float, Float, Float>(e);
            outputs(e, brume::density_to_temperature(d, dl, dh, tl, th));
        });
    add("lut_lookup", "emission.hpp",
        {"Linear interpolation in a table of `entries` colours at evenly spaced temperatures over",
         "[kelvin_lo, kelvin_hi], clamped to the end entries; reads entry k through "
         "brume_lut_entry(k)."},
        {"lut_entry"}, [](Entry& e) {
            auto [t, lo, hi, n] = inputs<Float, Float, Float, Int>(e);
            outputs(e, function(
                           "lut_lookup", {"kelvin", "kelvin_lo", "kelvin_hi", "entries"},
                           [](Float a, Float b, Float c, Int d) {
                               return brume::lut_lookup(a, b, c, d, lut_entry_fn());
                           },
                           t, lo, hi, n));
        });

    // ---- geometry.hpp ----
    add("intersect_box", "geometry.hpp",
        {"Ray-box intersection (slab method): returns whether the ray origin + t * direction",
         "overlaps [box_min, box_max] for some t >= 0, with the parametric interval in t_enter,",
         "t_exit (t_enter < 0 when the origin is inside). Handles +-0 direction components."},
        {}, [](Entry& e) {
            auto [o, d, lo, hi] = inputs<Vec3, Vec3, Vec3, Vec3>(e);
            outputs(
                e,
                function(
                    "intersect_box",
                    {"origin", "direction", "box_min", "box_max", "t_enter", "t_exit"},
                    [](Vec3 a, Vec3 b, Vec3 c, Vec3 f) {
                        brume::box_interval<Float> s = brume::intersect_box(ray<Float>{a, b}, c, f);
                        return std::make_tuple(s.hit, s.t_enter, s.t_exit);
                    },
                    o, d, lo, hi));
        });

    // ---- march.hpp ----
    add("shadow_transmittance", "march.hpp",
        {"Transmittance from position toward a directional light over distance, midpoint rule with",
         "steps samples of brume_sigma_t(p): exp(-sum sigma_t(position + to_light (j + 1/2) ds) "
         "ds)."},
        {"sigma_t"}, [](Entry& e) {
            auto [p, l, d, n] = inputs<Vec3, Vec3, Float, Int>(e);
            outputs(e, function(
                           "shadow_transmittance", {"position", "to_light", "distance", "steps"},
                           [](Vec3 a, Vec3 b, Float c, Int f) {
                               return brume::shadow_transmittance(a, b, c, f, sigma_t_fn());
                           },
                           p, l, d, n));
        });
    add("march", "march.hpp",
        {"Front-to-back ray march of origin + t * direction over [t_min, t_max] in `steps` equal",
         "steps sampled at (i + offset) * dt, energy-conserving in-step integration (Hillaire "
         "2015),",
         "stopping once transmittance < exit_transmittance. Medium from brume_medium_coefficients",
         "(x = sigma_a, y = sigma_s) and brume_medium_emission, source from brume_in_scattering.",
         "Returns vec4(radiance, transmittance): composite as rgb + a * background."},
        {"medium_coefficients", "medium_emission", "in_scattering"}, [](Entry& e) {
            auto [o, d, t0, t1, n, off, ex] =
                inputs<Vec3, Vec3, Float, Float, Int, Float, Float>(e);
            outputs(e, function(
                           "march",
                           {"origin", "direction", "t_min", "t_max", "steps", "offset",
                            "exit_transmittance"},
                           [](Vec3 a, Vec3 b, Float c, Float f, Int g, Float h, Float k) {
                               auto coefficients = medium_coefficients_fn();
                               auto emission = medium_emission_fn();
                               auto medium = [&](const Vec3& p) {
                                   Vec2 s = coefficients(p);
                                   return medium_sample<Float>{s.x, s.y, emission(p)};
                               };
                               return radiance_and_transmittance(brume::march(
                                   ray<Float>{a, b}, c, f, march_settings<Float>{g, h, k}, medium,
                                   in_scattering_fn()));
                           },
                           o, d, t0, t1, n, off, ex));
        });
    add("march_density_box", "march.hpp",
        {"The common case in one call: the density field brume_density(p) inside [box_min, "
         "box_max]",
         "(sigma_a, sigma_s per unit density), lit by a directional light (to_light unit, "
         "irradiance)",
         "with Henyey-Greenstein phase hg_g and shadow rays of shadow_steps samples to the box "
         "exit.",
         "Returns vec4(radiance, transmittance); a ray that misses the box gives (0, 0, 0, 1)."},
        {"density"}, [](Entry& e) {
            auto [o, d, lo, hi, n, off, ex, sa, ss, g, sn, l, irr] =
                inputs<Vec3, Vec3, Vec3, Vec3, Int, Float, Float, Float, Float, Float, Int, Vec3,
                       Vec3>(e);
            outputs(e, function(
                           "march_density_box",
                           {"origin", "direction", "box_min", "box_max", "steps", "offset",
                            "exit_transmittance", "sigma_a", "sigma_s", "hg_g", "shadow_steps",
                            "to_light", "irradiance"},
                           [](Vec3 a, Vec3 b, Vec3 c, Vec3 f, Int h, Float k, Float m, Float p,
                              Float q, Float r, Int s, Vec3 t, Vec3 u) {
                               return radiance_and_transmittance(brume::march_density_box(
                                   ray<Float>{a, b}, c, f, march_settings<Float>{h, k, m},
                                   brume::density_medium<Float>{p, q, r, s},
                                   directional_light<Float>{t, u}, density_fn()));
                           },
                           o, d, lo, hi, n, off, ex, sa, ss, g, sn, l, irr));
        });
    append_render_kernels(k);
    return k;
}

const std::vector<Kernel>& registry() {
    static const std::vector<Kernel> k = make_kernels();
    return k;
}

}  // namespace

const std::vector<KernelInfo>& kernels() {
    static const std::vector<KernelInfo> infos = [] {
        std::vector<KernelInfo> v;
        for (const Kernel& k : registry()) v.push_back(k.info);
        return v;
    }();
    return infos;
}

const std::vector<ExternInfo>& extern_functions() {
    static const std::vector<ExternInfo> e = {
        {"density",
         {"Density field for march_density_box at scene position p (unit-less multiplier of",
          "sigma_a and sigma_s), >= 0."}},
        {"sigma_t",
         {"Extinction coefficient [1/scene unit] at scene position p, >= 0, for "
          "shadow_transmittance."}},
        {"medium_coefficients",
         {"Medium for march at scene position p: vec2(sigma_a, sigma_s) [1/scene unit], >= 0."}},
        {"medium_emission",
         {"Emitted radiance Le at scene position p for march (the source term is sigma_a * Le)."}},
        {"in_scattering",
         {"In-scattered radiance per unit sigma_s at scene position p for march",
          "(phase function times incident radiance)."}},
        {"lut_entry", {"Entry k (0 <= k < entries) of the colour table read by lut_lookup."}},
    };
    return e;
}

const KernelInfo* find_kernel(const std::string& name) {
    for (const KernelInfo& k : kernels())
        if (k.name == name) return &k;
    return nullptr;
}

std::string kernel_list() {
    std::string s;
    for (const KernelInfo& k : kernels()) s += (s.empty() ? "" : ", ") + k.name;
    return s;
}

TracedKernel trace_kernel(Module& m, const std::string& name) {
    const Kernel* kernel = nullptr;
    for (const Kernel& k : registry())
        if (k.info.name == name) kernel = &k;
    if (kernel == nullptr)
        throw Error("unknown kernel '" + name + "'; valid kernels: " + kernel_list());

    Entry e(m, name);
    kernel->trace(e);
    Function& entry = e.finish();
    TracedKernel t;
    t.entry = &entry;
    for (auto it = m.order.rbegin(); it != m.order.rend(); ++it)
        if (m.functions[*it]->name == name && !m.functions[*it]->defines_extern) {
            t.function = m.functions[*it].get();
            break;
        }
    if (t.function == nullptr)
        throw Error("internal: kernel '" + name + "' did not trace a function brume_" + name);
    // The entry's interface carries the function's names. A struct parameter of the function
    // is the entry's inputs of its leaf fields, in order, each named by its field (`eye`), or
    // by its path (`scene_camera_eye`) should two leaf names of the entry coincide.
    const Function& f = *t.function;
    if (f.outputs.size() != entry.outputs.size())
        throw Error("internal: entry of '" + name + "' does not match brume_" + name);
    std::vector<std::string> short_names, long_names;
    std::vector<Shape> shapes;
    std::function<void(const StructDecl&, const std::string&)> leaves =
        [&](const StructDecl& d, const std::string& path) {
            for (const StructField& fd : d.fields) {
                if (fd.structure != none) {
                    leaves(m.structs[fd.structure], path + "_" + fd.name);
                    continue;
                }
                short_names.push_back(fd.name);
                long_names.push_back(path + "_" + fd.name);
                shapes.push_back(fd.shape);
            }
        };
    for (const Port& p : f.params) {
        if (p.structure != none) {
            leaves(m.structs[p.structure], p.name);
            continue;
        }
        short_names.push_back(p.name);
        long_names.push_back(p.name);
        shapes.push_back(p.shape);
    }
    if (shapes.size() != entry.params.size())
        throw Error("internal: entry of '" + name + "' does not match brume_" + name);
    const bool unique = std::set<std::string>(short_names.begin(), short_names.end()).size() ==
                        short_names.size();
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        if (!(shapes[k] == entry.params[k].shape))
            throw Error("internal: entry input mismatch for '" + name + "'");
        entry.params[k].name = unique ? short_names[k] : long_names[k];
    }
    for (std::size_t k = 1; k < f.outputs.size(); ++k) entry.outputs[k].name = f.outputs[k].name;
    return t;
}

void define_reference_externs(Module& m, const std::vector<std::string>& names) {
    namespace ref = brume::reference_media;
    for (const std::string& n : names) {
        if (n == "density")
            density_fn().define(m, [](const Vec3& p) { return ref::density<Float>(p); });
        else if (n == "sigma_t")
            sigma_t_fn().define(m, [](const Vec3& p) { return ref::sigma_t<Float>(p); });
        else if (n == "medium_coefficients")
            medium_coefficients_fn().define(
                m, [](const Vec3& p) { return ref::medium_coefficients<Float>(p); });
        else if (n == "medium_emission")
            medium_emission_fn().define(
                m, [](const Vec3& p) { return ref::medium_emission<Float>(p); });
        else if (n == "in_scattering")
            in_scattering_fn().define(m,
                                      [](const Vec3& p) { return ref::in_scattering<Float>(p); });
        else if (n == "lut_entry")
            lut_entry_fn().define(m, [](const Int& k) { return ref::lut_entry<Float>(k); });
        else
            throw Error("no reference definition for external function '" + n + "'");
    }
}

}  // namespace brume::codegen

// =============================================================================================
// Noise, camera and the cloud render pixel (noise.hpp, camera.hpp, render/). Appended section:
// these kernels are registered by append_render_kernels(), called at the end of make_kernels().
// brume_render_cloud_pixel is traced by codegen/include/brume/codegen/traced_cloud.hpp, shared
// with the renderer's pixel shaders (render/src/renderer.cpp); its composition is
// brume::render_cloud_pixel in include/brume/render.hpp.
// =============================================================================================

#include "brume/codegen/traced_cloud.hpp"

namespace brume::codegen {
namespace {

void append_render_kernels(std::vector<Kernel>& k) {
    auto add = [&](std::string name, std::string header, std::vector<std::string> doc,
                   std::function<void(Entry&)> trace) {
        k.push_back(Kernel{KernelInfo{std::move(name), std::move(header), std::move(doc), {}},
                           std::move(trace)});
    };

    // ---- noise.hpp ----
    add("hash_pcg", "noise.hpp",
        {"32-bit integer hash (PCG output permutation of one LCG step, Jarzynski & Olano 2020),",
         "a bijection on uint, all arithmetic modulo 2^32: bit-identical on every GPU and "
         "natively."},
        [](Entry& e) {
            auto [v] = inputs<UInt>(e);
            outputs(e, brume::hash_pcg<Float>(v));
        });
    add("hash_lattice", "noise.hpp",
        {"Hash of the integer lattice point (x, y, z): hash_pcg(x + hash_pcg(y + hash_pcg(z)))",
         "with ints reinterpreted as uint (negative coordinates wrap modulo 2^32)."},
        [](Entry& e) {
            auto [x, y, z] = inputs<Int, Int, Int>(e);
            outputs(e, function(
                           "hash_lattice", {"x", "y", "z"},
                           [](Int a, Int b, Int c) { return brume::hash_lattice<Float>(a, b, c); },
                           x, y, z));
        });
    add("lattice_value", "noise.hpp",
        {"The lattice value in [0, 1) at integer point (x, y, z): the top 24 bits of",
         "hash_lattice(x, y, z) times 2^-24, exact in float."},
        [](Entry& e) {
            auto [x, y, z] = inputs<Int, Int, Int>(e);
            outputs(e, function(
                           "lattice_value", {"x", "y", "z"},
                           [](Int a, Int b, Int c) { return brume::lattice_value<Float>(a, b, c); },
                           x, y, z));
        });
    add("value_noise", "noise.hpp",
        {"Value noise in [0, 1) at p [scene units, one lattice cell per unit]: trilinear",
         "interpolation of lattice values with the fade f^2 (3 - 2 f). |p| < 2^31 per component."},
        [](Entry& e) {
            auto [p] = inputs<Vec3>(e);
            outputs(e, brume::value_noise<Float>(p));
        });
    add("cloud_density", "noise.hpp",
        {"Procedural cumulus puff (dimensionless density, multiplies sigma_a and sigma_s):",
         "max(0, fbm(2.5 p) - 0.3 - 0.9 (|p| - 0.55)) * 4 with 4 octaves of value noise;",
         "zero outside |p| of about 1."},
        [](Entry& e) {
            auto [p] = inputs<Vec3>(e);
            outputs(e, brume::cloud_density<Float>(p));
        });

    // ---- camera.hpp ----
    add("camera_ray", "camera.hpp",
        {"Unit direction of the pinhole-camera ray through the centre of pixel (x, y) of a",
         "width x height image (pixel (0, 0) top-left, x right, y down); the ray starts at eye.",
         "tan_half_fov_y = tan(vertical field of view / 2); up must not be parallel to the view."},
        [](Entry& e) {
            auto [eye, target, up, t, x, y, w, h] =
                inputs<Vec3, Vec3, Vec3, Float, Int, Int, Int, Int>(e);
            outputs(e, function(
                           "camera_ray",
                           {"eye", "target", "up", "tan_half_fov_y", "x", "y", "width", "height"},
                           [](Vec3 a, Vec3 b, Vec3 c, Float d, Int px, Int py, Int pw, Int ph) {
                               return brume::camera_ray(brume::pinhole_camera<Float>{a, b, c, d},
                                                        px, py, pw, ph)
                                   .direction;
                           },
                           eye, target, up, t, x, y, w, h));
        });

    // ---- render.hpp ----
    add("render_cloud_pixel", "render.hpp",
        {"One pixel of a procedural cloud: the camera_ray through pixel (x, y) marched through",
         "cloud_density inside [box_min, box_max] as march_density_box does (steps primary steps "
         "at",
         "offset, exit below exit_transmittance; sigma_a, sigma_s per unit density, HG hg_g,",
         "shadow_steps shadow samples toward to_light, sun irradiance). Returns vec4(radiance,",
         "transmittance)."},
        [](Entry& e) {
            auto [x, y, w, h, eye, target, up, t, lo, hi, n, off, ex, sa, ss, g, sn, l, irr] =
                inputs<Int, Int, Int, Int, Vec3, Vec3, Vec3, Float, Vec3, Vec3, Int, Float, Float,
                       Float, Float, Float, Int, Vec3, Vec3>(e);
            const brume::cloud_scene<Float> scene{
                brume::pinhole_camera<Float>{eye, target, up, t},
                lo,
                hi,
                march_settings<Float>{n, off, ex},
                brume::density_medium<Float>{sa, ss, g, sn},
                directional_light<Float>{l, irr},
            };
            outputs(e, render_cloud_pixel_call(x, y, w, h, scene));
        });
}

}  // namespace
}  // namespace brume::codegen
