// docs/scenes.md's key tables from the schema rows.
#include <brume/scene_io/schema_doc.hpp>

#include <brume/scene.hpp>

#include <stdexcept>

namespace brume::scene_io {

namespace {

using scenes::key_domain;
using scenes::key_type;
using scenes::scene_key;

/// A number as the docs write it: a minus sign, 2^28 for the voxel limit.
std::string num(double v) {
    std::string t = scenes::format_number(v);
    if (const std::size_t e = t.find("e+"); e != std::string::npos) t.erase(e + 1, 1);  // 1e25
    if (!t.empty() && t[0] == '-') t = "−" + t.substr(1);
    return t;
}

std::string vec(const scenes::vec3& v) {
    return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]";
}

std::string type_text(const scene_key& k) {
    switch (k.type) {
        case key_type::integer:
            return "integer";
        case key_type::number:
            return "number";
        case key_type::vector:
            return "[x, y, z]";
        case key_type::colour:
            return "[r, g, b]";
        case key_type::direction:
            return "[x, y, z]";
        case key_type::integer_triple:
            return "[nx, ny, nz]";
        case key_type::choice:
            return "string";
        case key_type::number_or_choice:
            return "number or string";
        case key_type::object:
            return "object";
        case key_type::numbers:
            return "[number]";
        case key_type::text:
            return "string";
        case key_type::paths:
            return "[string]";
    }
    return "";
}

std::string default_text(const scene_key& k) {
    if (!k.default_text.empty()) return std::string(k.default_text);
    scenes::scene s = scenes::default_scene_for(k);
    if (k.real) {
        if (const double* v = k.real(s)) return num(*v);
    }
    if (k.integer) {
        if (const int* v = k.integer(s)) return num(*v);
    }
    if (k.vector) {
        if (const scenes::vec3* v = k.vector(s)) return vec(*v);
    }
    if (k.chosen) return "`\"" + std::string(k.chosen(s)) + "\"`";
    if (k.path == "medium.box") return "[−1, −1, −1] to [1, 1, 1]";
    return "";
}

std::string range_text(const scene_key& k) {
    const key_domain& d = k.domain;
    std::string r;
    const auto bound = [&](double m) {
        return m < scenes::max_value ? ", magnitude ≤ " + num(m) : std::string();
    };
    switch (d.kind) {
        case key_domain::finite:
            r = "finite" + bound(d.magnitude);
            break;
        case key_domain::at_least:
            r = "≥ " + num(d.lo) + bound(d.magnitude);
            break;
        case key_domain::above:
            r = "> " + num(d.lo) + bound(d.magnitude);
            break;
        case key_domain::open:
            r = "(" + num(d.lo) + ", " + num(d.hi) + ")";
            break;
        case key_domain::closed:
            r = "[" + num(d.lo) + ", " + num(d.hi) + "]";
            break;
        case key_domain::integer:
            r = (k.type == key_type::integer_triple ? "integers in [" : "integer in [") +
                num(d.lo) + ", " + num(d.hi) + "]";
            break;
        default:
            break;
    }
    if (k.type == key_type::colour) r = "each ≥ 0";
    if (k.type == key_type::vector && d.kind == key_domain::finite)
        r = "each finite" + bound(d.magnitude);
    if (k.type == key_type::direction) r = "each finite";
    if (!k.choices.empty()) {
        std::string c;
        for (std::size_t i = 0; i < k.choices.size(); ++i)
            c += std::string(i ? (i + 1 == k.choices.size() ? " or " : ", ") : "") + "`\"" +
                 std::string(k.choices[i]) + "\"`";
        r = r.empty() ? c : r + "; or " + c;
    }
    if (!k.doc.empty()) r += (r.empty() ? "" : "; ") + std::string(k.doc);
    if (k.numeric() && !k.fixed_because.empty()) r += " (never tweakable)";
    return r;
}

std::string table(const std::string& section, const std::string& variant) {
    std::string out =
        "| Key | Type | Unit | Default | Range and meaning "
        "|\n|-----|------|------|---------|-------------------|\n";
    int rows = 0;
    for (const scene_key& k : scenes::scene_keys()) {
        const bool here = section == "light"
                              ? (k.section() == "light" || k.section() == "light.sun")
                              : k.section() == section;
        const bool every = variant == "*";
        if (!here || !(every || k.variant.empty() || k.variant == variant)) continue;
        const std::string only =
            every && !k.variant.empty() ? "; `" + std::string(k.variant) + "` only" : "";
        out += "| `" + std::string(k.path) + "` | " + type_text(k) + " | " + std::string(k.unit) +
               " | " + default_text(k) + " | " + range_text(k) + only + " |\n";
        ++rows;
    }
    if (rows == 0)
        throw std::invalid_argument("docs/scenes.md: no scene keys in " + section + ":" + variant);
    return out;
}

std::string fixed_list() {
    std::string out;
    for (const scene_key& k : scenes::scene_keys())
        if (k.numeric() && !k.fixed_because.empty())
            out += "- `" + std::string(k.path) + "`: " + std::string(k.fixed_because) + "\n";
    return out;
}

}  // namespace

std::string update_scene_doc(const std::string& doc) {
    const std::string open = "<!-- scene-keys: ", end = "<!-- scene-keys: end -->";
    std::string out;
    std::size_t at = 0, from = 0;
    for (;;) {
        const std::size_t m = doc.find(open, from);
        if (m == std::string::npos) break;
        const std::size_t close = doc.find(" -->", m);
        const std::string name = doc.substr(m + open.size(), close - m - open.size());
        if (name == "end")
            throw std::invalid_argument("docs/scenes.md: an end marker without its start");
        const std::size_t stop = doc.find(end, close);
        if (stop == std::string::npos)
            throw std::invalid_argument("docs/scenes.md: block " + name + " has no end marker");
        out += doc.substr(at, close + 4 - at) + "\n";
        if (name == "fixed") {
            out += fixed_list();
        } else {
            const std::size_t colon = name.find(':');
            const std::string section = name.substr(0, colon);
            out += table(section == "top" ? "" : section,
                         colon == std::string::npos ? "" : name.substr(colon + 1));
        }
        at = stop;
        from = stop + end.size();
    }
    return out + doc.substr(at);
}

}  // namespace brume::scene_io
