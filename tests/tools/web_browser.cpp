// web_browser.cpp - the pages of `brume web` in a real browser: headless Chromium with software
// WebGL2 (SwiftShader), driven by its command line alone (--dump-dom, --screenshot; no client
// library), compared with brume's own GLES render (llvmpipe) of the same scene and camera.
//
// The examples' pages, written by the brume command as a user runs it, are served by
// `python3 -m http.server` (as docs/web.md tells users) and opened as frames of a harness page,
// each with the page's test hooks (tools/web/brume.js): after each step it puts the RGBA32F
// pixels of its scene pass, the 8-bit canvas and the uniform values it set into
// #brume-readback, which the harness gathers into the one DOM that --dump-dom prints.
// One process, and one browser run, per group (BRUME_WEB_TEST_GROUP): each example page alone,
// and the message pages together; CTest runs each as its own test with its own limit.
// Steps: the page as loaded; a slider moved (through its input event, as a user does); a drag
// and a wheel turn on the canvas. Each canvas is kept as a PNG, and each page as Chromium drew
// it: the harness's --screenshot, cut into one picture per frame, which must show the page's
// canvas where the page says it is.
//
// Skipped (exit 77, CTest SKIP_RETURN_CODE) where no Chromium, no python3 or no GLES is found,
// or Chromium cannot start; BRUME_CHROMIUM names the browser to use.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "gpu_test.hpp"

extern char** environ;

namespace web_test {
bool write_png_rgb(const std::string& path, const unsigned char* rgb, int w, int h, int stride);
bool read_png_rgb(const std::string& path, std::vector<unsigned char>& rgb, int& w, int& h,
                  std::string& why);
}  // namespace web_test

namespace {

namespace fs = std::filesystem;
namespace sc = brume::scenes;
using json = nlohmann::json;
using brume::render::image;

const fs::path examples = fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes";
/// The pages one process opens, from BRUME_WEB_TEST_GROUP: an example's name (its page) or
/// "messages" (the pages that must show a message instead of an image). CTest runs one process
/// per group, each with its own browser runs and limits, so that the suite's time grows with
/// the pages and a slow or busy machine makes it slower, not red.
struct test_group {
    std::string name;
    bool messages = false;
};
const test_group& the_group() {
    static const test_group g = [] {
        const char* e = std::getenv("BRUME_WEB_TEST_GROUP");
        if (!e || !*e) {
            std::fprintf(stderr,
                         "brume_web_browser_tests: set BRUME_WEB_TEST_GROUP to an example's name "
                         "(cloud, fire, fog, homogeneous_box, noise, smoke) or to 'messages'\n");
            std::exit(2);
        }
        return test_group{e, std::string(e) == "messages"};
    }();
    return g;
}

const fs::path out_dir = fs::path(BRUME_WEB_TEST_OUT) / the_group().name;

// Small images: SwiftShader compiles the grid shaders for seconds; the pixels cost little.
constexpr int width = 64, height = 48;
// Each frame of the harness: wide enough for the page's canvas and panel side by side.
constexpr int frame_w = 900, frame_h = 600, columns = 4;

/// The comparison bound of a browser frame against brume's GLES render, over all four
/// channels (render::compare: peak = the reference's largest value). Both are float32 GPUs
/// running the same GLSL; what differs is their exp, pow, inversesqrt and division, which
/// GLSL ES leaves a few ulp apart, compounded over a march. Measured 141.9-156.4 dB across
/// the examples (SwiftShader in Chromium 156 against llvmpipe); a perturbation of the scene
/// that a viewer would barely see (σ ×1.1) gives 35.2-45.9 dB, so 90 dB, the bound of brume-scenes
/// between GPU backends (docs/render.md), separates the two with a wide margin on each side.
constexpr double min_psnr_db = 90.0;
/// A page's canvas in its screenshot (scaled up from 64 x 48 by the browser's smooth filter,
/// sampled at each canvas pixel's centre) against the canvas read back from the page: mean
/// difference over RGB in 8-bit levels. Measured 0.00-0.21 (the filter's blend near edges);
/// another example's canvas in its place gives 30-150.
constexpr double max_screenshot_levels = 2.0;
/// Every Chromium run is killed after this long (timeout(1)), so that a browser that hangs
/// fails the test with a message instead of stalling CTest until its own timeout.
constexpr int chromium_timeout_s = 240;
/// The canvas (8 bits after brume render's tone map, applied by the page's display shader)
/// against the tone map of the GLES render: rounding of the two float paths differs by at
/// most one level where a value sits next to a rounding boundary.
constexpr int max_canvas_levels = 1;

[[noreturn]] void skip(const std::string& why) {
    std::printf("SKIPPED: %s\n", why.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "SKIPPED: %s\n", why.c_str());
    std::exit(77);
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
    REQUIRE(out.good());
}

std::string q(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

int shell(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string tail(const std::string& s, std::size_t n = 1500) {
    return s.size() <= n ? s : "..." + s.substr(s.size() - n);
}

/// The browser: BRUME_CHROMIUM, else chromium or chromium-browser on PATH; "" when none.
std::string find_chromium() {
    if (const char* e = std::getenv("BRUME_CHROMIUM"); e && *e) return e;
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    for (std::string dir; std::getline(dirs, dir, ':');)
        for (const char* name : {"chromium", "chromium-browser"}) {
            const fs::path p = fs::path(dir) / name;
            if (::access(p.c_str(), X_OK) == 0) return p.string();
        }
    return {};
}

/// `python3 -m http.server` on a free port of 127.0.0.1, serving `root`; stopped (by its pid)
/// when destroyed.
class static_server {
public:
    explicit static_server(const fs::path& root) {
        const fs::path log = root.parent_path() / "http-server.log";
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        const std::string dir = root.string();
        const char* argv[] = {"python3", "-u",        "-m",          "http.server", "0",
                              "--bind",  "127.0.0.1", "--directory", dir.c_str(),   nullptr};
        const int rc =
            posix_spawnp(&pid_, "python3", &fa, nullptr, const_cast<char**>(argv), environ);
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) skip("cannot start python3 -m http.server (is python3 installed?)");
        // It prints "Serving HTTP on 127.0.0.1 port N (...)" once it listens.
        for (int k = 0; k < 400 && port_ == 0; ++k) {
            const std::string text = slurp(log);
            const std::size_t at = text.find(" port ");
            if (at != std::string::npos) port_ = std::atoi(text.c_str() + at + 6);
            int status = 0;
            if (port_ == 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                skip("python3 -m http.server exited: " + tail(text));
            }
            if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (port_ == 0) skip("python3 -m http.server printed no port within 20 s");
    }
    ~static_server() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    std::string url(const std::string& path) const {
        return "http://127.0.0.1:" + std::to_string(port_) + "/" + path;
    }

private:
    pid_t pid_ = -1;
    int port_ = 0;
};

std::string html_unescape(const std::string& s) {
    std::string out;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] != '&') {
            out += s[k];
            continue;
        }
        const std::size_t end = s.find(';', k);
        const std::string name = end == std::string::npos ? "" : s.substr(k + 1, end - k - 1);
        const std::map<std::string, char> known = {{"amp", '&'},  {"lt", '<'},   {"gt", '>'},
                                                   {"quot", '"'}, {"#39", '\''}, {"nbsp", ' '}};
        const auto it = known.find(name);
        if (it == known.end()) {
            out += '&';
            continue;
        }
        out += it->second;
        k = end;
    }
    return out;
}

/// The text of the element `<pre id="ID" ...>` in a dumped DOM; "" when absent.
std::string element_text(const std::string& dom, const std::string& id) {
    const std::size_t open = dom.find("<pre id=\"" + id + "\"");
    if (open == std::string::npos) return {};
    const std::size_t start = dom.find('>', open);
    const std::size_t end = dom.find("</pre>", start);
    if (start == std::string::npos || end == std::string::npos) return {};
    return html_unescape(dom.substr(start + 1, end - start - 1));
}

std::vector<unsigned char> base64_decode(const std::string& s) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    unsigned bits = 0;
    int have = 0;
    for (char c : s) {
        const int v = value(c);
        if (v < 0) continue;  // '=' padding
        bits = (bits << 6) | unsigned(v);
        have += 6;
        if (have >= 8) {
            have -= 8;
            out.push_back(static_cast<unsigned char>((bits >> have) & 0xffu));
        }
    }
    return out;
}

image float_frame(const json& frame) {
    const std::vector<unsigned char> bytes = base64_decode(frame.at("rgba32f").get<std::string>());
    image img(width, height);
    REQUIRE(bytes.size() == img.rgba.size() * 4);
    std::memcpy(img.rgba.data(), bytes.data(), bytes.size());
    return img;
}

// ---- The pages ----------------------------------------------------------------------------

/// An example page and the slider its test moves: `factor` times the value at `path`, with
/// `darker` saying whether the mean transmittance must fall (more medium) and `brighter`
/// whether the mean radiance must rise.
struct page_case {
    std::string name;
    std::string path;  ///< a tweakable of the scene, or added with --tweakable
    bool added;        ///< not in the scene file's own tweakable list
    double factor;
    enum class expect { less_transmittance, more_transmittance, more_radiance, less_radiance } e;
};

const std::vector<page_case>& all_page_cases() {
    using E = page_case::expect;
    static const std::vector<page_case> cases = {
        {"cloud", "medium.density_scale", true, 2.0, E::less_transmittance},
        {"fire", "light.sun.intensity", false, 4.0, E::more_radiance},
        {"fog", "light.sun.intensity", false, 0.5, E::less_radiance},
        {"homogeneous_box", "medium.sigma_s", true, 2.0, E::less_transmittance},
        {"noise", "medium.density_scale", true, 0.5, E::more_transmittance},
        {"smoke", "medium.density_scale", true, 2.0, E::less_transmittance},
    };
    return cases;
}

/// The example page of this process's group (none for the message group).
const std::vector<page_case>& page_cases() {
    static const std::vector<page_case> mine = [] {
        std::vector<page_case> out;
        for (const page_case& c : all_page_cases())
            if (c.name == the_group().name) out.push_back(c);
        if (out.empty() && !the_group().messages) {
            std::fprintf(stderr,
                         "brume_web_browser_tests: BRUME_WEB_TEST_GROUP '%s' is neither an "
                         "example page nor 'messages'\n",
                         the_group().name.c_str());
            std::exit(2);
        }
        return out;
    }();
    return mine;
}

/// The orbit step: a drag of (drag_x, drag_y) pixels and a wheel turn of `wheel`.
constexpr int drag_x = 60, drag_y = 25, wheel = 150;

std::string uniform_of(const std::string& path) { return brume::codegen::scene_uniform_name(path); }

/// Sets the scene value at `path` (the paths page_cases and the orbit use).
void set_value(sc::scene& s, const std::string& path, const std::vector<double>& v) {
    REQUIRE(!v.empty());
    if (path == "camera.eye") {
        REQUIRE(v.size() == 3);
        s.camera.eye = {v[0], v[1], v[2]};
    } else if (path == "light.sun.intensity") {
        s.light.sun_light->intensity = v[0];
    } else if (path == "medium.density_scale") {
        if (auto* g = std::get_if<sc::density_grid>(&s.medium))
            g->density_scale = v[0];
        else
            std::get<sc::noise_cloud>(s.medium).density_scale = v[0];
    } else if (path == "medium.sigma_s") {
        std::get<sc::homogeneous_box>(s.medium).sigma_s = v[0];
    } else {
        FAIL("set_value: no setter for " << path);
    }
}

double get_value(const sc::scene& s, const std::string& path) {
    if (path == "light.sun.intensity") return s.light.sun_light->intensity;
    if (path == "medium.density_scale") {
        if (const auto* g = std::get_if<sc::density_grid>(&s.medium)) return g->density_scale;
        return std::get<sc::noise_cloud>(s.medium).density_scale;
    }
    if (path == "medium.sigma_s") return std::get<sc::homogeneous_box>(s.medium).sigma_s;
    FAIL("get_value: no getter for " << path);
    return 0;
}

/// The scene a page shows: the example at the test's size with the page's tweakables.
sc::scene page_scene(const page_case& c) {
    sc::scene s = brume::scene_io::load_scene(examples / (c.name + ".json"));
    s.image = {width, height};
    s.tweakable.insert("camera.eye");
    if (c.added) s.tweakable.insert(c.path);
    sc::validate(s);
    return s;
}

image gles_render(const sc::scene& s) {
    const brume::render::scene_program p = brume::render::scene_shaders(s);
    return brume::render::run_scene_gles(brume::gpu::test::gles(), p, s);
}

/// The scene with the uniform values a frame reports applied (the paths this test moves).
sc::scene as_reported(const page_case& c, const json& frame) {
    sc::scene s = page_scene(c);
    for (const std::string& path : {std::string("camera.eye"), c.path}) {
        const json& v = frame.at("uniforms").at(uniform_of(path));
        set_value(s, path, v.get<std::vector<double>>());
    }
    return s;
}

/// σa and σs of the medium ×1.1: a change a viewer would barely notice.
sc::scene perturbed(sc::scene s) {
    std::visit(
        [](auto& m) {
            m.sigma_a *= 1.1;
            m.sigma_s *= 1.1;
        },
        s.medium);
    return s;
}

double mean_channel(const image& img, int channel) {
    double sum = 0;
    for (std::size_t k = std::size_t(channel); k < img.rgba.size(); k += 4) sum += img.rgba[k];
    return sum / double(img.rgba.size() / 4);
}

double mean_radiance(const image& img) {
    return (mean_channel(img, 0) + mean_channel(img, 1) + mean_channel(img, 2)) / 3.0;
}

/// The largest difference, in 8-bit levels over RGB, of the canvas from the tone map of `ref`.
int canvas_levels(const json& frame, const image& ref) {
    const std::vector<unsigned char> canvas =
        base64_decode(frame.at("canvas_rgba8").get<std::string>());
    REQUIRE(canvas.size() == std::size_t(width) * height * 4);
    brume::render::tonemap t;
    t.sky = glm::vec3(0.0f);  // the background is in the image, as in brume render
    t.exposure = 1.0f;
    const std::vector<unsigned char> rgb = brume::render::tonemap_rgb8(ref, t);
    int worst = 0;
    for (std::size_t p = 0; p < std::size_t(width) * height; ++p)
        for (std::size_t c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(canvas[p * 4 + c]) - int(rgb[p * 3 + c])));
    return worst;
}

// ---- One browser run ----------------------------------------------------------------------

/// An 8-bit RGB picture, rows from the top.
struct picture {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    const unsigned char* at(int x, int y) const { return &rgb[(std::size_t(y) * w + x) * 3]; }
};

/// The w x h part of `p` at (x, y).
picture crop(const picture& p, int x, int y, int w, int h) {
    picture out{w, h, {}};
    for (int row = y; row < y + h; ++row)
        out.rgb.insert(out.rgb.end(), p.at(x, row), p.at(x + w, row));
    return out;
}

struct browser_run {
    json pages;  ///< page name -> its #brume-readback (frames, or an error)
    std::map<std::string, picture> screenshots;  ///< page name -> its part of a --screenshot
    std::string no_webgl2;  ///< #brume-readback of a page in a browser without WebGL
    std::string from_file;  ///< #brume-readback of a page opened as file://
    double seconds = 0;
    std::map<std::string, double> browser_seconds;  ///< each Chromium run's wall time
};

std::string chromium_command(const std::string& chromium, const fs::path& profile,
                             const std::string& extra, const std::string& url, const fs::path& dom,
                             const fs::path& log) {
    // The virtual time budget lets the page's fetches and frames finish before the dump; it
    // counts virtual time, which stands still while SwiftShader compiles a shader.
    // One CSS pixel per screenshot pixel. --hide-scrollbars is what lets the harness's
    // --screenshot finish: without it this Chromium (156) never takes it (killed after 150 and
    // 240 s, alone or beside the other runs, frames overflowing or not), while the same run
    // with it takes 80-95 s, as long as --dump-dom alone (docs/web.md).
    return "timeout -k 5 " + std::to_string(chromium_timeout_s) + " " + q(chromium) +
           " --headless=new --use-angle=swiftshader --enable-unsafe-swiftshader --no-sandbox"
           " --no-first-run --no-default-browser-check --disable-extensions"
           " --disable-background-networking --disable-component-update --user-data-dir=" +
           q(profile.string()) +
           " --virtual-time-budget=20000 --hide-scrollbars"
           " --force-device-scale-factor=1 " +
           extra + " --dump-dom " + q(url) + " >" + q(dom.string()) + " 2>" + q(log.string());
}

/// A --screenshot Chromium wrote, which must be a PNG of the window's size.
picture read_screenshot(const fs::path& png, int w, int h) {
    picture p;
    std::string why;
    INFO("the screenshot " << png.string());
    REQUIRE_MESSAGE(fs::exists(png), "Chromium wrote no screenshot");
    const bool ok = web_test::read_png_rgb(png.string(), p.rgb, p.w, p.h, why);
    REQUIRE_MESSAGE(ok, "not a PNG: " << why);
    REQUIRE(p.w == w);
    REQUIRE(p.h == h);
    return p;
}

void write_picture(const fs::path& png, const picture& p) {
    REQUIRE(web_test::write_png_rgb(png.string(), p.rgb.data(), p.w, p.h, p.w * 3));
}

void write_error_pages(const fs::path& site) {
    // The box's page with a fragment shader that cannot compile, and one that asks for an
    // extension no browser has: each must show its message and the driver's log.
    for (const char* name : {"broken_shader", "missing_extension"}) {
        fs::remove_all(site / name);
        fs::copy(site / "homogeneous_box", site / name, fs::copy_options::recursive);
    }
    spit(site / "broken_shader" / "scene.frag",
         slurp(site / "homogeneous_box" / "scene.frag") + "\nthis is not GLSL;\n");
    std::string manifest = slurp(site / "homogeneous_box" / "manifest.json");
    const std::string ext = "\"EXT_color_buffer_float\"";
    const std::size_t at = manifest.find(ext);
    REQUIRE(at != std::string::npos);
    manifest.replace(at, ext.size(), "\"EXT_brume_not_an_extension\"");
    spit(site / "missing_extension" / "manifest.json", manifest);
}

/// A page holding `frames` (name, url) side by side; once every frame has filled its
/// #brume-readback, their texts are gathered into #results.
std::string harness_html(const json& frames) {
    return R"(<!doctype html>
<html><head><meta charset="utf-8"><style>
body { margin: 0; background: #000; display: grid; grid-template-columns: repeat()" +
           std::to_string(columns) + ", " + std::to_string(frame_w) + R"(px); }
iframe { border: 0; width: )" +
           std::to_string(frame_w) + "px; height: " + std::to_string(frame_h) + R"(px; }
</style></head><body>
<pre id="results" hidden></pre>
<script>
const pages = )" +
           frames.dump() +
           R"(;
const frames = pages.map((p) => {
  const f = document.createElement('iframe');
  f.src = p.url;
  document.body.append(f);
  return f;
});
function gather() {
  const results = {};
  let done = true;
  pages.forEach((p, k) => {
    const d = frames[k].contentDocument;
    const e = d && d.getElementById('brume-readback');
    if (e && e.textContent) results[p.name] = JSON.parse(e.textContent);
    else done = false;
  });
  if (done) document.getElementById('results').textContent = JSON.stringify(results);
  else setTimeout(gather, 50);
}
gather();
</script></body></html>
)";
}

const browser_run& run_browser() {
    static const browser_run result = [] {
        const std::string chromium = find_chromium();
        if (chromium.empty())
            skip(
                "no Chromium found (chromium or chromium-browser on PATH, or BRUME_CHROMIUM); "
                "scripts/install-deps installs Debian's chromium");
        (void)brume::gpu::test::gles();  // skips where GLES is unavailable
        const test_group& g = the_group();
        const auto start = std::chrono::steady_clock::now();
        fs::remove_all(out_dir);
        const fs::path site = out_dir / "site";
        fs::create_directories(site);
        // The message pages are made from the box's page.
        std::vector<page_case> written = page_cases();
        if (g.messages) written.push_back(all_page_cases()[3]);
        for (const page_case& c : written) {
            std::string args = q((examples / (c.name + ".json")).string()) + " -o " +
                               q((site / c.name).string()) + " --width " + std::to_string(width) +
                               " --height " + std::to_string(height);
            if (c.added) args += " --tweakable " + c.path;
            const fs::path log = out_dir / ("brume-web-" + c.name + ".log");
            const int rc = shell("\"" BRUME_CLI_PATH "\" web " + args + " 2>" + q(log.string()));
            INFO(slurp(log));
            REQUIRE(rc == 0);
        }
        if (g.messages) write_error_pages(site);

        // The group's harness: the example page (read back), or the error pages (read back).
        json frames = json::array();
        for (const page_case& c : page_cases()) {
            const sc::scene s = page_scene(c);
            const std::string set =
                uniform_of(c.path) + ",0," + sc::format_number(get_value(s, c.path) * c.factor);
            frames.push_back({{"name", c.name},
                              {"url", c.name + "/index.html?readback&set=" + set + "&drag=" +
                                          std::to_string(drag_x) + "," + std::to_string(drag_y) +
                                          "&wheel=" + std::to_string(wheel)}});
        }
        if (g.messages)
            for (const char* name : {"broken_shader", "missing_extension"})
                frames.push_back(
                    {{"name", name}, {"url", std::string(name) + "/index.html?readback"}});
        spit(site / "harness.html", harness_html(frames));
        const static_server server(site);
        auto window_of = [](const json& f) {
            const int n = int(f.size()), rows = (n + columns - 1) / columns;
            return std::pair{std::min(n, columns) * frame_w, rows * frame_h};
        };
        auto window_flag = [](std::pair<int, int> wh) {
            return "--window-size=" + std::to_string(wh.first) + "," + std::to_string(wh.second);
        };
        // One browser at a time, each with its screenshot and its own limit (chromium_timeout_s,
        // exit status kept, 124: killed): the harness; for the message group also a browser
        // without WebGL and a page from file://.
        const std::pair<int, int> harness_window = window_of(frames), single{frame_w, frame_h};
        struct launch {
            std::string name, extra, url;
        };
        std::vector<launch> launches = {
            {"harness", window_flag(harness_window), server.url("harness.html")}};
        if (g.messages) {
            launches.push_back({"no-webgl", "--disable-3d-apis " + window_flag(single),
                                server.url("homogeneous_box/index.html?readback")});
            launches.push_back(
                {"file", window_flag(single),
                 "file://" + (site / "homogeneous_box" / "index.html").string() + "?readback"});
        }
        browser_run r;
        for (const launch& l : launches) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::string cmd = chromium_command(
                chromium, out_dir / ("profile-" + l.name),
                l.extra + " --screenshot=" + q((out_dir / (l.name + ".png")).string()), l.url,
                out_dir / (l.name + ".dom"), out_dir / ("chromium-" + l.name + ".log"));
            const int code = shell(cmd);
            r.browser_seconds[l.name] =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (l.name == "harness" &&
                slurp(out_dir / "harness.dom").find("<html") == std::string::npos && code != 124 &&
                code != 137)
                skip("Chromium did not start (exit " + std::to_string(code) +
                     "): " + tail(slurp(out_dir / "chromium-harness.log")));
            INFO("Chromium (" << l.name << ", " << l.url << ") exit " << code << " after "
                              << r.browser_seconds[l.name] << " s; its log ends: "
                              << tail(slurp(out_dir / ("chromium-" + l.name + ".log"))));
            REQUIRE_MESSAGE((code != 124 && code != 137), "Chromium did not finish within "
                                                              << chromium_timeout_s
                                                              << " s and was killed");
            REQUIRE(code == 0);
        }
        const std::string results = element_text(slurp(out_dir / "harness.dom"), "results");
        INFO("the harness gathered no results; Chromium's log ends: "
             << tail(slurp(out_dir / "chromium-harness.log")));
        REQUIRE(!results.empty());
        r.pages = json::parse(results);
        if (g.messages) {
            r.no_webgl2 = element_text(slurp(out_dir / "no-webgl.dom"), "brume-readback");
            r.from_file = element_text(slurp(out_dir / "file.dom"), "brume-readback");
        }

        // Each page as Chromium drew it: its frame of the harness's screenshot, or a whole one.
        {
            const picture p = read_screenshot(out_dir / "harness.png", harness_window.first,
                                              harness_window.second);
            for (std::size_t k = 0; k < frames.size(); ++k) {
                const std::string name = frames[k].at("name");
                r.screenshots[name] = crop(p, int(k % columns) * frame_w,
                                           int(k / columns) * frame_h, frame_w, frame_h);
                write_picture(out_dir / (name + "-screenshot.png"), r.screenshots[name]);
            }
            fs::remove(out_dir / "harness.png");  // kept cut, page by page
        }
        if (g.messages) {
            r.screenshots["no_webgl2"] =
                read_screenshot(out_dir / "no-webgl.png", frame_w, frame_h);
            r.screenshots["file_url"] = read_screenshot(out_dir / "file.png", frame_w, frame_h);
        }

        // The example's canvas after each step, as the page showed it.
        for (const page_case& c : page_cases()) {
            if (!r.pages.contains(c.name) || !r.pages[c.name].contains("frames")) continue;
            for (const json& f : r.pages[c.name]["frames"]) {
                const std::vector<unsigned char> rgba =
                    base64_decode(f.at("canvas_rgba8").get<std::string>());
                if (rgba.size() != std::size_t(width) * height * 4) continue;
                std::vector<unsigned char> rgb;
                for (std::size_t k = 0; k < rgba.size(); k += 4)
                    rgb.insert(rgb.end(), {rgba[k], rgba[k + 1], rgba[k + 2]});
                web_test::write_png_rgb(
                    (out_dir / (c.name + "-" + f.at("label").get<std::string>() + ".png")).string(),
                    rgb.data(), width, height, width * 3);
            }
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string browsers;
        for (const auto& [name, sec] : r.browser_seconds) {
            char b[64];
            std::snprintf(b, sizeof b, "%s%s %.1f s", browsers.empty() ? "" : ", ", name.c_str(),
                          sec);
            browsers += b;
        }
        std::printf("browser group %s: %zu page(s) in %.1f s in all (Chromium: %s); output in %s\n",
                    g.name.c_str(), r.pages.size(), r.seconds, browsers.c_str(), out_dir.c_str());
        return r;
    }();
    return result;
}

const json& page_result(const std::string& name) {
    const browser_run& r = run_browser();
    REQUIRE(r.pages.contains(name));
    const json& p = r.pages.at(name);
    INFO(name << ": " << p.value("error", std::string()));
    REQUIRE_FALSE(p.contains("error"));
    REQUIRE(p.at("frames").size() == 3);
    return p;
}

const json& frame_of(const json& page, const std::string& label) {
    for (const json& f : page.at("frames"))
        if (f.at("label") == label) return f;
    FAIL("no frame " << label);
    return page;
}

}  // namespace

TEST_CASE("every example page renders in Chromium what brume's GLES path renders") {
    for (const page_case& c : page_cases()) {
        CAPTURE(c.name);
        const json& page = page_result(c.name);
        const json& frame = frame_of(page, "default");
        const sc::scene s = page_scene(c);
        // The page uploads the scene's own values: the orbit has not moved yet.
        const std::vector<double> eye =
            frame.at("uniforms").at("brume_camera_eye").get<std::vector<double>>();
        REQUIRE(eye.size() == 3);
        for (int k = 0; k < 3; ++k) CHECK(eye[std::size_t(k)] == double(float(s.camera.eye[k])));
        const image browser = float_frame(frame);
        const image ref = gles_render(s);
        const brume::render::comparison same = brume::render::compare(ref, browser);
        const brume::render::comparison off =
            brume::render::compare(gles_render(perturbed(s)), browser);
        const int levels = canvas_levels(frame, ref);
        std::printf(
            "%-16s browser vs GLES %6.1f dB (max |d| %.2g), vs the perturbed scene %5.1f dB; "
            "canvas within %d levels\n",
            c.name.c_str(), same.psnr, same.max_abs, off.psnr, levels);
        CHECK(same.non_finite == 0);
        CHECK(same.psnr >= min_psnr_db);
        CHECK(off.psnr < min_psnr_db);  // the comparison can fail
        CHECK(levels <= max_canvas_levels);
    }
}

TEST_CASE("a slider sets its uniform: the image changes as the value says") {
    using E = page_case::expect;
    for (const page_case& c : page_cases()) {
        CAPTURE(c.name);
        CAPTURE(c.path);
        const json& page = page_result(c.name);
        const json& before = frame_of(page, "default");
        const json& after = frame_of(page, "set");
        const sc::scene s = page_scene(c);
        const double wanted = get_value(s, c.path) * c.factor;
        const double got = after.at("uniforms").at(uniform_of(c.path)).at(0).get<double>();
        CHECK(got == double(float(wanted)));  // the slider's value reached the uniform
        const image b = float_frame(before), a = float_frame(after);
        const image ref = gles_render(as_reported(c, after));
        const brume::render::comparison same = brume::render::compare(ref, a);
        const brume::render::comparison unchanged = brume::render::compare(gles_render(s), a);
        std::printf(
            "%-16s %s x%g: vs GLES of the changed scene %6.1f dB, of the unchanged %5.1f dB; "
            "mean transmittance %.4f -> %.4f, radiance %.4f -> %.4f\n",
            c.name.c_str(), c.path.c_str(), c.factor, same.psnr, unchanged.psnr, mean_channel(b, 3),
            mean_channel(a, 3), mean_radiance(b), mean_radiance(a));
        CHECK(same.psnr >= min_psnr_db);
        CHECK(unchanged.psnr < min_psnr_db);
        switch (c.e) {
            case E::less_transmittance:
                CHECK(mean_channel(a, 3) < mean_channel(b, 3));
                break;
            case E::more_transmittance:
                CHECK(mean_channel(a, 3) > mean_channel(b, 3));
                break;
            case E::more_radiance:
                CHECK(mean_radiance(a) > mean_radiance(b));
                break;
            case E::less_radiance:
                CHECK(mean_radiance(a) < mean_radiance(b));
                break;
        }
    }
}

TEST_CASE(
    "the orbit camera is the eye uniform: a drag and a wheel turn render what GLES renders there") {
    for (const page_case& c : page_cases()) {
        CAPTURE(c.name);
        const json& page = page_result(c.name);
        const json& frame = frame_of(page, "orbit");
        const sc::scene s = page_scene(c);
        const std::vector<double> eye =
            frame.at("uniforms").at("brume_camera_eye").get<std::vector<double>>();
        const glm::dvec3 e{eye[0], eye[1], eye[2]};
        // The wheel moves the eye out by exp(wheel / 1000); the drag turns it about the target.
        const double r0 = glm::length(s.camera.eye - s.camera.target);
        CHECK(glm::length(e - s.camera.target) ==
              doctest::Approx(r0 * std::exp(wheel * 0.001)).epsilon(1e-5));
        CHECK(glm::length(e - s.camera.eye) > 0.1 * r0);
        const image browser = float_frame(frame);
        const brume::render::comparison same =
            brume::render::compare(gles_render(as_reported(c, frame)), browser);
        const brume::render::comparison before =
            brume::render::compare(gles_render(as_reported(c, frame_of(page, "set"))), browser);
        std::printf(
            "%-16s orbit to (%.3f, %.3f, %.3f): vs GLES there %6.1f dB, at the old eye %5.1f dB\n",
            c.name.c_str(), e.x, e.y, e.z, same.psnr, before.psnr);
        CHECK(same.psnr >= min_psnr_db);
        CHECK(before.psnr < min_psnr_db);
    }
}

/// The mean difference, in 8-bit levels over RGB, of the canvas `rgba` (width x height) from
/// `shot` sampled at the centres of the canvas pixels within `rect` (CSS pixels, the page's
/// canvas_rect).
double screenshot_levels(const picture& shot, const json& rect,
                         const std::vector<unsigned char>& rgba) {
    const double left = rect.at(0), top = rect.at(1), w = rect.at(2), h = rect.at(3);
    double sum = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const int sx = int(left + (x + 0.5) * w / width),
                      sy = int(top + (y + 0.5) * h / height);
            const unsigned char* s = shot.at(sx, sy);
            const unsigned char* c = &rgba[(std::size_t(y) * width + x) * 4];
            for (int k = 0; k < 3; ++k) sum += std::abs(int(s[k]) - int(c[k]));
        }
    return sum / (3.0 * width * height);
}

/// How many pixels of `p` are within 2 levels of the colour `rgb` (0xRRGGBB).
int count_colour(const picture& p, unsigned rgb) {
    int n = 0;
    for (std::size_t k = 0; k < p.rgb.size(); k += 3) {
        bool near = true;
        for (int c = 0; c < 3; ++c)
            near = near && std::abs(int(p.rgb[k + c]) - int((rgb >> (16 - 8 * c)) & 0xffu)) <= 2;
        n += near;
    }
    return n;
}

TEST_CASE("a screenshot of the page shows its canvas where the page drew it") {
    const browser_run& r = run_browser();
    for (const page_case& c : page_cases()) {
        CAPTURE(c.name);
        const json& page = page_result(c.name);
        REQUIRE(r.screenshots.count(c.name) == 1);
        const picture& shot = r.screenshots.at(c.name);
        const json& rect = page.at("canvas_rect");
        REQUIRE(rect.size() == 4);
        CAPTURE(rect.dump());
        // Scaled to fit its column, at least the image's size, inside the frame.
        CHECK(rect.at(2).get<double>() >= width);
        REQUIRE(rect.at(0).get<double>() >= 0);
        REQUIRE(rect.at(1).get<double>() >= 0);
        REQUIRE(rect.at(0).get<double>() + rect.at(2).get<double>() <= frame_w);
        REQUIRE(rect.at(1).get<double>() + rect.at(3).get<double>() <= frame_h);
        // The canvas shows the last step's frame (the orbit); the same canvas moved by half its
        // size (wrapping round), as a canvas drawn in the wrong place, must not match it there.
        const std::vector<unsigned char> canvas =
            base64_decode(frame_of(page, "orbit").at("canvas_rgba8").get<std::string>());
        REQUIRE(canvas.size() == std::size_t(width) * height * 4);
        std::vector<unsigned char> moved(canvas.size());
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                std::memcpy(&moved[(std::size_t(y) * width + x) * 4],
                            &canvas[(std::size_t((y + height / 2) % height) * width +
                                     (x + width / 2) % width) *
                                    4],
                            4);
        const double own = screenshot_levels(shot, rect, canvas);
        const double other = screenshot_levels(shot, rect, moved);
        std::printf(
            "%-16s screenshot %dx%d, canvas at (%.0f, %.0f) %.0fx%.0f: within %.2f levels "
            "(mean) of the read-back canvas, %.1f of it moved by half its size\n",
            c.name.c_str(), shot.w, shot.h, rect.at(0).get<double>(), rect.at(1).get<double>(),
            rect.at(2).get<double>(), rect.at(3).get<double>(), own, other);
        CHECK(own <= max_screenshot_levels);
        CHECK(other > max_screenshot_levels);
    }
}

TEST_CASE("a screenshot of every message page shows the message box") {
    const browser_run& r = run_browser();
    // The message pages' screenshots show the message box (its background, #2a1618).
    for (const char* name : {"broken_shader", "missing_extension", "no_webgl2", "file_url"}) {
        CAPTURE(name);
        REQUIRE(r.screenshots.count(name) == 1);
        const int box = count_colour(r.screenshots.at(name), 0x2a1618);
        std::printf("%-17s screenshot: %d pixels of the message box\n", name, box);
        CHECK(box > 2000);
    }
}

TEST_CASE("a page shows a message, never a blank canvas, when it cannot render") {
    const browser_run& r = run_browser();
    auto error_of = [](const json& page) { return page.value("error", std::string()); };
    const std::string broken = error_of(r.pages.at("broken_shader"));
    CHECK(broken.find("The scene shader (fragment) failed to compile") != std::string::npos);
    CHECK(broken.find("ERROR") != std::string::npos);  // the driver's log
    CHECK(broken.find("this") != std::string::npos);
    const std::string missing = error_of(r.pages.at("missing_extension"));
    CHECK(missing.find("The WebGL2 extension EXT_brume_not_an_extension is missing") !=
          std::string::npos);
    INFO("no WebGL: " << r.no_webgl2);
    CHECK(r.no_webgl2.find("WebGL2 is not available") != std::string::npos);
    INFO("file://: " << r.from_file);
    CHECK(r.from_file.find("python3 -m http.server") != std::string::npos);
    std::printf("messages: %s | %s | %s | %s\n", broken.substr(0, broken.find('\n')).c_str(),
                missing.substr(0, missing.find('\n')).c_str(), r.no_webgl2.substr(0, 60).c_str(),
                r.from_file.substr(0, 60).c_str());
}
