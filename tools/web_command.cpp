// web_command.cpp - `brume web SCENE.json -o DIR`: a self-contained static WebGL2 page.
//
// The folder holds index.html and brume.js (tools/web/, embedded at build time by
// cmake/embed_files.cmake), the scene's WebGL2 program (render::scene_webgl2: scene.vert,
// scene.frag), its textures as the bytes the GLES path uploads (render::scene_textures) and
// manifest.json, which tells the page how to load and bind them. camera.eye is made tweakable,
// so the page's orbit camera is a uniform of the shader. The folder is written whole or not at
// all: into a temporary sibling, renamed into place at the end.
#include "web_command.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <brume/gpu/image.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "cli.hpp"

namespace brume::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

/// The minimum limits of WebGL2 (those of OpenGL ES 3.0, Table 6.28): every WebGL2 context
/// offers at least these, so a page within them runs wherever WebGL2 does.
constexpr int webgl2_min_max_3d_texture_size = 256;
constexpr int webgl2_min_max_texture_size = 2048;  // also MAX_RENDERBUFFER_SIZE

struct page_file {
    const char* name;
    const char* text;
};
constexpr page_file page_sources[] = {
#include "brume_web_page.inc"
};

struct web_args {
    std::string scene;
    std::string out;
    bool force = false;
    int width = 0, height = 0;
    std::vector<std::string> tweakables;
    bool any_grid_path = false;
};

// ---- What WebGL2 can serve ----------------------------------------------------------------

std::string dims_text(const std::array<int, 3>& d) {
    return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

/// Throws scenes::scene_error for what a WebGL2 page cannot rely on.
void check_webgl2_limits(const scenes::scene& s) {
    if (const auto* g = std::get_if<scenes::density_grid>(&s.medium))
        for (int k = 0; k < 3; ++k)
            if (g->dimensions[std::size_t(k)] > webgl2_min_max_3d_texture_size)
                throw scenes::scene_error(
                    "medium.dimensions",
                    "the grid is " + dims_text(g->dimensions) +
                        " voxels; a WebGL2 page can rely on 3D textures of at most " +
                        std::to_string(webgl2_min_max_3d_texture_size) +
                        " on a side (the spec's minimum MAX_3D_TEXTURE_SIZE); resample the grid "
                        "to at most " +
                        std::to_string(webgl2_min_max_3d_texture_size) +
                        "^3, or render it with brume render");
    if (const auto* b = std::get_if<scenes::blackbody>(&s.emission))
        if (b->lut_size > webgl2_min_max_texture_size)
            throw scenes::scene_error("emission.lut_size",
                                      std::to_string(b->lut_size) +
                                          " entries; the page keeps the table in a 2D "
                                          "texture, which WebGL2 guarantees up to " +
                                          std::to_string(webgl2_min_max_texture_size) +
                                          " texels wide (the spec's minimum MAX_TEXTURE_SIZE)");
    for (const auto& [path, side] :
         {std::pair{"image.width", s.image.width}, std::pair{"image.height", s.image.height}})
        if (side > webgl2_min_max_texture_size)
            throw scenes::scene_error(
                path, std::to_string(side) +
                          " pixels; the page renders into an RGBA32F texture "
                          "of the image's size, which WebGL2 guarantees up to " +
                          std::to_string(webgl2_min_max_texture_size) +
                          " (the spec's minimum MAX_TEXTURE_SIZE); pass a smaller --width / "
                          "--height");
}

// ---- The page's files -----------------------------------------------------------------------

void put_le32(std::string& out, std::uint32_t bits) {
    for (int k = 0; k < 4; ++k) out += char((bits >> (8 * k)) & 0xffu);
}

/// The texture's bytes as texImage receives them: float32 or binary16 little-endian, or bytes.
std::string texture_bytes(const gpu::texture_image& t) {
    std::string out;
    switch (t.format) {
        case gpu::texel_format::r8:
            out.assign(reinterpret_cast<const char*>(t.unorm8.data()), t.unorm8.size());
            break;
        case gpu::texel_format::r16f:
            // As the GLES path converts before its upload (gpu::to_half), not the browser.
            for (float f : t.floats) {
                const std::uint16_t h = gpu::to_half(f);
                out += char(h & 0xffu);
                out += char(h >> 8);
            }
            break;
        default:
            for (float f : t.floats) {
                std::uint32_t bits;
                std::memcpy(&bits, &f, 4);
                put_le32(out, bits);
            }
    }
    return out;
}

json texture_entry(const codegen::ShaderInterface::Sampler& smp, const gpu::texture_image& t,
                   const std::string& file, std::size_t bytes) {
    json j;
    j["name"] = smp.name;
    j["unit"] = smp.binding;
    j["file"] = file;
    j["bytes"] = bytes;
    j["target"] = t.dimensions == 3 ? "TEXTURE_3D" : "TEXTURE_2D";
    j["width"] = t.width;
    j["height"] = t.height;
    j["depth"] = t.depth;
    switch (t.format) {
        case gpu::texel_format::r8:
            j["internal_format"] = "R8", j["format"] = "RED", j["type"] = "UNSIGNED_BYTE";
            break;
        case gpu::texel_format::r16f:
            j["internal_format"] = "R16F", j["format"] = "RED", j["type"] = "HALF_FLOAT";
            break;
        case gpu::texel_format::r32f:
            j["internal_format"] = "R32F", j["format"] = "RED", j["type"] = "FLOAT";
            break;
        case gpu::texel_format::rgb32f:
            j["internal_format"] = "RGB32F", j["format"] = "RGB", j["type"] = "FLOAT";
            break;
        case gpu::texel_format::rgba32f:
            j["internal_format"] = "RGBA32F", j["format"] = "RGBA", j["type"] = "FLOAT";
            break;
    }
    j["filter"] = t.filter == gpu::texel_filter::linear ? "LINEAR" : "NEAREST";
    return j;
}

json vec_json(const scenes::vec3& v) { return json::array({v.x, v.y, v.z}); }

/// What the page lists under Settings: the scene's choices and its fixed values.
json settings(const scenes::scene& s, const std::string& source) {
    using scenes::format_number;
    using scenes::format_vector;
    json rows = json::array();
    auto row = [&rows](const std::string& k, const std::string& v) {
        rows.push_back(json::array({k, v}));
    };
    row("scene", source);
    std::visit(
        [&](const auto& m) {
            using M = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<M, scenes::homogeneous_box>) {
                row("medium", "homogeneous box (closed form)");
            } else if constexpr (std::is_same_v<M, scenes::height_fog>) {
                row("medium", std::string("height fog, ") + (m.bounds ? "in a box" : "unbounded"));
            } else if constexpr (std::is_same_v<M, scenes::density_grid>) {
                const char* read = m.filter == scenes::grid_filter::exact
                                       ? "R32F, texelFetch + brume_grid_trilinear"
                                   : m.filter == scenes::grid_filter::linear_r16f
                                       ? "R16F, hardware trilinear"
                                       : "R8, hardware trilinear";
                row("medium", "grid " + dims_text(m.dimensions) + " (" + read + ")");
            } else {
                row("medium", "noise cloud, " + std::to_string(m.octaves) + " octaves");
            }
        },
        s.medium);
    std::visit(
        [&](const auto& p) {
            using P = std::decay_t<decltype(p)>;
            if constexpr (std::is_same_v<P, scenes::isotropic>)
                row("phase", "isotropic");
            else if constexpr (std::is_same_v<P, scenes::henyey_greenstein>)
                row("phase", "Henyey-Greenstein, g " + format_number(p.g));
            else
                row("phase", "dual-lobe HG, g1 " + format_number(p.g1) + ", g2 " +
                                 format_number(p.g2) + ", blend " + format_number(p.blend));
        },
        s.phase);
    if (s.light.sun_light)
        row("sun", "direction " + format_vector(s.light.sun_light->direction) + ", " +
                       std::to_string(s.light.sun_light->shadow_steps) + " shadow steps");
    if (s.light.ambient) row("ambient", format_vector(*s.light.ambient));
    if (const auto* b = std::get_if<scenes::blackbody>(&s.emission))
        row("emission", "blackbody " + format_number(b->kelvin_lo) + " K to " +
                            format_number(b->kelvin_hi) + " K, " + std::to_string(b->lut_size) +
                            "-entry table");
    std::string offset = std::holds_alternative<scenes::jittered>(s.march.offset)
                             ? "jittered"
                             : format_number(std::get<double>(s.march.offset));
    row("march", std::to_string(s.march.steps) + " steps, exit below transmittance " +
                     format_number(s.march.exit_transmittance) + ", offset " + offset);
    row("camera", "target " + format_vector(s.camera.target) + ", up " +
                      format_vector(s.camera.up) + ", fov_y " + format_number(s.camera.fov_y) +
                      " degrees");
    row("background", format_vector(s.background));
    row("display", "exposure 1, Reinhard, sRGB (as brume render's PNG)");
    return rows;
}

using page = std::map<std::string, std::string>;

page build_page(const scenes::scene& s, const std::string& source) {
    const render::webgl2_program p = render::scene_webgl2(s);
    page files;
    for (const page_file& f : page_sources) files[f.name] = f.text;
    files["scene.vert"] = p.vertex;
    files["scene.frag"] = p.fragment;

    json m;
    m["brume_web"] = 1;
    m["title"] = fs::path(source).stem().string();
    m["image"] = {{"width", s.image.width}, {"height", s.image.height}};
    m["shaders"] = {{"vertex", "scene.vert"}, {"fragment", "scene.frag"}};
    m["extensions"] = json::array(
        {{{"name", "EXT_color_buffer_float"},
          {"why",
           "The page renders the scene into an RGBA32F texture (the linear radiance and "
           "transmittance that brume's GLES path reads back) and needs this extension "
           "to draw into float textures."}}});
    using Role = codegen::ShaderInterface::Role;
    json sizes, uniforms = json::array();
    for (const codegen::ShaderInterface::Uniform& u : p.interface.uniforms) {
        if (u.role == Role::image_width) {
            sizes["width"] = u.name;
            continue;
        }
        if (u.role == Role::image_height) {
            sizes["height"] = u.name;
            continue;
        }
        const auto v = std::find_if(p.uniforms.begin(), p.uniforms.end(),
                                    [&](const auto& x) { return x.uniform == u.name; });
        if (v == p.uniforms.end())
            throw std::logic_error("brume web: shader uniform " + u.name + " has no value");
        // The slider's range: the key's rule (brume/scene_schema.hpp), within its domain and wide
        // enough to explore around the scene's value.
        const scenes::scene_key* key = scenes::present_key(s, v->path);
        if (!key)
            throw std::logic_error("brume web: uniform " + u.name + " has no scene key " + v->path);
        const scenes::slider_rule slider = key->slider;
        json j;
        j["name"] = v->uniform;
        j["path"] = v->path;
        j["type"] = v->integer ? "int" : v->floats.size() == 3 ? "vec3" : "float";
        json value = json::array(), lo = json::array(), hi = json::array();
        const std::vector<double> values =
            v->integer ? std::vector<double>{double(v->int_value)}
                       : std::vector<double>(v->floats.begin(), v->floats.end());
        for (double x : values) {
            value.push_back(v->integer ? json(int(x)) : json(x));  // the float's exact value
            const auto [a, b] = slider.range(x);
            lo.push_back(v->integer ? json(int(a)) : json(a));
            hi.push_back(v->integer ? json(int(b)) : json(b));
        }
        j["value"] = value;
        j["min"] = lo;
        j["max"] = hi;
        j["control"] = v->path == "camera.eye" ? "orbit" : "slider";
        j["normalize"] = v->path == "light.sun.direction";
        uniforms.push_back(j);
    }
    m["size_uniforms"] = sizes;
    m["uniforms"] = uniforms;
    m["camera"] = {{"eye", vec_json(s.camera.eye)},
                   {"target", vec_json(s.camera.target)},
                   {"up", vec_json(s.camera.up)},
                   {"fov_y", s.camera.fov_y}};

    std::vector<std::uint8_t> bytes;
    std::vector<float> table;
    const std::vector<gpu::texture_image> textures =
        render::scene_textures(p.interface, s, bytes, table);
    json samplers = json::array();
    for (std::size_t k = 0; k < textures.size(); ++k) {
        const codegen::ShaderInterface::Sampler& smp = p.interface.samplers[k];
        const std::string file =
            smp.name == codegen::scene_emission_sampler ? "emission.bin" : "density.bin";
        files[file] = texture_bytes(textures[k]);
        samplers.push_back(texture_entry(smp, textures[k], file, files[file].size()));
    }
    m["samplers"] = samplers;
    m["settings"] = settings(s, fs::path(source).filename().string());
    // A byte of the file's name that is not UTF-8 shows as U+FFFD (JSON holds UTF-8 only).
    files["manifest.json"] = m.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
    return files;
}

// ---- Writing the folder whole or not at all -------------------------------------------------

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

[[noreturn]] void fail(const fs::path& dir, const std::string& why) {
    throw std::runtime_error("cannot write " + quoted(dir) + ": " + why);
}

/// A page brume web wrote before: --force replaces only such a folder.
bool is_page_folder(const fs::path& dir) {
    std::FILE* f = std::fopen((dir / "manifest.json").c_str(), "rb");
    if (!f) return false;
    char head[64] = {};
    const std::size_t n = std::fread(head, 1, sizeof head - 1, f);
    std::fclose(f);
    return std::string(head, n).find("\"brume_web\"") != std::string::npos;
}

void write_new_file(const fs::path& path, const std::string& bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) fail(path, std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            fail(path, std::strerror(e));
        }
        done += std::size_t(n);
    }
    if (::close(fd) != 0) fail(path, std::strerror(errno));
}

/// Removes a folder this command created; errors are ignored (it is cleanup after a failure).
void remove_quietly(const fs::path& dir) {
    std::error_code ec;
    fs::remove_all(dir, ec);
}

/// A new empty folder `.<name>.<tag>-XXXXXX` next to `dir`.
fs::path temporary_sibling(const fs::path& dir, const char* tag) {
    std::string pattern =
        (dir.parent_path() / ("." + dir.filename().string() + "." + tag + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr)
        fail(dir, "cannot create a folder in " + quoted(dir.parent_path()) + ": " +
                      std::strerror(errno));
    return pattern;
}

void write_folder(fs::path dir, const page& files, bool force) {
    if (dir.filename().empty()) dir = dir.parent_path();  // "out/" names out
    if (dir.empty()) throw std::runtime_error("the output folder is empty");
    if (dir.parent_path().empty()) dir = fs::path(".") / dir;
    const fs::path parent = dir.parent_path();
    struct stat st {};
    bool replace = false;
    if (::lstat(dir.c_str(), &st) == 0) {
        if (S_ISLNK(st.st_mode)) fail(dir, "it is a symbolic link; name the folder itself");
        if (!S_ISDIR(st.st_mode)) fail(dir, "it exists and is not a folder");
        std::error_code ec;
        const bool empty = fs::is_empty(dir, ec);
        if (ec) fail(dir, ec.message());
        if (!empty) {
            if (!force)
                fail(dir,
                     "the folder exists and is not empty; pass --force to replace a page "
                     "that brume web wrote there, or choose a new folder");
            if (!is_page_folder(dir))
                fail(dir,
                     "the folder is not a page that brume web wrote (it has no "
                     "manifest.json of one); --force replaces only such a folder, so "
                     "nothing was changed");
        }
        replace = !empty;
    } else if (errno == ENOTDIR) {
        fail(dir, quoted(parent) + " is not a folder");
    } else if (errno != ENOENT) {
        fail(dir, std::strerror(errno));
    }
    struct stat ps {};
    if (::stat(parent.c_str(), &ps) != 0)
        fail(dir, "the folder " + quoted(parent) + ": " + std::strerror(errno));
    if (!S_ISDIR(ps.st_mode)) fail(dir, quoted(parent) + " is not a folder");
    // As brume::io::write_file treats a read-only file: refused for root too, who could write.
    if ((ps.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0) {
        char mode[8];
        std::snprintf(mode, sizeof mode, "%04o", unsigned(ps.st_mode & 07777));
        fail(dir, "the folder " + quoted(parent) + " is read-only (mode " + mode +
                      "); make it writable or choose another place");
    }
    if (::access(parent.c_str(), W_OK) != 0)
        fail(dir, "cannot create a folder in " + quoted(parent) + ": " + std::strerror(errno));

    const fs::path tmp = temporary_sibling(dir, "tmp");
    try {
        for (const auto& [name, bytes] : files) write_new_file(tmp / name, bytes);
        const mode_t mask = ::umask(0);
        ::umask(mask);
        if (::chmod(tmp.c_str(), 0777 & ~mask) != 0) fail(tmp, std::strerror(errno));
        if (!replace) {
            if (::rename(tmp.c_str(), dir.c_str()) != 0) fail(dir, std::strerror(errno));
            return;
        }
        const fs::path old = temporary_sibling(dir, "old");
        if (::rename(dir.c_str(), old.c_str()) != 0) {
            const int e = errno;
            remove_quietly(old);
            fail(dir, std::string("cannot move the old page aside: ") + std::strerror(e));
        }
        if (::rename(tmp.c_str(), dir.c_str()) != 0) {
            const int e = errno;
            ::rename(old.c_str(), dir.c_str());  // put the old page back
            fail(dir, std::strerror(e));
        }
        remove_quietly(old);
    } catch (...) {
        remove_quietly(tmp);
        throw;
    }
}

int run_web(const web_args& a) {
    scenes::scene s = scene_io::load_scene(a.scene, {a.any_grid_path});
    if (a.width > 0) s.image.width = a.width;
    if (a.height > 0) s.image.height = a.height;
    for (const std::string& t : a.tweakables) s.tweakable.insert(t);
    s.tweakable.insert("camera.eye");  // the orbit camera
    try {
        scenes::validate(s);  // --tweakable, --width and --height as the file's values
        check_webgl2_limits(s);
    } catch (const scenes::scene_error& e) {
        throw std::runtime_error(a.scene + ": " + e.what());
    }
    const page files = build_page(s, a.scene);
    write_folder(a.out, files, a.force);
    std::size_t total = 0;
    for (const auto& f : files) total += f.second.size();
    std::fprintf(stderr,
                 "brume web: %s -> %s (%zu files, %.1f KB); serve it with\n"
                 "    python3 -m http.server --directory %s\n",
                 a.scene.c_str(), a.out.c_str(), files.size(), double(total) / 1024.0,
                 a.out.c_str());
    return 0;
}

}  // namespace

web_command add_web(CLI::App& app) {
    auto a = std::make_shared<web_args>();
    CLI::App* c = app.add_subcommand(
        "web",
        "write a static WebGL2 page of a scene: the generated shaders, an orbit camera "
        "and a slider per tweakable (docs/web.md)");
    c->add_option("scene", a->scene, "the scene file (docs/scenes.md)")
        ->required()
        ->check(non_empty_path);
    c->add_option("-o,--output", a->out,
                  "the folder to write (created; its parent must exist and be writable)")
        ->required()
        ->check(non_empty_path);
    add_any_grid_path_flag(c, a->any_grid_path);
    c->add_flag("--force", a->force,
                "replace the folder when it holds a page that brume web wrote before");
    c->add_option("--width", a->width, "image width in pixels (default: the scene's)")
        ->check(brume::tools::integer_in(1, webgl2_min_max_texture_size));
    c->add_option("--height", a->height, "image height in pixels (default: the scene's)")
        ->check(brume::tools::integer_in(1, webgl2_min_max_texture_size));
    c->add_option("--tweakable", a->tweakables,
                  "also keep this scene value as a uniform with a slider (repeatable; a path "
                  "as in the scene's \"tweakable\" list)");
    return {c, [a] { return run_web(*a); }};
}

}  // namespace brume::tools
