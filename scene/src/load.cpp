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

std::string describe(const json& j) {
    std::string text = j.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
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
    explicit reader(std::string source) : source_(std::move(source)) {}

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
                fail(join_path(path, key), "unknown key in " + what + "; valid keys: " +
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
            fail(path, "'" + s + "' is not one of: " + join(allowed) + suggestion(s, allowed));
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
                fail("medium.format", "missing, and the extension of '" + relative.string() +
                                          "' does not tell it; give \"format\": \"raw\", "
                                          "\"nrrd\" or \"vdb\"");
        }
        if (format != "vdb" && j.contains("grid"))
            fail("medium.grid", "only for format 'vdb'; it names the grid of an OpenVDB file");
        if (!std::filesystem::exists(file))
            fail("medium.file", "grid file '" + file.string() + "' does not exist");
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
                             ", " + std::to_string((*dims)[2]) + "] disagrees with grid '" + name +
                             "', whose active voxels span " + std::to_string(data.dimensions[0]) +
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
        const std::string f = "'" + file.string() + "'";
        std::vector<std::string> all, floats;
        for (const vdb_grid_info& g : grids) {
            all.push_back(g.name + " (" + g.value_type + (g.level_set ? ", level set" : "") + ")");
            if (g.value_type == "float") floats.push_back(g.name);
        }
        const std::string listing = all.empty() ? "none" : join(all);
        const auto level_set = [&](const std::string& path, const std::string& name) {
            fail(path, "grid '" + name + "' of " + f +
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
                fail("medium.grid", "no grid named '" + *requested + "' in " + f +
                                        "; its grids: " + listing + suggestion(*requested, names));
            }
            if (it->value_type != "float")
                fail("medium.grid", "grid '" + *requested + "' of " + f + " holds " +
                                        it->value_type +
                                        " values; densities come from a float grid, here: " +
                                        (floats.empty() ? "none" : join(floats)));
            if (it->level_set) level_set("medium.grid", *requested);
            return *requested;
        }
        if (floats.empty())
            fail("medium.file", f +
                                    " holds no float grid; densities come from a float grid (its "
                                    "grids: " +
                                    listing + ")");
        std::string chosen;
        if (std::find(floats.begin(), floats.end(), "density") != floats.end())
            chosen = "density";
        else if (floats.size() == 1)
            chosen = floats[0];
        else
            fail("medium.grid",
                 "missing, and " + f + " holds several float grids, none named 'density': " +
                     join(floats) + "; name one, e.g. \"grid\": \"" + floats[0] + "\"");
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
                fail(p, "'" + t + "' is not a tweakable value of this scene; it offers: " +
                            join(list) + suggestion(t, list));
            s.tweakable.insert(t);
        }
    }

    scenes::scene scene(const json& root, const std::filesystem::path& base_dir) const {
        check_object(root, "", find_section("", ""), "a brume scene");
        if (!root.contains("brume_scene"))
            fail("brume_scene", "missing; a scene file starts with \"brume_scene\": " +
                                    std::to_string(scene_version));
        const json& version = root["brume_scene"];
        if (!version.is_number_integer())
            fail("brume_scene", "expected the version integer " + std::to_string(scene_version) +
                                    ", got " + describe(version));
        if (version.get<long long>() != scene_version)
            fail("brume_scene", "version " + version.dump() +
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
};

}  // namespace

scenes::scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir,
                          const std::string& source) {
    json root;
    try {
        root = json::parse(json_text.begin(), json_text.end());
    } catch (const json::parse_error& e) {
        throw load_error(source, "", std::string("not valid JSON: ") + e.what());
    } catch (const json::out_of_range& e) {  // a number beyond the range of double
        throw load_error(source, "", std::string("a number does not fit a double: ") + e.what());
    }
    return reader(source).scene(root, base_dir);
}

scenes::scene load_scene(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw load_error(file.string(), "", "cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_scene(text.str(), file.parent_path(), file.string());
}

std::vector<std::string> schema_keys() {
    std::set<std::string> keys;
    for (const section& s : sections())
        for (const std::string& k : s.keys) keys.insert(join_path(s.path, k));
    return {keys.begin(), keys.end()};
}

}  // namespace brume::scene_io
