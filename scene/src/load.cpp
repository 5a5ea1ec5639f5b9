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

/// The keys of one JSON object: `path` is its place in the file, `variant` the value of its
/// "type" key ("" for objects without one).
struct section {
    const char* path;
    const char* variant;
    std::vector<std::string> keys;
};

const std::vector<section>& sections() {
    static const std::vector<section> s = {
        {"",
         "",
         {"brume_scene", "medium", "phase", "light", "emission", "march", "camera", "image",
          "background", "tweakable"}},
        {"medium", "homogeneous", {"type", "sigma_a", "sigma_s", "box"}},
        {"medium",
         "height_fog",
         {"type", "sigma_a", "sigma_s", "reference_height", "scale_height", "box"}},
        {"medium",
         "grid",
         {"type", "sigma_a", "sigma_s", "density_scale", "box", "dimensions", "data", "file",
          "format", "voxel_type", "byte_order", "grid", "filter"}},
        {"medium",
         "noise",
         {"type", "sigma_a", "sigma_s", "frequency", "octaves", "threshold", "falloff", "radius",
          "density_scale", "box"}},
        {"medium.box", "", {"min", "max"}},
        {"phase", "isotropic", {"type"}},
        {"phase", "henyey_greenstein", {"type", "g"}},
        {"phase", "dual_lobe", {"type", "g1", "g2", "blend"}},
        {"light", "", {"sun", "ambient"}},
        {"light.sun", "", {"direction", "colour", "intensity", "shadow_steps"}},
        {"emission", "none", {"type"}},
        {"emission",
         "blackbody",
         {"type", "density_lo", "density_hi", "kelvin_lo", "kelvin_hi", "lut_size"}},
        {"march", "",
         {"steps", "exit_transmittance", "offset", "integrator", "span", "density_cutoff",
          "shadow_distance"}},
        {"camera", "", {"eye", "target", "up", "fov_y"}},
        {"image", "", {"width", "height"}},
    };
    return s;
}

const section& find_section(const std::string& path, const std::string& variant) {
    for (const section& s : sections())
        if (path == s.path && variant == s.variant) return s;
    throw std::logic_error("scene loader: no section " + path + "(" + variant + ")");
}

std::vector<std::string> variants_of(const std::string& path) {
    std::vector<std::string> v;
    for (const section& s : sections())
        if (path == s.path) v.push_back(s.variant);
    return v;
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
                out += "... (" + std::to_string(j.size()) + (j.is_array() ? " elements)" : " members)");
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
    reader(std::string source, load_options options) : source_(std::move(source)), options_(options) {}

    /// A grid file must resolve (symbolic links followed) inside the scene's folder, unless
    /// the options allow any path: a scene from elsewhere must not read, nor `brume web`
    /// publish, a file outside it.
    void grid_file_allowed(const std::filesystem::path& file, const std::filesystem::path& base_dir) const {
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
            fail("medium.file", "grid file " + quote_path(file) + " resolves to " + quote_path(real) +
                                    ", outside the scene's folder " + quote_path(dir) +
                                    "; a grid file must lie in that folder or below it (pass "
                                    "--allow-any-grid-path to read it anyway)");
    }

    [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
        throw load_error(source_, path, problem);
    }

    /// Checks that `j` (at `path`) is an object whose keys are all in its section.
    void check_object(const json& j, const std::string& path, const section& s,
                      const std::string& what) const {
        if (!j.is_object()) fail(path, "expected an object (" + what + "), got " + describe(j));
        for (const auto& [key, value] : j.items()) {
            (void)value;
            if (std::find(s.keys.begin(), s.keys.end(), key) == s.keys.end()) {
                std::vector<std::string> sorted = s.keys;
                std::sort(sorted.begin(), sorted.end());
                fail(join_path(path, quote(key, 48, false)), "unknown key in " + what + "; valid keys: " +
                                               join(sorted) + suggestion(key, s.keys));
            }
        }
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

    // Optional members: the default stays when the key is absent.
    void get(const json& obj, const std::string& path, const char* key, double& out) const {
        if (obj.contains(key)) out = number(obj[key], join_path(path, key));
    }
    void get(const json& obj, const std::string& path, const char* key, int& out) const {
        if (obj.contains(key)) out = integer(obj[key], join_path(path, key));
    }
    void get(const json& obj, const std::string& path, const char* key, vec3& out) const {
        if (obj.contains(key)) out = vector(obj[key], join_path(path, key));
    }

    /// The section variant named by obj["type"] (required) at `path`.
    const section& typed(const json& obj, const std::string& path, const std::string& what) const {
        if (!obj.is_object()) fail(path, "expected an object (" + what + "), got " + describe(obj));
        const std::vector<std::string> kinds = variants_of(path);
        if (!obj.contains("type")) fail(join_path(path, "type"), "missing; one of: " + join(kinds));
        const std::string kind = string(obj["type"], join_path(path, "type"), kinds);
        const section& s = find_section(path, kind);
        check_object(obj, path, s, what + " of type '" + kind + "'");
        return s;
    }

    scenes::box box(const json& j, const std::string& path) const {
        check_object(j, path, find_section("medium.box", ""), "a box");
        scenes::box b;
        get(j, path, "min", b.min);
        get(j, path, "max", b.max);
        return b;
    }

    scenes::medium medium(const json& j, const std::filesystem::path& base_dir) const {
        const std::string p = "medium";
        const section& s = typed(j, p, "the medium");
        const std::string kind = s.variant;
        if (kind == "homogeneous") {
            scenes::homogeneous_box m;
            get(j, p, "sigma_a", m.sigma_a);
            get(j, p, "sigma_s", m.sigma_s);
            if (j.contains("box")) m.bounds = box(j["box"], "medium.box");
            return m;
        }
        if (kind == "height_fog") {
            scenes::height_fog m;
            get(j, p, "sigma_a", m.sigma_a);
            get(j, p, "sigma_s", m.sigma_s);
            get(j, p, "reference_height", m.reference_height);
            get(j, p, "scale_height", m.scale_height);
            if (j.contains("box")) m.bounds = box(j["box"], "medium.box");
            return m;
        }
        if (kind == "noise") {
            scenes::noise_cloud m;
            get(j, p, "sigma_a", m.sigma_a);
            get(j, p, "sigma_s", m.sigma_s);
            get(j, p, "frequency", m.frequency);
            get(j, p, "octaves", m.octaves);
            get(j, p, "threshold", m.threshold);
            get(j, p, "falloff", m.falloff);
            get(j, p, "radius", m.radius);
            get(j, p, "density_scale", m.density_scale);
            if (j.contains("box")) m.bounds = box(j["box"], "medium.box");
            return m;
        }
        return grid(j, base_dir);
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

    scenes::density_grid grid(const json& j, const std::filesystem::path& base_dir) const {
        const std::string p = "medium";
        scenes::density_grid g;
        get(j, p, "sigma_a", g.sigma_a);
        get(j, p, "sigma_s", g.sigma_s);
        get(j, p, "density_scale", g.density_scale);
        if (j.contains("box")) g.bounds = box(j["box"], "medium.box");
        if (j.contains("filter")) {
            const std::string f = string(j["filter"], "medium.filter", {"exact", "r16f", "r8"});
            g.filter = f == "r16f" ? scenes::grid_filter::linear_r16f
                       : f == "r8" ? scenes::grid_filter::linear_r8
                                   : scenes::grid_filter::exact;
        }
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
            return g;
        }

        const json& file_json = j["file"];
        if (!file_json.is_string())
            fail("medium.file", "expected a path string, got " + describe(file_json));
        const std::filesystem::path relative = file_json.get<std::string>();
        const std::filesystem::path file = relative.is_absolute() ? relative : base_dir / relative;
        grid_file_allowed(file, base_dir);
        std::string format;
        if (j.contains("format")) {
            format = string(j["format"], "medium.format", {"raw", "nrrd", "vdb"});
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
            fail("medium.file", "grid file " + quote_path(file) + " does not exist" +
                                    (exists_error ? " (" + exists_error.message() + ")" : std::string()));
        try {
            if (format == "raw") {
                if (!dims)
                    fail("medium.dimensions", "missing; a raw grid file needs its dimensions");
                if (!j.contains("voxel_type"))
                    fail("medium.voxel_type", "missing; one of: u8, u16, f32");
                const std::string t =
                    string(j["voxel_type"], "medium.voxel_type", {"u8", "u16", "f32"});
                const voxel_type vt = t == "u8"    ? voxel_type::u8
                                      : t == "u16" ? voxel_type::u16
                                                   : voxel_type::f32;
                byte_order order = byte_order::little;
                if (j.contains("byte_order"))
                    order = string(j["byte_order"], "medium.byte_order", {"little", "big"}) == "big"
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
                             ", " + std::to_string((*dims)[2]) + "] disagrees with grid " + quote(name) +
                             ", whose active voxels span " + std::to_string(data.dimensions[0]) +
                             " x " + std::to_string(data.dimensions[1]) + " x " +
                             std::to_string(data.dimensions[2]));
                g.dimensions = data.dimensions;
                g.densities = std::move(data.densities);
            }
        } catch (const grid_error& e) {
            fail("medium.file", e.what());
        }
        return g;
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
            if (g.value_type == "float" && floats.size() < 16) floats.push_back(quote(g.name, 48, false));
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
                 "missing, and " + f + " holds several float grids, none named 'density': " +
                     join(floats) + "; name one, e.g. \"grid\": \"" + quote(float_names[0], 48, false) + "\"");
        for (const vdb_grid_info& g : grids)
            if (g.name == chosen && g.level_set) level_set("medium.file", chosen);
        return chosen;
    }

    scenes::phase phase(const json& j) const {
        const section& s = typed(j, "phase", "the phase function");
        const std::string kind = s.variant;
        if (kind == "isotropic") return scenes::isotropic{};
        if (kind == "henyey_greenstein") {
            scenes::henyey_greenstein hg;
            get(j, "phase", "g", hg.g);
            return hg;
        }
        scenes::dual_lobe d;
        get(j, "phase", "g1", d.g1);
        get(j, "phase", "g2", d.g2);
        get(j, "phase", "blend", d.blend);
        return d;
    }

    scenes::lighting light(const json& j) const {
        check_object(j, "light", find_section("light", ""), "the light");
        scenes::lighting l;
        if (j.contains("sun")) {
            const json& s = j["sun"];
            check_object(s, "light.sun", find_section("light.sun", ""), "the sun");
            scenes::sun sun;
            get(s, "light.sun", "direction", sun.direction);
            get(s, "light.sun", "colour", sun.colour);
            get(s, "light.sun", "intensity", sun.intensity);
            get(s, "light.sun", "shadow_steps", sun.shadow_steps);
            l.sun_light = sun;
        }
        if (j.contains("ambient")) l.ambient = vector(j["ambient"], "light.ambient");
        return l;
    }

    scenes::emission emission(const json& j) const {
        const section& s = typed(j, "emission", "the emission");
        if (std::string(s.variant) == "none") return scenes::no_emission{};
        scenes::blackbody b;
        get(j, "emission", "density_lo", b.density_lo);
        get(j, "emission", "density_hi", b.density_hi);
        get(j, "emission", "kelvin_lo", b.kelvin_lo);
        get(j, "emission", "kelvin_hi", b.kelvin_hi);
        get(j, "emission", "lut_size", b.lut_size);
        return b;
    }

    scenes::marching march(const json& j) const {
        check_object(j, "march", find_section("march", ""), "the march");
        scenes::marching m;
        get(j, "march", "steps", m.steps);
        get(j, "march", "exit_transmittance", m.exit_transmittance);
        get(j, "march", "density_cutoff", m.density_cutoff);
        get(j, "march", "shadow_distance", m.shadow_distance);
        if (j.contains("integrator")) {
            const std::string name = string(j["integrator"], "march.integrator",
                                            {"brume", "recipe", "recipe_marched_shadow"});
            m.integrator = name == "recipe"                  ? scenes::integrator::recipe
                           : name == "recipe_marched_shadow" ? scenes::integrator::recipe_marched_shadow
                                                             : scenes::integrator::brume;
        }
        if (j.contains("span"))
            m.span = string(j["span"], "march.span", {"content", "box"}) == "box" ? scenes::march_span::box
                                                                                 : scenes::march_span::content;
        if (j.contains("offset")) {
            const json& o = j["offset"];
            if (o.is_string()) {
                string(o, "march.offset", {"jitter"});
                m.offset = scenes::jittered{};
            } else if (o.is_number()) {
                m.offset = o.get<double>();
            } else {
                fail("march.offset",
                     "expected a number in [0, 1] or the string 'jitter', got " + describe(o));
            }
        }
        return m;
    }

    scenes::camera camera(const json& j) const {
        check_object(j, "camera", find_section("camera", ""), "the camera");
        scenes::camera c;
        get(j, "camera", "eye", c.eye);
        get(j, "camera", "target", c.target);
        get(j, "camera", "up", c.up);
        get(j, "camera", "fov_y", c.fov_y);
        return c;
    }

    scenes::image_size image(const json& j) const {
        check_object(j, "image", find_section("image", ""), "the image");
        scenes::image_size im;
        get(j, "image", "width", im.width);
        get(j, "image", "height", im.height);
        return im;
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
        check_object(root, "", find_section("", ""), "a brume scene");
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
        s.medium = medium(root["medium"], base_dir);
        if (root.contains("phase")) s.phase = phase(root["phase"]);
        if (root.contains("light")) s.light = light(root["light"]);
        if (root.contains("emission")) s.emission = emission(root["emission"]);
        if (root.contains("march")) s.march = march(root["march"]);
        if (root.contains("camera")) s.camera = camera(root["camera"]);
        if (root.contains("image")) s.image = image(root["image"]);
        if (root.contains("background")) s.background = vector(root["background"], "background");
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
    bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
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
        throw load_error(source, "", "the scene text holds " + std::to_string(json_text.size()) +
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
    for (const section& s : sections())
        for (const std::string& k : s.keys) keys.insert(join_path(s.path, k));
    return {keys.begin(), keys.end()};
}

}  // namespace brume::scene_io
