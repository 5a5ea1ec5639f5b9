// scene_shader.cpp - the pixel entry of a scene (scene_shader.hpp).
#include "brume/codegen/scene_shader.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "brume/codegen/passes.hpp"
#include "brume/codegen/symbolic.hpp"

namespace brume::codegen {

std::string scene_uniform_name(const std::string& path) {
    std::string name = "brume_";
    for (char c : path) name += c == '.' ? '_' : c;
    return name;
}

std::string tan_half_angle_path(const std::string& path) {
    const std::size_t dot = path.rfind('.');
    const std::size_t at = dot == std::string::npos ? 0 : dot + 1;
    return path.substr(0, at) + "tan_half_" + path.substr(at);
}

namespace {

/// Tweakable paths become uniforms, the rest literals.
struct traced_source {
    const scenes::scene& s;
    bool tweak(const char* path) const { return s.tweakable.count(path) != 0; }
    Float real(const char* path, double x) const {
        return tweak(path) ? uniform<Float>(scene_uniform_name(path)) : Float(x);
    }
    Int integer(const char* path, int x) const {
        return tweak(path) ? uniform<Int>(scene_uniform_name(path)) : Int(x);
    }
    Vec3 vector(const char* path, const glm::dvec3& x) const {
        return tweak(path) ? uniform<Vec3>(scene_uniform_name(path))
                           : Vec3(Float(x.x), Float(x.y), Float(x.z));
    }
    Float tan_half_angle(const char* path, double degrees) const {
        if (tweak(path))
            return tan(uniform<Float>(scene_uniform_name(path)) *
                       Float(3.14159265358979323846 / 360.0));
        return Float(std::tan(degrees * (3.14159265358979323846 / 360.0)));
    }
};

/// Every value a uniform: the general shader.
struct uniform_source {
    Float real(const char* path, double) const { return uniform<Float>(scene_uniform_name(path)); }
    Int integer(const char* path, int) const { return uniform<Int>(scene_uniform_name(path)); }
    Vec3 vector(const char* path, const glm::dvec3&) const {
        return uniform<Vec3>(scene_uniform_name(path));
    }
    Bool boolean(const char* path, bool) const {
        return uniform<Int>(scene_uniform_name(path)) != Int(0);
    }
    /// The tangent itself, computed by the host (tan_half_angle_path): the general shader
    /// takes no tan() of its own, so it computes what the native render computes.
    Float tan_half_angle(const char* path, double) const {
        return uniform<Float>(scene_uniform_name(tan_half_angle_path(path)));
    }
};

/// Records the values that become uniforms (the tweakables, or all) by path.
struct collecting_source {
    const scenes::scene& s;
    std::vector<scene_uniform_value>& out;
    bool all = false;
    void add(const char* path, scene_uniform_value v) const {
        if (!all && s.tweakable.count(path) == 0) return;
        v.path = path;
        v.uniform = scene_uniform_name(path);
        out.push_back(std::move(v));
    }
    float real(const char* path, double x) const {
        add(path, {"", "", false, 0, {float(x)}});
        return float(x);
    }
    int integer(const char* path, int x) const {
        add(path, {"", "", true, x, {}});
        return x;
    }
    glm::vec3 vector(const char* path, const glm::dvec3& x) const {
        add(path, {"", "", false, 0, {float(x.x), float(x.y), float(x.z)}});
        return glm::vec3(x);
    }
    bool boolean(const char* path, bool x) const {
        add(path, {"", "", true, x ? 1 : 0, {}});
        return x;
    }
    float tan_half_angle(const char* path, double degrees) const {
        // A tweakable angle's uniform holds the angle and the shader takes its tan; the general
        // shader's holds the tangent (uniform_source).
        if (!all) return real(path, degrees);
        const double t = std::tan(degrees * (3.14159265358979323846 / 360.0));
        const std::string derived = tan_half_angle_path(path);
        add(derived.c_str(), {"", "", false, 0, {float(t)}});
        return float(t);
    }
};

/// The inputs of a pixel entry (emit.hpp): x, y, width, height.
std::array<Int, 4> pixel_inputs(Entry& e) {
    Int x = e.input<Int>("x");
    Int y = e.input<Int>("y");
    Int w = e.input<Int>("width");
    Int h = e.input<Int>("height");
    return {x, y, w, h};
}

/// lut(k): entry k of the emission table, texelFetch of the 2D texture (width = entries,
/// height 1, RGBA) scene_emission_sampler. A texture, not a constant array: a dynamically
/// indexed constant array is copied per access by glslang's SPIR-V and costs lavapipe 60x.
struct texture_lut {
    Vec3 operator()(const Int& k) const {
        const sampler2d tex(scene_emission_sampler, 4);
        const Int row(0);
        return Vec3(tex.fetch(k, row, 0), tex.fetch(k, row, 1), tex.fetch(k, row, 2));
    }
};

/// grid(p, box_min, box_max): the raw density of the scene's grid from its sampler.
struct sampled_grid {
    const scenes::density_grid* g = nullptr;
    Float operator()(const Vec3& p, const Vec3& lo, const Vec3& hi) const {
        if (!g) return Float(0.0f);
        const sampler3d tex(scene_grid_sampler);
        switch (g->filter) {
            case scenes::grid_filter::exact:
                return sample_grid_exact<Float>(tex, p, lo, hi, Int(g->dimensions[0]),
                                                Int(g->dimensions[1]), Int(g->dimensions[2]));
            case scenes::grid_filter::linear_r8:
                return sample_grid_filtered<Float>(tex, p, lo, hi) * Float(r8_grid_scale(*g));
            case scenes::grid_filter::linear_r16f:
                break;
        }
        return sample_grid_filtered<Float>(tex, p, lo, hi);
    }
};

}  // namespace

std::vector<scene_uniform_value> scene_uniform_values(const scenes::scene& s) {
    std::vector<scene_uniform_value> out;
    (void)scenes::bind_values<float>(s, collecting_source{s, out});
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
    return out;
}

std::vector<scene_uniform_value> general_uniform_values(const scenes::scene& s) {
    std::vector<scene_uniform_value> out;
    const collecting_source all{s, out, true};
    (void)scenes::bind_values<float>(s, all);
    (void)scenes::bind_switches<float>(s, all);
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
    return out;
}

float r8_grid_scale(const scenes::density_grid& g) {
    float top = 0.0f;
    for (float d : g.densities) top = std::max(top, d);
    return top > 0.0f ? top : 1.0f;
}

Function& trace_scene(Module& m, const scenes::scene& s, scenes::form f) {
    const texture_lut lut;
    Entry e(m, "render_scene");
    const auto [x, y, w, h] = pixel_inputs(e);
    const scenes::scene_values<Float> v = scenes::bind_values<Float>(s, traced_source{s});
    const sampled_grid grid{std::get_if<scenes::density_grid>(&s.medium)};
    e.output("pixel", scenes::render_scene_pixel<Float>(s, v, x, y, w, h, grid, lut, f));
    return e.finish();
}

Function& trace_general_scene(Module& m, const scenes::scene& s) {
    const texture_lut lut;
    Entry e(m, "render_general");
    const auto [x, y, w, h] = pixel_inputs(e);
    const uniform_source all;
    const scenes::scene_values<Float> v = scenes::bind_values<Float>(s, all);
    const scenes::scene_switches<Float> sw = scenes::bind_switches<Float>(s, all);
    // The grid branch reads the scene's grid exactly (texelFetch) with its dimensions as
    // uniforms; without a grid it reads nothing (density 0) and declares no sampler.
    const auto* g = std::get_if<scenes::density_grid>(&s.medium);
    auto grid = [&](const Vec3& p, const Vec3& lo, const Vec3& hi) {
        if (!g) return Float(0.0f);
        const sampler3d tex(scene_grid_sampler);
        return sample_grid_exact<Float>(tex, p, lo, hi, sw.grid_nx, sw.grid_ny, sw.grid_nz);
    };
    // Always marched with brume's integrator: the general shader holds no closed form and no
    // recipe (scenes::pixel_method).
    const scenes::pixel_method marched{scenes::form::marched, scenes::integrator::brume};
    if (std::get_if<scenes::blackbody>(&s.emission) == nullptr) {
        auto no_table = [](const Int&) { return Vec3(Float(0.0f), Float(0.0f), Float(0.0f)); };
        e.output("pixel", scenes::render_pixel<Float>(sw, v, x, y, w, h, grid, no_table, marched));
    } else {
        e.output("pixel", scenes::render_pixel<Float>(sw, v, x, y, w, h, grid, lut, marched));
    }
    return e.finish();
}

ir_summary summarize(const Module& m, const Function& entry) {
    ir_summary r;
    const std::vector<std::uint32_t> fns = reachable_functions(m, {entry.id});
    auto count = [&](const Function& fn) {
        r.loops += count_live(fn, Op::Loop);
        r.nodes += dead_code(fn).live_count();
    };
    count(entry);
    std::vector<std::uint32_t> all{entry.id};
    for (std::uint32_t id : fns) {
        const Function& fn = *m.functions[id];
        if (fn.id == entry.id) continue;
        r.functions.insert(fn.name);
        count(fn);
        all.push_back(id);
    }
    const Uses uses = module_uses(m, all);
    r.tables = uses.tables.size();
    for (std::uint32_t u : uses.uniforms) r.uniforms.insert(m.uniforms[u].name);
    for (std::uint32_t t : uses.samplers) r.samplers.insert(m.samplers[t].name);
    return r;
}

}  // namespace brume::codegen
