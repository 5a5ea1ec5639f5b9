// The JSON writer of brume::scene, driven by the schema's rows (brume/scene_schema.hpp).
#include <brume/scene_io/write.hpp>

#include <brume/scene_io/load.hpp>

#include <algorithm>
#include <functional>

#include <nlohmann/json.hpp>

namespace brume::scene_io {

namespace {

using json = nlohmann::ordered_json;
using scenes::key_type;
using scenes::scene_key;

json vector_json(const scenes::vec3& v) { return json::array({v.x, v.y, v.z}); }

/// The variant of the object at `section` in `s`: its "type" row's choice, "" without one.
std::string variant_of(const scenes::scene& s, const std::string& section) {
    const scene_key* type = scenes::find_key(section + ".type");
    return type && type->chosen ? std::string(type->chosen(s)) : std::string();
}

/// The object at `section` with the rows `keep` accepts; an empty object where none is written.
json object_of(const scenes::scene& s, const std::string& section,
               const std::function<bool(const scene_key&)>& keep) {
    scenes::scene& m = const_cast<scenes::scene&>(s);  // the accessors only locate
    json out = json::object();
    const std::string variant = variant_of(s, section);
    for (const scene_key* k : scenes::keys_of(section, variant)) {
        const std::string name(k->name()), path(k->path);
        if (k->type == key_type::object) {
            json inner = object_of(s, path, keep);
            if (!inner.empty()) out[name] = std::move(inner);
            continue;
        }
        if (!keep(*k)) continue;
        if (k->type == key_type::number_or_choice) {  // march.offset: a number, or the choice
            if (const double* v = k->real(m))
                out[name] = *v;
            else
                out[name] = std::string(k->choices.front());
        } else if (k->real) {
            if (const double* v = k->real(m)) out[name] = *v;
        } else if (k->integer) {
            if (const int* v = k->integer(m)) out[name] = *v;
        } else if (k->vector) {
            if (const scenes::vec3* v = k->vector(m)) out[name] = vector_json(*v);
        } else if (k->chosen) {
            out[name] = std::string(k->chosen(s));
        } else if (path == "brume_scene") {
            out[name] = scene_version;
        } else if (path == "tweakable") {
            if (!s.tweakable.empty())
                out[name] = json(std::vector<std::string>(s.tweakable.begin(), s.tweakable.end()));
        } else if (const auto* g = std::get_if<scenes::density_grid>(&s.medium)) {
            if (path == "medium.dimensions")
                out[name] = json::array({g->dimensions[0], g->dimensions[1], g->dimensions[2]});
            if (path == "medium.data") out[name] = json(g->densities);
        }
    }
    return out;
}

/// A JSON value as the example scenes are written: numbers in their shortest round-trip form,
/// arrays on one line, an object on one line when short and flat (or `one_line`), else a
/// member per line.
std::string text_of(const json& j, int indent, bool one_line = false) {
    if (j.is_number_float()) return scenes::format_number(j.get<double>());
    if (j.is_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < j.size(); ++k)
            out += (k ? ", " : "") + text_of(j[k], indent, one_line);
        return out + "]";
    }
    if (!j.is_object()) return j.dump();
    std::vector<std::string> members;
    bool flat = true;
    std::size_t length = 0;
    for (auto it = j.begin(); it != j.end(); ++it) {
        flat = flat && !(it->is_object() && it->size() > 2);
        members.push_back(json(it.key()).dump() + ": " + text_of(*it, indent + 2, one_line));
        length += members.back().size() + 2;
    }
    if (members.empty()) return "{}";
    if (one_line || (flat && length + std::size_t(indent) < 96 && indent > 0)) {
        std::string out = "{ ";
        for (std::size_t k = 0; k < members.size(); ++k) out += (k ? ", " : "") + members[k];
        return out + " }";
    }
    const std::string pad(std::size_t(indent) + 2, ' ');
    std::string out = "{\n";
    for (std::size_t k = 0; k < members.size(); ++k)
        out += pad + members[k] + (k + 1 < members.size() ? ",\n" : "\n");
    return out + std::string(std::size_t(indent), ' ') + "}";
}

}  // namespace

std::string write_scene(const scenes::scene& s) {
    return text_of(object_of(s, "", [](const scene_key&) { return true; }), 0) + "\n";
}

std::string write_scene_keys(const scenes::scene& s, const std::vector<std::string>& paths) {
    const json j = object_of(s, "", [&](const scene_key& k) {
        return std::find(paths.begin(), paths.end(), std::string(k.path)) != paths.end();
    });
    // Nested again in the order the paths are given.
    json ordered = json::object();
    for (const std::string& p : paths) {
        const json* from = &j;
        json* to = &ordered;
        std::size_t at = 0;
        for (;;) {
            const std::size_t dot = p.find('.', at);
            const std::string part =
                p.substr(at, dot == std::string::npos ? std::string::npos : dot - at);
            if (!from->is_object() || !from->contains(part)) break;
            from = &(*from)[part];
            if (dot == std::string::npos) {
                (*to)[part] = *from;
                break;
            }
            to = &(*to)[part];
            at = dot + 1;
        }
    }
    std::vector<std::string> order;
    for (auto it = ordered.begin(); it != ordered.end(); ++it) order.push_back(it.key());
    const json& j_ordered = ordered;
    std::string out;
    for (const std::string& top : order)
        out +=
            (out.empty() ? "" : ",\n") + json(top).dump() + ": " + text_of(j_ordered[top], 1, true);
    return out;
}

}  // namespace brume::scene_io
