// report.cpp - error against run time for a scene's settings (report.hpp).
#include "brume/render/report.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include <brume/gpu/gles.hpp>
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>
#include <brume/io/file.hpp>
#include <brume/render/scene_renderer.hpp>

namespace brume::report {

namespace sc = brume::scenes;

const char* backend_name(backend b) {
    switch (b) {
        case backend::vulkan:
            return "vulkan";
        case backend::gles:
            return "gles";
        default:
            return "native";
    }
}

namespace {

std::string num(double v, int precision = 3) {
    if (std::isnan(v)) return "-";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    return buf;
}

std::string offset_name(const setting& k) { return k.jitter ? "jitter" : "fixed"; }

/// The integrator column: "brume (closed form)" for the shipped closed-form shader.
std::string method_name(const setting& k) {
    return std::string(sc::integrator_name(k.method)) + (k.closed_form ? " (closed form)" : "");
}

sc::form form_of(const setting& k) { return k.closed_form ? sc::form::closed : sc::form::marched; }

}  // namespace

sc::scene apply(const sc::scene& base, const setting& k) {
    sc::scene s = base;
    s.tweakable.clear();  // every value a literal: the shader a user ships for this setting
    s.march.integrator = k.method;
    s.march.steps = k.steps;
    s.march.exit_transmittance = k.exit_transmittance;
    if (k.jitter) {
        s.march.offset = sc::jittered{};
    } else {
        const double* fixed = std::get_if<double>(&base.march.offset);
        s.march.offset = fixed ? *fixed : 0.5;
    }
    if (s.light.sun_light) s.light.sun_light->shadow_steps = k.shadow_steps;
    if (auto* e = std::get_if<sc::blackbody>(&s.emission); e && k.lut_size > 0)
        e->lut_size = k.lut_size;
    return s;
}

bool has_closed_form(const sc::scene& s) {
    return std::holds_alternative<sc::homogeneous_box>(s.medium) ||
           std::holds_alternative<sc::height_fog>(s.medium);
}

std::string label(const setting& k) {
    std::string s = std::string(sc::integrator_name(k.method)) +
                    (k.closed_form ? " closed form" : "") + " N=" + std::to_string(k.steps);
    if (k.method != sc::integrator::recipe) s += " S=" + std::to_string(k.shadow_steps);
    s += " " + offset_name(k) + " exit=" + num(k.exit_transmittance);
    if (k.lut_size > 0) s += " lut=" + std::to_string(k.lut_size);
    return s;
}

std::vector<std::string> setting_keys(const setting& k) {
    std::vector<std::string> keys = {"march.integrator", "march.steps", "march.exit_transmittance",
                                     "march.offset"};
    if (k.method != sc::integrator::brume) keys.push_back("march.density_cutoff");
    if (k.method == sc::integrator::recipe) keys.push_back("march.shadow_distance");
    if (k.method != sc::integrator::recipe) keys.push_back("light.sun.shadow_steps");
    if (k.lut_size > 0) keys.push_back("emission.lut_size");
    return keys;
}

// ---- Sweep ----------------------------------------------------------------------------------

std::vector<int> parse_int_range(const std::string& text, const std::string& what, int min,
                                 int max) {
    auto to_int = [&](const std::string& t) {
        std::size_t used = 0;
        long v = 0;
        try {
            v = std::stol(t, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != t.size())
            throw report_error(what + ": '" + t +
                               "' is not an integer (expected LO..HI, powers of "
                               "two from LO to HI, or a comma list such as 8,16,64)");
        if (v < min || v > max)
            throw report_error(what + ": " + t + " is outside [" + std::to_string(min) + ", " +
                               std::to_string(max) + "]");
        return int(v);
    };
    std::vector<int> out;
    const std::size_t dots = text.find("..");
    if (text.empty()) throw report_error(what + ": the range is empty (expected LO..HI or a list)");
    if (dots != std::string::npos) {
        const int lo = to_int(text.substr(0, dots)), hi = to_int(text.substr(dots + 2));
        if (lo > hi)
            throw report_error(what + ": the range " + text +
                               " is inverted (LO must not exceed HI)");
        for (long v = lo; v <= hi; v *= 2) out.push_back(int(v));
        return out;
    }
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');) {
        if (part.empty()) throw report_error(what + ": an empty entry in '" + text + "'");
        out.push_back(to_int(part));
    }
    if (out.empty()) throw report_error(what + ": the list is empty");
    std::vector<int> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
        throw report_error(what + ": '" + text + "' names a value twice");
    return out;
}

std::vector<setting> settings_of(const sweep& w, const sc::scene& base) {
    if (w.integrators.empty()) throw report_error("--integrators: no integrator to sweep");
    if (w.steps.empty()) throw report_error("--steps: no step count to sweep");
    if (w.shadow_steps.empty()) throw report_error("--shadow-steps: no shadow step count to sweep");
    if (w.jitter.empty()) throw report_error("--offsets: no offset to sweep");
    const bool sun = base.light.sun_light.has_value();
    const sc::blackbody* fire = std::get_if<sc::blackbody>(&base.emission);
    const int lut = fire ? fire->lut_size : 0;
    std::vector<setting> out;
    auto add = [&](const setting& k) {
        if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    };
    for (sc::integrator m : w.integrators)
        for (bool j : w.jitter)
            for (int n : w.steps) {
                // The one-sample recipe has no shadow steps; neither has a scene without a sun.
                const bool shadowless = m == sc::integrator::recipe || !sun;
                for (int ss : w.shadow_steps) {
                    add({m, n, shadowless ? 1 : ss, j, base.march.exit_transmittance, lut});
                    if (shadowless) break;
                }
            }
    // One at a time, at the scene's own steps and shadow steps, fixed offset, every integrator.
    const int n0 = base.march.steps;
    const int s0 = sun ? base.light.sun_light->shadow_steps : 1;
    for (sc::integrator m : w.integrators) {
        const int ss = m == sc::integrator::recipe || !sun ? 1 : s0;
        for (double e : w.exit_transmittance) {
            if (!(e >= 0.0 && e <= 1.0))
                throw report_error("--exit: " + num(e) + " is outside [0, 1]");
            add({m, n0, ss, false, e, lut});
        }
        if (fire)
            for (int l : w.lut_sizes) {
                if (l < sc::min_lut_size || l > sc::max_lut_size)
                    throw report_error("--lut: " + std::to_string(l) + " is outside [" +
                                       std::to_string(sc::min_lut_size) + ", " +
                                       std::to_string(sc::max_lut_size) + "]");
                add({m, n0, ss, false, base.march.exit_transmittance, l});
            }
    }
    // The shipped shader: brume with the scene's closed forms, at the scene's own values.
    if (has_closed_form(base) && std::find(w.integrators.begin(), w.integrators.end(),
                                           sc::integrator::brume) != w.integrators.end()) {
        setting k{sc::integrator::brume,
                  n0,
                  s0,
                  std::holds_alternative<sc::jittered>(base.march.offset),
                  base.march.exit_transmittance,
                  lut};
        k.closed_form = true;
        add(k);
    }
    return out;
}

// ---- Errors ---------------------------------------------------------------------------------

errors compare(const render::image& got, const render::image& ref, const glm::dvec3& background) {
    if (got.width != ref.width || got.height != ref.height)
        throw report_error("image sizes differ: " + std::to_string(got.width) + "x" +
                           std::to_string(got.height) + " against a reference of " +
                           std::to_string(ref.width) + "x" + std::to_string(ref.height));
    double sq = 0.0, sum = 0.0, peak = 0.0, max_abs = 0.0, sq_t = 0.0;
    const std::size_t n = ref.rgba.size() / 4;
    for (std::size_t p = 0; p < n; ++p) {
        const double t_ref = ref.rgba[p * 4 + 3], t_got = got.rgba[p * 4 + 3];
        for (int c = 0; c < 3; ++c) {
            // The medium's light: the composited colour less the background it lets through.
            const double r = ref.rgba[p * 4 + std::size_t(c)] - t_ref * background[c],
                         g = got.rgba[p * 4 + std::size_t(c)] - t_got * background[c];
            const double d = std::isfinite(g) ? g - r : INFINITY;
            sq += d * d;
            sum += r;
            peak = std::max(peak, r);
            max_abs = std::max(max_abs, std::abs(d));
        }
        const double dt = double(got.rgba[p * 4 + 3]) - double(ref.rgba[p * 4 + 3]);
        sq_t += std::isfinite(dt) ? dt * dt : INFINITY;
    }
    errors e;
    const double rmse = n ? std::sqrt(sq / double(3 * n)) : 0.0;
    const double mean = n ? sum / double(3 * n) : 0.0;
    e.relative_rmse = mean > 0.0 ? rmse / mean : (rmse > 0.0 ? INFINITY : 0.0);
    e.max_abs = max_abs;
    e.transmittance_rmse = n ? std::sqrt(sq_t / double(n)) : 0.0;
    e.psnr_db = rmse > 0.0 ? 20.0 * std::log10(peak / rmse) : INFINITY;
    return e;
}

// ---- Reference ------------------------------------------------------------------------------

namespace {

/// Every number bind_values reads, as "path=value;" text: the content of the scene's numbers.
struct recording_source {
    std::string* out;
    double real(const char* path, double x) const {
        *out += std::string(path) + "=" + sc::format_number(x) + ";";
        return x;
    }
    int integer(const char* path, int x) const {
        *out += std::string(path) + "=" + std::to_string(x) + ";";
        return x;
    }
    glm::dvec3 vector(const char* path, const sc::vec3& x) const {
        *out += std::string(path) + "=" + sc::format_vector(x) + ";";
        return x;
    }
    double tan_half_angle(const char* path, double degrees) const { return real(path, degrees); }
};

/// The scene as its reference renders it: brume's march over the whole box, midpoint, no early
/// exit, the largest emission table.
sc::scene reference_scene(const sc::scene& s, int steps, int shadow_steps) {
    sc::scene r = s;
    r.tweakable.clear();
    r.march.integrator = sc::integrator::brume;
    // A grid over its whole box: the reference does not rely on the content interval that the
    // measured settings use, so a cut of real content would show as error.
    r.march.span = sc::march_span::box;
    r.march.steps = steps;
    r.march.offset = 0.5;
    r.march.exit_transmittance = 0.0;
    if (r.light.sun_light) r.light.sun_light->shadow_steps = shadow_steps;
    if (auto* e = std::get_if<sc::blackbody>(&r.emission)) e->lut_size = sc::max_lut_size;
    return r;
}

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
    return h;
}

constexpr const char* cache_magic = "brume-report-reference 2\n";

void save_cache(const std::filesystem::path& file, const reference& r) {
    std::ostringstream h;
    h << cache_magic << r.cache_key << "\n"
      << r.img.width << " " << r.img.height << " " << r.steps << " " << r.shadow_steps << " "
      << sc::format_number(r.last_change) << " " << sc::format_number(r.order) << " "
      << sc::format_number(r.richardson) << " " << (r.converged ? 1 : 0) << "\n"
      << r.kind << "\n";
    std::string bytes = h.str();
    bytes.append(reinterpret_cast<const char*>(r.img.rgba.data()),
                 r.img.rgba.size() * sizeof(float));
    std::filesystem::create_directories(file.parent_path());
    io::write_file(file, bytes);
}

std::optional<reference> load_cache(const std::filesystem::path& file, const std::string& key) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::string magic, k, kind;
    std::getline(in, magic);
    std::getline(in, k);
    if (magic + "\n" != cache_magic || k != key) return std::nullopt;
    reference r;
    std::string line;
    std::getline(in, line);
    std::istringstream fields(line);
    int converged = 0;
    std::string last, order, rich;
    fields >> r.img.width >> r.img.height >> r.steps >> r.shadow_steps >> last >> order >> rich >>
        converged;
    if (!fields || r.img.width <= 0 || r.img.height <= 0) return std::nullopt;
    r.last_change = std::strtod(last.c_str(), nullptr);
    r.order = std::strtod(order.c_str(), nullptr);
    r.richardson = std::strtod(rich.c_str(), nullptr);
    r.converged = converged != 0;
    std::getline(in, r.kind);
    r.img.rgba.resize(std::size_t(r.img.width) * std::size_t(r.img.height) * 4);
    in.read(reinterpret_cast<char*>(r.img.rgba.data()),
            std::streamsize(r.img.rgba.size() * sizeof(float)));
    if (!in || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
    r.cached = true;
    r.cache_key = key;
    return r;
}

}  // namespace

std::string reference_key(const sc::scene& s, const reference_options& o) {
    const sc::scene r = reference_scene(s, 0, 0);
    std::string text = "reference v2;";
    sc::bind_values<double>(r, recording_source{&text});
    text += "medium=" + std::to_string(r.medium.index()) +
            ";phase=" + std::to_string(r.phase.index()) +
            ";sun=" + std::to_string(r.light.sun_light.has_value()) +
            ";ambient=" + std::to_string(r.light.ambient.has_value()) +
            ";emission=" + std::to_string(r.emission.index()) +
            ";image=" + std::to_string(r.image.width) + "x" + std::to_string(r.image.height) + ";";
    if (const auto* n = std::get_if<sc::noise_cloud>(&r.medium))
        text += "octaves=" + std::to_string(n->octaves) + ";";
    if (const auto* b = std::get_if<sc::blackbody>(&r.emission))
        text += "kelvin=" + sc::format_number(b->kelvin_lo) + "," +
                sc::format_number(b->kelvin_hi) + ";";
    text += "tolerance=" + sc::format_number(o.tolerance) +
            ";start=" + std::to_string(o.start_steps) + "," + std::to_string(o.start_shadow_steps) +
            ";max=" + std::to_string(o.max_steps) + ";";
    std::uint64_t h = fnv1a(14695981039346656037ull, text.data(), text.size());
    if (const auto* g = std::get_if<sc::density_grid>(&r.medium)) {
        h = fnv1a(h, g->dimensions.data(), sizeof g->dimensions);
        h = fnv1a(h, g->densities.data(), g->densities.size() * sizeof(float));
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

reference make_reference(const sc::scene& s, const reference_options& o) {
    const std::string key = reference_key(s, o);
    std::filesystem::path file;
    if (!o.cache_dir.empty()) {
        file = std::filesystem::path(o.cache_dir) / ("reference-" + key + ".bin");
        if (std::optional<reference> hit = load_cache(file, key)) {
            if (o.log) o.log("reference: cached " + file.string());
            return *hit;
        }
    }
    reference r;
    r.cache_key = key;
    if (std::holds_alternative<sc::homogeneous_box>(s.medium)) {
        // The whole pixel in closed form, in double: no march to converge.
        r.img = *render::render_scene_exact(reference_scene(s, 1, 1), o.threads);
        r.kind = "closed form (homogeneous box, double)";
    } else {
        const bool fog = std::holds_alternative<sc::height_fog>(s.medium);
        r.kind =
            fog ? "brume march in double, converged; transmittance and sun shadow in closed form"
                : "brume march in double, converged";
        int n = o.start_steps, ss = o.start_shadow_steps;
        render::image prev = render::render_scene_double(reference_scene(s, n, ss), o.threads);
        double prev_change = 0.0;
        for (;;) {
            if (n * 2 > o.max_steps) {
                r.converged = false;
                break;
            }
            n *= 2;
            ss = std::min(ss * 2, sc::max_shadow_steps);
            if (o.log)
                o.log("reference: " + std::to_string(n) + " steps, " + std::to_string(ss) +
                      " shadow steps");
            render::image next = render::render_scene_double(reference_scene(s, n, ss), o.threads);
            const double change = report::compare(prev, next, s.background).relative_rmse;
            if (prev_change > 0.0 && change > 0.0) r.order = std::log2(prev_change / change);
            r.last_change = change;
            prev = std::move(next);
            prev_change = change;
            if (change <= o.tolerance) break;
        }
        r.img = std::move(prev);
        r.steps = n;
        r.shadow_steps = ss;
        // Richardson: the remaining error of the last render is change/(2^p − 1) for order p
        // (p = 2, the midpoint rule's, until two changes give an observed one; kept in [0.5, 4]).
        const double p = std::clamp(r.order > 0.0 ? r.order : 2.0, 0.5, 4.0);
        r.richardson = r.last_change / (std::pow(2.0, p) - 1.0);
    }
    if (!file.empty()) save_cache(file, r);
    return r;
}

// ---- Sweep run ------------------------------------------------------------------------------

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? not_measured : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string scene_name_of(const sc::scene& s) {
    return std::visit(
        [](const auto& m) -> std::string {
            using M = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<M, sc::homogeneous_box>)
                return "homogeneous box";
            else if constexpr (std::is_same_v<M, sc::height_fog>)
                return "height fog";
            else if constexpr (std::is_same_v<M, sc::density_grid>)
                return "grid";
            else
                return "noise";
        },
        s.medium);
}

}  // namespace

result run(const sc::scene& s, const std::vector<setting>& settings, const options& o) {
    if (settings.empty()) throw report_error("the sweep has no settings");
    if (o.backends.empty()) throw report_error("no backend to time");
    result r;
    r.scene_name = scene_name_of(s);
    r.width = s.image.width;
    r.height = s.image.height;
    r.ranked = o.backends.front();
    {
        const estimator estimate(s, o.threads);
        for (const setting& k : settings) {
            row w;
            w.s = k;
            w.estimate = estimate(k);
            r.rows.push_back(w);
        }
    }
    if (o.estimate_only) {
        r.timing_method = "none (--estimate-only)";
        return r;
    }

    r.ref = make_reference(s, o.ref);

    gpu::session_options so;
    so.vulkan =
        std::find(o.backends.begin(), o.backends.end(), backend::vulkan) != o.backends.end();
    so.gles = std::find(o.backends.begin(), o.backends.end(), backend::gles) != o.backends.end();
    so.device_clocks = o.gpu_queries;
    gpu::session gpus(so);
    gpu::vulkan_context* vk = gpus.vulkan();
    gpu::gles_context* gl = gpus.gles();
    std::string method;
    for (backend b : o.backends) {
        std::string m;
        if (b == backend::native) {
            m = "native: wall time of a render on " +
                std::to_string(o.threads ? o.threads
                                         : std::max(1u, std::thread::hardware_concurrency())) +
                " threads";
        } else {
            const gpu::gpu_path p =
                b == backend::vulkan ? gpu::gpu_path::vulkan : gpu::gpu_path::gles;
            if (const gpu::error* e = gpus.failure(p)) {
                // A GPU path the machine lacks is skipped when several were asked for.
                if (o.backends.size() == 1)
                    throw report_error(std::string(backend_name(b)) + ": " + e->what());
                r.skipped.push_back(std::string(backend_name(b)) + ": " + e->what());
                continue;
            }
            m = std::string(backend_name(b)) + " (" + gpus.device_name(p) +
                "): " + gpus.timing_method(p);
        }
        method += (method.empty() ? "" : "; ") + m;
        r.backends.push_back(b);
    }
    if (r.backends.empty()) throw report_error("no backend could run: " + r.skipped.front());
    if (std::find(r.backends.begin(), r.backends.end(), r.ranked) == r.backends.end())
        r.ranked = r.backends.front();
    r.errors_from = r.ranked;
    r.timing_method = method + "; median of " + std::to_string(o.repeats) + " after one warm-up";

    const int repeats = std::max(o.repeats, 1);
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
        row& w = r.rows[i];
        const sc::scene run_scene = apply(s, w.s);
        if (o.progress)
            o.progress("[" + std::to_string(i + 1) + "/" + std::to_string(r.rows.size()) + "] " +
                       label(w.s));
        for (backend b : r.backends) {
            // Each backend's errors from its own image, the warm-up's.
            auto measure = [&](render::image& img) {
                if (o.on_image) o.on_image(b, img);
                w.per[int(b)] = report::compare(img, r.ref.img, s.background);
            };
            std::vector<double> times;
            std::set<std::string> methods;
            if (b == backend::native) {
                render::image img =
                    render::render_scene_native(run_scene, o.threads, {}, form_of(w.s));
                measure(img);
                for (int k = 0; k < repeats; ++k) {
                    const auto t0 = std::chrono::steady_clock::now();
                    render::render_scene_native(run_scene, o.threads, {}, form_of(w.s));
                    times.push_back(seconds_since(t0));
                }
                methods.insert("wall");
            } else {
                const render::scene_program p = render::scene_shaders(run_scene, form_of(w.s));
                for (int k = 0; k <= repeats; ++k) {
                    double t = 0.0;
                    const char* how = "";
                    render::image img = b == backend::vulkan
                                            ? render::run_scene_vulkan(*vk, p, run_scene, &t, &how)
                                            : render::run_scene_gles(*gl, p, run_scene, &t, &how);
                    if (k == 0) {
                        measure(img);
                        continue;
                    }
                    times.push_back(t);
                    methods.insert(how);
                }
            }
            w.ms[int(b)] = median(times) * 1e3;
            for (const std::string& m : methods)
                w.timing[int(b)] += (w.timing[int(b)].empty() ? "" : "+") + m;
        }
        w.e = w.per[int(r.ranked)];
    }
    for (backend b : r.backends) {
        std::set<std::string> seen;
        for (const row& w : r.rows) seen.insert(w.timing[int(b)]);
        for (const std::string& m : seen)
            r.timing[int(b)] += (r.timing[int(b)].empty() ? "" : "+") + m;
    }

    // How well the estimate predicted: the factor between estimate and measurement.
    std::vector<double> factors;
    for (const row& w : r.rows)
        if (std::isfinite(w.estimate) && w.estimate > 0.0 && w.e.relative_rmse > 0.0 &&
            std::isfinite(w.e.relative_rmse))
            factors.push_back(
                std::max(w.estimate / w.e.relative_rmse, w.e.relative_rmse / w.estimate));
    if (!factors.empty()) {
        r.estimate_factor_median = median(factors);
        r.estimate_factor_max = *std::max_element(factors.begin(), factors.end());
    }
    mark_pareto(r);
    return r;
}

// ---- Pareto front and selection -------------------------------------------------------------

void mark_pareto(result& r) {
    const int b = int(r.ranked);
    for (row& w : r.rows) {
        w.pareto = std::isfinite(w.ms[b]);
        if (!w.pareto) continue;
        for (const row& o : r.rows) {
            if (&o == &w || !std::isfinite(o.ms[b])) continue;
            const bool no_worse = o.ms[b] <= w.ms[b] && o.e.relative_rmse <= w.e.relative_rmse;
            const bool better = o.ms[b] < w.ms[b] || o.e.relative_rmse < w.e.relative_rmse;
            if (no_worse && better) {
                w.pareto = false;
                break;
            }
        }
    }
}

const row& within_budget(const result& r, double budget_ms) {
    const int b = int(r.ranked);
    const row* best = nullptr;
    const row* fastest = nullptr;
    for (const row& w : r.rows) {
        if (!std::isfinite(w.ms[b])) continue;
        if (!fastest || w.ms[b] < fastest->ms[b]) fastest = &w;
        if (w.ms[b] <= budget_ms && (!best || w.e.relative_rmse < best->e.relative_rmse)) best = &w;
    }
    if (!fastest) throw report_error("--budget-ms needs timings, and none were measured");
    if (!best)
        throw report_error("no setting runs within " + num(budget_ms) + " ms on " +
                           backend_name(r.ranked) + "; the fastest is " + label(fastest->s) +
                           " at " + num(fastest->ms[b]) + " ms");
    return *best;
}

const row& reaching(const result& r, double target) {
    const int b = int(r.ranked);
    const row* best = nullptr;
    const row* closest = nullptr;
    for (const row& w : r.rows) {
        if (!std::isfinite(w.ms[b])) continue;
        if (!closest || w.e.relative_rmse < closest->e.relative_rmse) closest = &w;
        if (w.e.relative_rmse <= target && (!best || w.ms[b] < best->ms[b])) best = &w;
    }
    if (!closest) throw report_error("--target-error needs measurements, and none were made");
    if (!best)
        throw report_error("no setting reaches a relative RMSE of " + num(target) +
                           "; the closest is " + label(closest->s) + " with " +
                           num(closest->e.relative_rmse) + " at " + num(closest->ms[b]) +
                           " ms on " + backend_name(r.ranked));
    return *best;
}

const row* best_within(const result& r, sc::integrator m, double t) {
    const int b = int(r.ranked);
    const row* best = nullptr;
    for (const row& w : r.rows)
        if (w.s.method == m && std::isfinite(w.ms[b]) && w.ms[b] <= t &&
            (!best || w.e.relative_rmse < best->e.relative_rmse))
            best = &w;
    return best;
}

const row* fastest_reaching(const result& r, sc::integrator m, double e) {
    const int b = int(r.ranked);
    const row* best = nullptr;
    for (const row& w : r.rows)
        if (w.s.method == m && std::isfinite(w.ms[b]) && w.e.relative_rmse <= e &&
            (!best || w.ms[b] < best->ms[b]))
            best = &w;
    return best;
}

head_to_head compare_integrators(const result& r) {
    head_to_head h;
    h.scene = r.scene_name;
    const int b = int(r.ranked);
    const sc::integrator all[3] = {sc::integrator::recipe, sc::integrator::recipe_marched_shadow,
                                   sc::integrator::brume};
    // The recipe at 64 fixed steps (or the nearest step count swept), the scene's exit.
    const row* base = nullptr;
    for (const row& w : r.rows)
        if (w.s.method == sc::integrator::recipe && !w.s.jitter && std::isfinite(w.ms[b]) &&
            (!base || std::abs(std::log2(double(w.s.steps) / 64.0)) <
                          std::abs(std::log2(double(base->s.steps) / 64.0))))
            base = &w;
    for (int k = 0; k < 3; ++k)
        if (const row* f = fastest_reaching(r, all[k], 0.01)) {
            h.to_1pc[k] = f->ms[b];
            if (k == 2) h.brume_closed_form_to_1pc = f->s.closed_form;
        }
    if (!base) return h;
    h.t64 = base->ms[b];
    for (int k = 0; k < 3; ++k)
        if (const row* w = best_within(r, all[k], h.t64)) {
            h.rel[k] = w->e.relative_rmse;
            h.t_rmse[k] = w->e.transmittance_rmse;
            if (k == 2) h.brume_closed_form_at_t64 = w->s.closed_form;
        }
    for (const row& w : r.rows) {
        const double t = w.ms[b];
        if (!std::isfinite(t) || t < h.t64) continue;
        const row* rec = best_within(r, sc::integrator::recipe, t);
        const row* br = best_within(r, sc::integrator::brume, t);
        if (!rec || !br || !(br->e.relative_rmse > 0.0)) continue;
        const double ratio = rec->e.relative_rmse / br->e.relative_rmse;
        if (!std::isfinite(h.worst_ratio) || ratio < h.worst_ratio) {
            h.worst_ratio = ratio;
            h.worst_ratio_at = t;
        }
    }
    return h;
}

std::string markdown_summary(const std::vector<result>& results) {
    std::ostringstream o;
    auto pc = [](double v) { return std::isnan(v) ? std::string("-") : num(v * 100.0, 3) + " %"; };
    auto ms = [](double v) {
        return std::isnan(v) ? std::string("not reached") : num(v, 3) + " ms";
    };
    if (!results.empty())
        o << "Relative RMSE of the best setting of each integrator within t64, the time of the "
             "recipe at 64 fixed steps; the recipe's error over brume's at the worst budget from "
             "t64 up; the time each needs for 1 % relative RMSE. brume's settings include the "
             "shader it ships for the scene: \"(closed form)\" where that is brume's best. Times: "
          << results.front().timing_method << ".\n\n";
    o << "| scene | t64 | recipe | recipe, marched shadow | brume | recipe / brume, worst budget ≥ "
         "t64 "
         "| 1 %: recipe | 1 %: recipe, marched shadow | 1 %: brume | T RMSE at t64: recipe, "
         "marched shadow / brume |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const result& r : results) {
        const head_to_head h = compare_integrators(r);
        const char* closed = " (closed form)";
        o << "| " << h.scene << " | " << ms(h.t64) << " | " << pc(h.rel[0]) << " | " << pc(h.rel[1])
          << " | " << pc(h.rel[2]) << (h.brume_closed_form_at_t64 ? closed : "") << " | "
          << (std::isnan(h.worst_ratio)
                  ? std::string("-")
                  : num(h.worst_ratio, 3) + "× (at " + num(h.worst_ratio_at, 3) + " ms)")
          << " | " << ms(h.to_1pc[0]) << " | " << ms(h.to_1pc[1]) << " | " << ms(h.to_1pc[2])
          << (h.brume_closed_form_to_1pc ? closed : "") << " | " << num(h.t_rmse[1], 3) << " / "
          << num(h.t_rmse[2], 3) << " |\n";
    }
    return o.str();
}

// ---- Output ---------------------------------------------------------------------------------

std::string table(const result& r) {
    std::ostringstream o;
    o << "scene: " << r.scene_name << ", " << r.width << "x" << r.height << "\n";
    if (r.ref.img.width > 0) {
        o << "reference: " << r.ref.kind;
        if (r.ref.steps > 0)
            o << " at " << r.ref.steps << " steps, " << r.ref.shadow_steps
              << " shadow steps (last doubling changed it by " << num(r.ref.last_change)
              << " relative RMSE, observed order "
              << (r.ref.order > 0.0 ? num(r.ref.order) : std::string("- (not observed; 2 assumed)"))
              << ", Richardson estimate of its own error " << num(r.ref.richardson) << ")"
              << (r.ref.converged ? "" : " NOT CONVERGED to the tolerance");
        o << (r.ref.cached ? " [cached]" : "") << "\n";
    }
    o << "timing: " << r.timing_method << "\n";
    for (const std::string& s : r.skipped) o << "skipped: " << s << "\n";
    o << "errors: of each backend's own render, over every pixel and channel of the medium's "
         "radiance (the image less T x background); "
         "rel = RMSE / mean reference; est = a-priori estimate of rel; ms = median per frame, "
         "timed by `timing`; "
         "* = Pareto front on "
      << backend_name(r.ranked) << "\n";
    char line[512];
    std::snprintf(line, sizeof line,
                  "%-22s %5s %4s %-6s %6s %5s %-7s %10s %10s %10s %10s %7s %10s %-11s",
                  "integrator", "steps", "shad", "offset", "exit", "lut", "backend", "rel", "est",
                  "max_abs", "T_rmse", "psnr_dB", "ms", "timing");
    o << line << "\n";
    // One line per setting and backend (--estimate-only: per setting, nothing measured).
    const bool measured = !r.backends.empty();
    const std::vector<backend> none{backend::native};
    const double nan = not_measured;
    for (const row& w : r.rows)
        for (backend b : measured ? r.backends : none) {
            const errors& e = w.per[int(b)];
            std::snprintf(line, sizeof line,
                          "%-22s %5d %4d %-6s %6s %5s %-7s %10s %10s %10s %10s %7s %10s %-11s",
                          method_name(w.s).c_str(), w.s.steps, w.s.shadow_steps,
                          offset_name(w.s).c_str(), num(w.s.exit_transmittance).c_str(),
                          w.s.lut_size ? std::to_string(w.s.lut_size).c_str() : "-",
                          measured ? backend_name(b) : "-",
                          num(measured ? e.relative_rmse : nan).c_str(), num(w.estimate, 2).c_str(),
                          num(measured ? e.max_abs : nan).c_str(),
                          num(measured ? e.transmittance_rmse : nan).c_str(),
                          num(measured ? e.psnr_db : nan, 4).c_str(), num(w.ms[int(b)]).c_str(),
                          w.timing[int(b)].c_str());
            o << line << (w.pareto && b == r.ranked ? " *" : "") << "\n";
        }
    if (std::isfinite(r.estimate_factor_median))
        o << "estimate against measurement: within a factor " << num(r.estimate_factor_median, 2)
          << " (median), " << num(r.estimate_factor_max, 2) << " (worst) over " << r.rows.size()
          << " settings\n";
    return o.str();
}

std::string csv(const result& r) {
    std::ostringstream o;
    o << "integrator,steps,shadow_steps,offset,exit_transmittance,lut_size,backend,relative_rmse,"
         "estimate,"
         "max_abs,transmittance_rmse,psnr_db,ms,timing,pareto\n";
    auto field = [](double v) { return std::isnan(v) ? std::string() : sc::format_number(v); };
    // One line per setting and backend (--estimate-only: per setting, no backend).
    const std::vector<backend> none{backend::native};
    const bool measured = !r.backends.empty();
    for (const row& w : r.rows)
        for (backend b : measured ? r.backends : none) {
            const errors& e = w.per[int(b)];
            o << method_name(w.s) << "," << w.s.steps << "," << w.s.shadow_steps << ","
              << offset_name(w.s) << "," << sc::format_number(w.s.exit_transmittance) << ","
              << w.s.lut_size << "," << (measured ? backend_name(b) : "") << ","
              << (measured ? field(e.relative_rmse) : "") << "," << field(w.estimate) << ","
              << (measured ? field(e.max_abs) : "") << ","
              << (measured ? field(e.transmittance_rmse) : "") << ","
              << (measured ? field(e.psnr_db) : "") << "," << field(w.ms[int(b)]) << ","
              << w.timing[int(b)] << "," << (w.pareto && b == r.ranked ? 1 : 0) << "\n";
        }
    return o.str();
}

}  // namespace brume::report
