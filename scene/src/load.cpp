// The JSON form of brume::scene (docs/scenes.md). One table of sections and their keys
// drives both the unknown-key check and schema_keys(), so the loader and the test that
// holds docs/scenes.md to it read the same list.
#include <brume/scene_io/load.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

namespace brume::scene_io {

load_error::load_error(std::string source, std::string json_path, const std::string& problem)
    : std::runtime_error(source + ": " + (json_path.empty() ? "" : json_path + ": ") + problem),
      source_(std::move(source)),
      json_path_(std::move(json_path)) {}

namespace {

using json = nlohmann::json;
using scenes::vec3;

/// The keys of one JSON object of the schema (brume/scene_schema.hpp): `path` is its place in
/// the file ("" the top level), `variant` the value of its "type" key ("" for objects without).
std::vector<std::string> keys_in(const std::string& path, const std::string& variant) {
    std::vector<std::string> keys;
    for (const scenes::scene_key* k : scenes::keys_of(path, variant)) keys.emplace_back(k->name());
    return keys;
}

/// The variants of the object at `path`: the choices of its "type" row.
std::vector<std::string> variants_of(const std::string& path) {
    const scenes::scene_key* type = scenes::find_key(path + ".type");
    if (!type) throw std::logic_error("scene loader: no type key for " + path);
    return {type->choices.begin(), type->choices.end()};
}

/// The choices of the choice key at `path`.
std::vector<std::string> choices_of(const std::string& path) {
    for (const scenes::scene_key& k : scenes::scene_keys())
        if (k.path == path) return {k.choices.begin(), k.choices.end()};
    throw std::logic_error("scene loader: no key " + path);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] =
                std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

/// "; did you mean 'x'?" for the nearest of `valid` within a third of the name's length.
std::string suggestion(const std::string& name, const std::vector<std::string>& valid) {
    if (name.size() > 64) return "";  // no key or name is that long
    std::size_t best = std::string::npos;
    std::string nearest;
    for (const std::string& v : valid) {
        const std::size_t d = edit_distance(name, v);
        if (d < best) {
            best = d;
            nearest = v;
        }
    }
    if (nearest.empty() || best > std::max<std::size_t>(2, name.size() / 3)) return "";
    return "; did you mean '" + nearest + "'?";
}

/// A short preview of a JSON value, never longer than about `budget` characters whatever the
/// value's size: strings through quote(), arrays and objects by their first members.
void preview(const json& j, std::string& out, std::size_t budget) {
    if (out.size() >= budget) return;
    // As JSON writes it ("x", [1,2], {"a":1}), strings cut and escaped by quote().
    if (j.is_string()) {
        out += "\"" + quote(j.get_ref<const std::string&>(), budget - out.size() + 2, false) + "\"";
    } else if (j.is_array() || j.is_object()) {
        out += j.is_array() ? "[" : "{";
        std::size_t k = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++k) {
            if (out.size() >= budget) {
                out += "... (" + std::to_string(j.size()) +
                       (j.is_array() ? " elements)" : " members)");
                break;
            }
            if (k) out += ",";
            if (j.is_object()) out += "\"" + quote(it.key(), 24, false) + "\":";
            preview(*it, out, budget);
        }
        out += j.is_array() ? "]" : "}";
    } else {
        out += j.dump();  // a number, true, false or null: short
    }
}

std::string describe(const json& j) {
    std::string text;
    preview(j, text, 40);
    return std::string(j.type_name()) + " " + text;
}

std::string join_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
}

/// Reading one scene text: errors carry its source name.
class reader {
public:
    reader(std::string source, load_options options)
        : source_(std::move(source)), options_(options) {}

    /// A grid file must resolve (symbolic links followed) inside the scene's folder, unless
    /// the options allow any path: a scene from elsewhere must not read, nor `brume web`
    /// publish, a file outside it.
    void grid_file_allowed(const std::filesystem::path& file,
                           const std::filesystem::path& base_dir) const {
        if (options_.allow_any_grid_path) return;
        std::error_code e1, e2;
        const std::filesystem::path dir = std::filesystem::weakly_canonical(
            base_dir.empty() ? std::filesystem::path(".") : base_dir, e1);
        const std::filesystem::path real = std::filesystem::weakly_canonical(file, e2);
        if (e1 || e2)
            fail("medium.file", "cannot resolve grid file " + quote_path(file) + " (" +
                                    (e1 ? e1 : e2).message() + ")");
        const std::filesystem::path rel = real.lexically_relative(dir);
        if (rel.empty() || *rel.begin() == "..")
            fail("medium.file", "grid file " + quote_path(file) + " resolves to " +
                                    quote_path(real) + ", outside the scene's folder " +
                                    quote_path(dir) +
                                    "; a grid file must lie in that folder or below it (pass "
                                    "--allow-any-grid-path to read it anyway)");
    }

    [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
        throw load_error(source_, path, problem);
    }

    /// Checks that `j` (at `path`) is an object whose keys are all rows of its object (and
    /// of its variant).
    void check_object(const json& j, const std::string& path, const std::string& variant,
                      const std::string& what) const {
        if (!j.is_object()) fail(path, "expected an object (" + what + "), got " + describe(j));
        const std::vector<std::string> keys = keys_in(path, variant);
        for (const auto& [key, value] : j.items()) {
            (void)value;
            if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
                std::vector<std::string> sorted = keys;
                std::sort(sorted.begin(), sorted.end());
                fail(join_path(path, quote(key, 48, false)), "unknown key in " + what +
                                                                 "; valid keys: " + join(sorted) +
                                                                 suggestion(key, keys));
            }
        }
    }

    /// Reads the numeric keys of the object `obj` at `path` (variant `variant`) that it holds
    /// into `s`, through their rows' accessors; the parts they live in exist already.
    void numbers_of(const json& obj, const std::string& path, const std::string& variant,
                    scenes::scene& s) const {
        for (const scenes::scene_key* k : scenes::keys_of(path, variant)) {
            const std::string name(k->name());
            if (!k->numeric() || !obj.contains(name) ||
                k->type == scenes::key_type::number_or_choice)
                continue;
            const json& v = obj[name];
            const std::string at(k->path);
            if (k->real) *k->real(s) = number(v, at);
            if (k->integer) *k->integer(s) = integer(v, at);
            if (k->vector) *k->vector(s) = vector(v, at);
        }
    }

    /// The choice key `name` of the object `obj` at `path`, made in `s` when `obj` holds it.
    void choice_of(const json& obj, const std::string& path, const char* name,
                   scenes::scene& s) const {
        if (!obj.contains(name)) return;
        const scenes::scene_key* k = scenes::find_key(join_path(path, name));
        const std::vector<std::string> allowed(k->choices.begin(), k->choices.end());
        k->choose(s, string(obj[name], std::string(k->path), allowed));
    }

    double number(const json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, "expected a number, got " + describe(j));
        return j.get<double>();
    }

    int integer(const json& j, const std::string& path) const {
        if (!j.is_number()) fail(path, "expected an integer, got " + describe(j));
        const double v = j.get<double>();
        if (j.is_number_float() && v != std::floor(v))
            fail(path, "expected an integer, got " + describe(j));
        if (j.is_number_unsigned() ? j.get<std::uint64_t>() > std::uint64_t(INT_MAX)
                                   : !(v >= double(INT_MIN) && v <= double(INT_MAX)))
            fail(path, "expected an integer in the int range, got " + describe(j));
        return j.is_number_float() ? int(v) : j.get<int>();
    }

    std::string string(const json& j, const std::string& path,
                       const std::vector<std::string>& allowed) const {
        if (!j.is_string())
            fail(path, "expected a string (one of: " + join(allowed) + "), got " + describe(j));
        std::string s = j.get<std::string>();
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end())
            fail(path, quote(s) + " is not one of: " + join(allowed) + suggestion(s, allowed));
        return s;
    }

    vec3 vector(const json& j, const std::string& path) const {
        if (!j.is_array() || j.size() != 3)
            fail(path, "expected an array of 3 numbers, got " + describe(j));
        return {number(j[0], index_path(path, 0)), number(j[1], index_path(path, 1)),
                number(j[2], index_path(path, 2))};
    }

    /// The variant named by obj["type"] (required) at `path`, made in `s` with its defaults.
    std::string typed(const json& obj, const std::string& path, const std::string& what,
                      scenes::scene& s) const {
        if (!obj.is_object()) fail(path, "expected an object (" + what + "), got " + describe(obj));
        const std::vector<std::string> kinds = variants_of(path);
        if (!obj.contains("type")) fail(join_path(path, "type"), "missing; one of: " + join(kinds));
        const std::string kind = string(obj["type"], join_path(path, "type"), kinds);
        check_object(obj, path, kind, what + " of type '" + kind + "'");
        scenes::find_key(path + ".type")->choose(s, kind);
        return kind;
    }

    void medium(const json& j, const std::filesystem::path& base_dir, scenes::scene& s) const {
        const std::string kind = typed(j, "medium", "the medium", s);
        if (j.contains("box")) {
            if (auto* fog = std::get_if<scenes::height_fog>(&s.medium)) fog->bounds.emplace();
            check_object(j["box"], "medium.box", "", "a box");
            numbers_of(j["box"], "medium.box", "", s);
        }
        numbers_of(j, "medium", kind, s);
        if (auto* g = std::get_if<scenes::density_grid>(&s.medium)) {
            choice_of(j, "medium", "filter", s);
            grid(j, base_dir, *g);
        }
    }

    std::array<int, 3> dimensions(const json& j) const {
        const std::string p = "medium.dimensions";
        if (!j.is_array() || j.size() != 3)
            fail(p, "expected an array of 3 integers, got " + describe(j));
        std::array<int, 3> d{};
        for (std::size_t i = 0; i < 3; ++i) {
            d[i] = integer(j[i], index_path(p, i));
            if (d[i] < 1 || d[i] > scenes::max_grid_dimension)
                fail(index_path(p, i), "must be an integer in [1, " +
                                           std::to_string(scenes::max_grid_dimension) + "], got " +
                                           std::to_string(d[i]));
        }
        return d;
    }

    /// A grid's densities, inline or from its file, and their dimensions.
    void grid(const json& j, const std::filesystem::path& base_dir, scenes::density_grid& g) const {
        const std::string p = "medium";
        std::optional<std::array<int, 3>> dims;
        if (j.contains("dimensions")) dims = dimensions(j["dimensions"]);

        const bool has_data = j.contains("data"), has_file = j.contains("file");
        if (has_data == has_file)
            fail(p, has_data ? "give either 'data' or 'file', not both"
                             : "a grid needs 'data' or 'file'");
        if (has_data) {
            for (const char* k : {"format", "voxel_type", "byte_order", "grid"})
                if (j.contains(k)) fail(join_path(p, k), "only for a grid read from a file");
            if (!dims)
                fail("medium.dimensions", "missing; a grid with 'data' needs its dimensions");
            const json& data = j["data"];
            if (!data.is_array())
                fail("medium.data", "expected an array of numbers, got " + describe(data));
            g.dimensions = *dims;
            g.densities.reserve(data.size());
            for (std::size_t i = 0; i < data.size(); ++i) {
                const std::string at = index_path("medium.data", i);
                const double v = number(data[i], at);
                // Beyond the float range the conversion is undefined, not infinity.
                if (!(std::abs(v) <= double(std::numeric_limits<float>::max())))
                    fail(at, "densities are floats, at most " +
                                 scenes::format_number(double(std::numeric_limits<float>::max())) +
                                 ", got " + scenes::format_number(v));
                g.densities.push_back(float(v));
            }
            return;
        }

        const json& file_json = j["file"];
        if (!file_json.is_string())
            fail("medium.file", "expected a path string, got " + describe(file_json));
        const std::filesystem::path relative = file_json.get<std::string>();
        const std::filesystem::path file = relative.is_absolute() ? relative : base_dir / relative;
        grid_file_allowed(file, base_dir);
        std::string format;
        if (j.contains("format")) {
            format = string(j["format"], "medium.format", choices_of("medium.format"));
        } else {
            const std::string ext = file.extension().string();
            if (ext == ".raw")
                format = "raw";
            else if (ext == ".nrrd")
                format = "nrrd";
            else if (ext == ".vdb")
                format = "vdb";
            else
                fail("medium.format", "missing, and the extension of " + quote_path(relative) +
                                          " does not tell it; give \"format\": \"raw\", "
                                          "\"nrrd\" or \"vdb\"");
        }
        if (format != "vdb" && j.contains("grid"))
            fail("medium.grid", "only for format 'vdb'; it names the grid of an OpenVDB file");
        std::error_code exists_error;
        if (!std::filesystem::exists(file, exists_error))
            fail("medium.file",
                 "grid file " + quote_path(file) + " does not exist" +
                     (exists_error ? " (" + exists_error.message() + ")" : std::string()));
        try {
            if (format == "raw") {
                if (!dims)
                    fail("medium.dimensions", "missing; a raw grid file needs its dimensions");
                if (!j.contains("voxel_type"))
                    fail("medium.voxel_type",
                         "missing; one of: " + join(choices_of("medium.voxel_type")));
                const std::string t =
                    string(j["voxel_type"], "medium.voxel_type", choices_of("medium.voxel_type"));
                const voxel_type vt = t == "u8"    ? voxel_type::u8
                                      : t == "u16" ? voxel_type::u16
                                                   : voxel_type::f32;
                byte_order order = byte_order::little;
                if (j.contains("byte_order"))
                    order = string(j["byte_order"], "medium.byte_order",
                                   choices_of("medium.byte_order")) == "big"
                                ? byte_order::big
                                : byte_order::little;
                g.dimensions = *dims;
                g.densities = read_raw_grid(file, *dims, vt, order);
            } else if (format == "nrrd") {
                for (const char* k : {"voxel_type", "byte_order"})
                    if (j.contains(k))
                        fail(join_path(p, k), "only for format 'raw'; a NRRD header gives it");
                grid_data data = read_nrrd_grid(file);
                if (dims && *dims != data.dimensions)
                    fail("medium.dimensions", "[" + std::to_string((*dims)[0]) + ", " +
                                                  std::to_string((*dims)[1]) + ", " +
                                                  std::to_string((*dims)[2]) +
                                                  "] disagrees with the NRRD sizes " +
                                                  std::to_string(data.dimensions[0]) + " " +
                                                  std::to_string(data.dimensions[1]) + " " +
                                                  std::to_string(data.dimensions[2]));
                g.dimensions = data.dimensions;
                g.densities = std::move(data.densities);
            } else {
                for (const char* k : {"voxel_type", "byte_order"})
                    if (j.contains(k))
                        fail(join_path(p, k),
                             "only for format 'raw'; an OpenVDB file gives the voxel type");
                std::optional<std::string> requested;
                if (j.contains("grid")) {
                    const json& name = j["grid"];
                    if (!name.is_string() || name.get<std::string>().empty())
                        fail("medium.grid", "expected the name of a float grid of the file, got " +
                                                describe(name));
                    requested = name.get<std::string>();
                }
                std::string name;
                grid_data data = read_vdb_grid(file, [&](const std::vector<vdb_grid_info>& grids) {
                    return name = vdb_grid(file, grids, requested);
                });
                if (dims && *dims != data.dimensions)
                    fail("medium.dimensions",
                         "[" + std::to_string((*dims)[0]) + ", " + std::to_string((*dims)[1]) +
                             ", " + std::to_string((*dims)[2]) + "] disagrees with grid " +
                             quote(name) + ", whose active voxels span " +
                             std::to_string(data.dimensions[0]) + " x " +
                             std::to_string(data.dimensions[1]) + " x " +
                             std::to_string(data.dimensions[2]));
                g.dimensions = data.dimensions;
                g.densities = std::move(data.densities);
            }
        } catch (const grid_error& e) {
            fail("medium.file", e.what());
        }
    }

    /// The grid of an OpenVDB file to read: the one `requested`, else the float grid named
    /// "density", else the only float grid.
    std::string vdb_grid(const std::filesystem::path& file, const std::vector<vdb_grid_info>& grids,
                         const std::optional<std::string>& requested) const {
        const std::string f = quote_path(file);
        std::vector<std::string> all, floats;
        for (const vdb_grid_info& g : grids) {
            // Names come from the file: each quoted, and at most 16 listed.
            if (all.size() < 16)
                all.push_back(quote(g.name, 48, false) + " (" + quote(g.value_type, 24, false) +
                              (g.level_set ? ", level set" : "") + ")");
            if (g.value_type == "float" && floats.size() < 16)
                floats.push_back(quote(g.name, 48, false));
        }
        if (grids.size() > 16) all.push_back("... (" + std::to_string(grids.size()) + " grids)");
        const std::string listing = all.empty() ? "none" : join(all);
        const auto level_set = [&](const std::string& path, const std::string& name) {
            fail(path, "grid " + quote(name) + " of " + f +
                           " is a level set (signed distances, not densities); convert it to a "
                           "fog volume first");
        };
        if (requested) {
            const auto it = std::find_if(grids.begin(), grids.end(), [&](const vdb_grid_info& g) {
                return g.name == *requested;
            });
            if (it == grids.end()) {
                std::vector<std::string> names;
                for (const vdb_grid_info& g : grids) names.push_back(g.name);
                fail("medium.grid", "no grid named " + quote(*requested) + " in " + f +
                                        "; its grids: " + listing + suggestion(*requested, names));
            }
            if (it->value_type != "float")
                fail("medium.grid", "grid " + quote(*requested) + " of " + f + " holds " +
                                        quote(it->value_type, 24, false) +
                                        " values; densities come from a float grid, here: " +
                                        (floats.empty() ? "none" : join(floats)));
            if (it->level_set) level_set("medium.grid", *requested);
            return *requested;
        }
        if (floats.empty())  // no float grid
            fail("medium.file", f +
                                    " holds no float grid; densities come from a float grid (its "
                                    "grids: " +
                                    listing + ")");
        std::vector<std::string> float_names;
        for (const vdb_grid_info& g : grids)
            if (g.value_type == "float") float_names.push_back(g.name);
        std::string chosen;
        if (std::find(float_names.begin(), float_names.end(), "density") != float_names.end())
            chosen = "density";
        else if (float_names.size() == 1)
            chosen = float_names[0];
        else
            fail("medium.grid",
                 "missing, and " + f +
                     " holds several float grids, none named 'density': " + join(floats) +
                     "; name one, e.g. \"grid\": \"" + quote(float_names[0], 48, false) + "\"");
        for (const vdb_grid_info& g : grids)
            if (g.name == chosen && g.level_set) level_set("medium.file", chosen);
        return chosen;
    }

    void phase(const json& j, scenes::scene& s) const {
        numbers_of(j, "phase", typed(j, "phase", "the phase function", s), s);
    }

    void light(const json& j, scenes::scene& s) const {
        check_object(j, "light", "", "the light");
        if (j.contains("sun")) {
            check_object(j["sun"], "light.sun", "", "the sun");
            s.light.sun_light.emplace();
            numbers_of(j["sun"], "light.sun", "", s);
        }
        if (j.contains("ambient")) s.light.ambient.emplace();
        numbers_of(j, "light", "", s);
    }

    void emission(const json& j, scenes::scene& s) const {
        numbers_of(j, "emission", typed(j, "emission", "the emission", s), s);
    }

    void march(const json& j, scenes::scene& s) const {
        check_object(j, "march", "", "the march");
        numbers_of(j, "march", "", s);
        choice_of(j, "march", "integrator", s);
        choice_of(j, "march", "span", s);
        if (j.contains("offset")) {
            const json& o = j["offset"];
            if (o.is_string()) {
                string(o, "march.offset", choices_of("march.offset"));
                s.march.offset = scenes::jittered{};
            } else if (o.is_number()) {
                s.march.offset = o.get<double>();
            } else {
                fail("march.offset",
                     "expected a number in [0, 1] or the string 'jitter', got " + describe(o));
            }
        }
    }

    /// An object of numeric keys alone (the camera, the image).
    void plain(const json& j, const std::string& path, const std::string& what,
               scenes::scene& s) const {
        check_object(j, path, "", what);
        numbers_of(j, path, "", s);
    }

    void tweakables(const json& j, scenes::scene& s) const {
        if (!j.is_array())
            fail("tweakable", "expected an array of value paths, got " + describe(j));
        const std::set<std::string> valid = scenes::tweakable_paths(s);
        const std::vector<std::string> list(valid.begin(), valid.end());
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string p = index_path("tweakable", i);
            if (!j[i].is_string()) fail(p, "expected a value path string, got " + describe(j[i]));
            const std::string t = j[i].get<std::string>();
            if (valid.count(t) == 0)
                fail(p, quote(t) + " is not a tweakable value of this scene; it offers: " +
                            join(list) + suggestion(t, list));
            s.tweakable.insert(t);
        }
    }

    scenes::scene scene(const json& root, const std::filesystem::path& base_dir) const {
        check_object(root, "", "", "a brume scene");
        if (!root.contains("brume_scene"))
            fail("brume_scene", "missing; a scene file starts with \"brume_scene\": " +
                                    std::to_string(scene_version));
        // An integer, which may be written 1.0 like every integer of the schema.
        const json& version_json = root["brume_scene"];
        if (!version_json.is_number())
            fail("brume_scene", "expected the version integer " + std::to_string(scene_version) +
                                    ", got " + describe(version_json));
        const int version = integer(version_json, "brume_scene");
        if (version != scene_version)
            fail("brume_scene", "version " + std::to_string(version) +
                                    " is not supported; this build reads version " +
                                    std::to_string(scene_version));
        if (!root.contains("medium")) fail("medium", "missing; every scene has a medium");

        scenes::scene s;
        medium(root["medium"], base_dir, s);
        if (root.contains("phase")) phase(root["phase"], s);
        if (root.contains("light")) light(root["light"], s);
        if (root.contains("emission")) emission(root["emission"], s);
        if (root.contains("march")) march(root["march"], s);
        if (root.contains("camera")) plain(root["camera"], "camera", "the camera", s);
        if (root.contains("image")) plain(root["image"], "image", "the image", s);
        numbers_of(root, "", "", s);  // the background
        if (root.contains("tweakable")) tweakables(root["tweakable"], s);
        try {
            scenes::validate(s);
        } catch (const scenes::scene_error& e) {
            const std::string prefix = e.path() + ": ";
            const std::string what = e.what();
            fail(e.path(), what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
        }
        return s;
    }

private:
    std::string source_;
    load_options options_;
};

}  // namespace

namespace {

/// The line and column (from 1) of byte `offset` of `text`.
std::string line_and_column(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; k < offset; ++k) {
        if (text[k] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// Builds the JSON value of a scene text through nlohmann's SAX interface, iteratively, while
/// it knows the JSON path of every value: so that a syntax error, a number beyond double, a
/// duplicate key, a number that underflows to 0 and nesting deeper than max_json_depth are
/// each refused naming the path, the line and the column (nlohmann's own parse() reports
/// none of the first four by path, keeps the last duplicate silently, and its error
/// description of a deep value recursed until the stack ran out).
class scene_sax : public nlohmann::json_sax<json> {
public:
    scene_sax(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    json result;

    bool null() override { return put(json(nullptr)); }
    bool boolean(bool v) override { return put(json(v)); }
    bool number_integer(number_integer_t v) override { return put(json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return put(json(v)); }
    bool number_float(number_float_t v, const string_t& literal) override {
        // 1e-400 reads as 0 in double; a value that small is a typing error, not a density.
        if (v == 0 && literal.find_first_of("123456789") < literal.find_first_of("eE"))
            fail(value_path(), "the number " + quote(literal) +
                                   " is too small for a double (it would read as 0); write 0 or a "
                                   "number of magnitude at least 2.2e-308");
        return put(json(v));
    }
    bool string(string_t& v) override { return put(json(std::move(v))); }
    bool binary(binary_t&) override { return put(json(nullptr)); }  // not in JSON text
    bool start_object(std::size_t) override { return open(json::object()); }
    bool start_array(std::size_t) override { return open(json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool key(string_t& k) override {
        json& object = *stack_.back().value;
        if (object.contains(k))
            fail(join_path(stack_.back().path, quote(k, 48, false)),
                 "duplicate key: each key may appear once in an object (a later value would "
                 "silently replace the earlier one)");
        key_ = std::move(k);
        return true;
    }
    bool parse_error(std::size_t position, const std::string& token,
                     const nlohmann::detail::exception& e) override {
        const std::string where = line_and_column(text_, position == 0 ? 0 : position - 1);
        if (e.id == 406) {  // out_of_range: a number beyond double; where its text starts
            const std::size_t start = position >= token.size() ? position - token.size() : 0;
            fail(value_path(), line_and_column(text_, start) + ": the number " + quote(token) +
                                   " does not fit a double (largest magnitude 1.8e308)");
        }
        // nlohmann's text after its "[json.exception.parse_error.101] parse error at line
        // L, column C: " prefix, which repeats what we say.
        std::string what = e.what();
        const std::size_t colon = what.find(": ", what.find(']'));
        if (colon != std::string::npos) what = what.substr(colon + 2);
        fail(value_path(), where + ": not valid JSON: " + quote(what, 200, false));
    }

private:
    struct frame {
        json* value;
        std::string path;
    };

    [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
        throw load_error(source_, path, problem);
    }

    /// The path of the value that comes next.
    std::string value_path() const {
        if (stack_.empty()) return "";
        const frame& f = stack_.back();
        if (f.value->is_array()) return index_path(f.path, f.value->size());
        return join_path(f.path, quote(key_, 48, false));
    }

    /// Places `v` in its parent (or as the result); returns where it went.
    json* place(json&& v) {
        if (stack_.empty()) {
            result = std::move(v);
            return &result;
        }
        json& parent = *stack_.back().value;
        if (parent.is_array()) {
            parent.push_back(std::move(v));
            return &parent.back();
        }
        json& slot = parent[key_];
        slot = std::move(v);
        return &slot;
    }

    bool put(json&& v) {
        place(std::move(v));
        return true;
    }

    bool open(json&& v) {
        if (int(stack_.size()) >= max_json_depth)
            fail(value_path(), "nested deeper than " + std::to_string(max_json_depth) +
                                   " levels; a brume scene nests at most 4 deep");
        const std::string path = value_path();
        stack_.push_back({place(std::move(v)), path});
        return true;
    }

    bool close() {
        stack_.pop_back();
        return true;
    }

    std::string_view text_;
    const std::string& source_;
    std::vector<frame> stack_;
    std::string key_;
};

}  // namespace

scenes::scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir,
                          const std::string& source, const load_options& options) {
    if (json_text.size() > max_scene_file_bytes)
        throw load_error(source, "",
                         "the scene text holds " + std::to_string(json_text.size()) +
                             " bytes, more than the " + std::to_string(max_scene_file_bytes) +
                             " allowed; put a large grid in a grid file");
    scene_sax sax(json_text, source);
    (void)json::sax_parse(json_text.begin(), json_text.end(), &sax);  // it throws on every error
    return reader(source, options).scene(sax.result, base_dir);
}

scenes::scene load_scene(const std::filesystem::path& file, const load_options& options) {
    std::string text;
    try {
        text = input_file(file, max_scene_file_bytes).read_all();
    } catch (const grid_error& e) {
        std::string why = e.what();
        const std::string name = quote_path(file) + ": ";
        if (why.rfind(name, 0) == 0) why = why.substr(name.size());
        throw load_error(file.string(), "", "the scene file " + why);
    }
    return parse_scene(text, file.parent_path(), file.string(), options);
}

std::vector<std::string> schema_keys() {
    std::set<std::string> keys;
    for (const scenes::scene_key& k : scenes::scene_keys()) keys.emplace(k.path);
    return {keys.begin(), keys.end()};
}

}  // namespace brume::scene_io
