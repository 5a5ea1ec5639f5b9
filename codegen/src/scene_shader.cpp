// scene_shader.cpp - the pixel entry of a scene (scene_shader.hpp).
#include "brume/codegen/scene_shader.hpp"

#include <array>

#include "brume/codegen/passes.hpp"
#include "brume/codegen/symbolic.hpp"

namespace brume::codegen {

std::string scene_uniform_name(const std::string& path) {
    std::string name = "brume_";
    for (char c : path) name += c == '.' ? '_' : c;
    return name;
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
};

/// The emission table as three constant tables of `m` (none without emission).
std::array<std::uint32_t, 3> emission_tables(Module& m, const scenes::scene& s) {
    const std::vector<glm::vec3> table = scenes::emission_table(s);
    std::array<std::uint32_t, 3> tables{};
    if (!table.empty()) {
        std::vector<double> channel(table.size());
        const char* names[3] = {"scene_emission_r", "scene_emission_g", "scene_emission_b"};
        for (int c = 0; c < 3; ++c) {
            for (std::size_t k = 0; k < table.size(); ++k) channel[k] = table[k][c];
            tables[std::size_t(c)] = m.table(names[c], channel.data(), channel.size());
        }
    }
    return tables;
}

/// lut(k): entry k of the tables.
struct table_lut {
    std::array<std::uint32_t, 3> tables;
    Vec3 operator()(const Int& k) const {
        auto channel = [&](int c) {
            return Float::from_node(
                builder::make(Op::Fetch, Type::Float, {k.node()}, tables[std::size_t(c)]));
        };
        return Vec3(channel(0), channel(1), channel(2));
    }
};

void refuse_grid(const scenes::scene& s) {
    if (std::holds_alternative<scenes::density_grid>(s.medium))
        throw Error("a density grid medium has no GPU sampler in this build (render it with "
                    "--backend native)");
}

}  // namespace

std::vector<scene_uniform_value> scene_uniform_values(const scenes::scene& s) {
    std::vector<scene_uniform_value> out;
    (void)scenes::bind_values<float>(s, collecting_source{s, out});
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.path < b.path; });
    return out;
}

std::vector<scene_uniform_value> general_uniform_values(const scenes::scene& s) {
    std::vector<scene_uniform_value> out;
    const collecting_source all{s, out, true};
    (void)scenes::bind_values<float>(s, all);
    (void)scenes::bind_switches<float>(s, all);
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.path < b.path; });
    return out;
}

Function& trace_scene(Module& m, const scenes::scene& s, scenes::form f) {
    refuse_grid(s);
    const table_lut lut{emission_tables(m, s)};
    Entry e(m, "render_scene");
    Int x = e.input<Int>("x");
    Int y = e.input<Int>("y");
    Int w = e.input<Int>("width");
    Int h = e.input<Int>("height");
    const scenes::scene_values<Float> v = scenes::bind_values<Float>(s, traced_source{s});
    auto grid = [](const Vec3&, const Vec3&, const Vec3&) -> Float {
        throw Error("trace_scene: no grid sampler");
    };
    e.output("pixel", scenes::render_scene_pixel<Float>(s, v, x, y, w, h, grid, lut, f));
    return e.finish();
}

Function& trace_general_scene(Module& m, const scenes::scene& s) {
    refuse_grid(s);
    const table_lut lut{emission_tables(m, s)};
    Entry e(m, "render_general");
    Int x = e.input<Int>("x");
    Int y = e.input<Int>("y");
    Int w = e.input<Int>("width");
    Int h = e.input<Int>("height");
    const uniform_source all;
    const scenes::scene_values<Float> v = scenes::bind_values<Float>(s, all);
    const scenes::scene_switches<Float> sw = scenes::bind_switches<Float>(s, all);
    // Without a grid the general shader's grid branch reads nothing (density 0).
    auto grid = [](const Vec3&, const Vec3&, const Vec3&) { return Float(0.0f); };
    if (std::get_if<scenes::blackbody>(&s.emission) == nullptr) {
        auto no_table = [](const Int&) { return Vec3(Float(0.0f), Float(0.0f), Float(0.0f)); };
        e.output("pixel", scenes::render_general_pixel<Float>(sw, v, x, y, w, h, grid, no_table));
    } else {
        e.output("pixel", scenes::render_general_pixel<Float>(sw, v, x, y, w, h, grid, lut));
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
    return r;
}

}  // namespace brume::codegen
