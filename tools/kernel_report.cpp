// kernel_report.cpp - `brume report --kernels` (kernel_report.hpp; docs/report.md).
#include "kernel_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <brume/codegen/generate.hpp>
#include <brume/codegen/library.hpp>
#include <brume/conformance/check.hpp>
#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>
#include <brume/io/file.hpp>

#include "cli.hpp"
#include "kernel_report_measure.hpp"

namespace brume::tools {

namespace {

namespace nm = brume_numerics;
namespace kc = kernel_cost;
namespace bc = brume::conformance;
using record = nm::record;
using ld = long double;

struct settings {
    kc::cost_settings native;
    std::size_t gpu_batch = 4096;  ///< invocations (divided by the kernel's cost)
    /// Extra calls per invocation (divided by the cost): a 1-ns kernel then adds ~33 µs to a
    /// dispatch, well above the spread of timestamped dispatches on lavapipe (a few µs).
    int gpu_calls = 8;
    int gpu_repeats = 7;
};

settings settings_for(bool quick) {
    settings s;
    if (quick) {
        s.native = {2e-4, 3};
        // The GPU runs are cheap (the compile dominates); fewer invocations would leave
        // lavapipe's dispatch jitter, tens of µs, at hundreds of ns per call.
        s.gpu_repeats = 5;
    }
    return s;
}

// ---- the GPU cost ---------------------------------------------------------------------------

/// The open contexts of the report's gpu::session (nullptr: not asked for, or unavailable).
struct gpu_contexts {
    gpu::vulkan_context* vk = nullptr;
    gpu::gles_context* gl = nullptr;
};

/// One run of `module` over the batch on `backend` ("vulkan" or "gles"): the device's own
/// time of the dispatch or draw where its queries give one (Vulkan timestamps, GLES timer
/// query), else the wall time around the finished submission (Vulkan vkQueueSubmit to its
/// fence, GLES the draw call to glFinish); neither includes the upload or the read-back.
struct gpu_sample {
    double seconds = 0;
    const char* method = "wall";
};
gpu_sample gpu_run(gpu_contexts& g, const std::string& backend, const bc::adapter& a,
                   const codegen::KernelModule& module, const bc::batch& b) {
    bc::prepared_kernel k;
    k.source = &a;
    k.module = module;
    k.inputs = b;
    k.n_out = module.compute.interface.output_floats;
    if (backend == "vulkan") {
        gpu::compute_stats st;
        bc::run_vulkan(*g.vk, k, nullptr, "", &st);
        const bool timed = st.dispatch_verdict == gpu::device_time_verdict::plausible;
        return {timed ? st.dispatch_s : st.execute_s,
                gpu::timing_method(st.dispatch_verdict, gpu::device_clock::vulkan_timestamp)};
    }
    gpu::fragment_stats st;
    bc::run_gles(*g.gl, k, nullptr, &st);
    const bool timed = st.gpu_verdict == gpu::device_time_verdict::plausible;
    return {timed ? st.gpu_s : st.finish_s,
            gpu::timing_method(st.gpu_verdict, gpu::device_clock::gles_timer_query)};
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

double median_abs_deviation(const std::vector<double>& v) {
    const double m = median(v);
    std::vector<double> d;
    for (double x : v) d.push_back(std::fabs(x - m));
    return median(d);
}

struct gpu_cost {
    double ns = not_measured, noise_ns = not_measured;
    std::set<std::string> methods;
};

/// ns per call on a GPU path: the kernel's cost module with 1 call and with 1 + C calls per
/// invocation (C = gpu_calls / cost, at least 1), each run once to warm up, then alternately;
/// (min(t_{1+C}) − min(t_1)) / (C · invocations). The 1-call module is the baseline:
/// it holds everything but the C calls (reading inputs, writing outputs, the dispatch and the
/// submission's fixed cost, which cancel in the difference). The noise is the two sets' median
/// absolute deviations summed, over C · invocations, at least the resolution of the difference
/// (two timestamp ticks) where the times are timestamps.
gpu_cost gpu_ns_per_call(gpu_contexts& g, const std::string& backend, const bc::adapter& a,
                         const bc::batch& b, const settings& s) {
    const int extra = std::max(1, int(std::lround(s.gpu_calls / std::max(a.cost, 1.0))));
    const codegen::KernelModule one = codegen::build_cost_module(a.kernel, 1);
    const codegen::KernelModule more = codegen::build_cost_module(a.kernel, 1 + extra);
    gpu_run(g, backend, a, one, b);
    gpu_run(g, backend, a, more, b);
    gpu_cost c;
    std::vector<double> t1, tn;
    for (int r = 0; r < s.gpu_repeats; ++r) {
        for (auto [m, t] : {std::pair{&one, &t1}, std::pair{&more, &tn}}) {
            const gpu_sample x = gpu_run(g, backend, a, *m, b);
            t->push_back(x.seconds);
            c.methods.insert(x.method);
        }
    }
    const double calls = double(extra) * double(b.records);
    double resolution = 0;
    if (backend == "vulkan" && c.methods == std::set<std::string>{"timestamp"})
        resolution = 2e-9 * g.vk->device().timestamp_period_ns;
    // The fastest of each: other work on the machine (lavapipe's threads share its cores) only
    // ever adds time, and a median of few repeats can still carry it.
    const double fastest_n = *std::min_element(tn.begin(), tn.end());
    const double fastest_1 = *std::min_element(t1.begin(), t1.end());
    c.ns = std::max(0.0, (fastest_n - fastest_1) / calls * 1e9);
    c.noise_ns =
        std::max(median_abs_deviation(t1) + median_abs_deviation(tn), resolution) / calls * 1e9;
    return c;
}

// ---- inputs ---------------------------------------------------------------------------------

/// The float offset of parameter `name` in a record of description d (leaf order).
std::size_t offset_of(const kernel::description& d, const std::string& name) {
    std::size_t at = 0;
    for (const kernel::param& p : kernel::leaf_params(d)) {
        if (p.name == name) return at;
        at += std::size_t(p.width());
    }
    throw std::logic_error("no parameter '" + name + "'");
}

/// The batch with parameter `name` set to `value` in every record.
bc::batch pinned(bc::batch b, std::size_t offset, float value) {
    for (std::size_t r = 0; r < b.records; ++r) b.inputs[r * b.n_in + offset] = value;
    return b;
}

std::vector<record> pinned(std::vector<record> rs, std::size_t offset, double value) {
    for (record& r : rs) r[offset] = value;
    return rs;
}

/// The numerics measurement's float inputs of K: its description's, plus the extra sample set
/// of its description's numerics() unless quick.
template <class K>
std::vector<record> numerics_records(const std::map<std::string, nm::kernel_spec>& specs,
                                     bool quick) {
    std::vector<record> rs = nm::description_records(K::describe(), K::name);
    const auto it = specs.find(K::name);
    if (!quick && it != specs.end() && it->second.extra) {
        std::vector<record> extra = it->second.extra(nm::precision::single);
        rs.insert(rs.end(), extra.begin(), extra.end());
    }
    return rs;
}

/// A kernel that a cheaper variant stands in for (its description's numerics().stands_in_for),
/// found by name at run time: its description, numerics inputs and long-double evaluation.
struct exact_kernel {
    kernel::description description;
    std::function<std::vector<record>(bool quick)> records;
    std::function<std::vector<ld>(const record&)> evaluate;
};

const exact_kernel& exact_kernel_named(const std::string& name,
                                       const std::map<std::string, nm::kernel_spec>& specs) {
    static std::map<std::string, exact_kernel> table;
    if (table.empty())
        all_kernels::for_each([&]<class K>() {
            table[K::name] = {
                K::describe(), [&specs](bool quick) { return numerics_records<K>(specs, quick); },
                [](const record& r) {
                    return kernel::evaluate<ld, K>(r, brume::reference_media::externals{});
                }};
        });
    const auto it = table.find(name);
    if (it == table.end())
        throw std::logic_error("a variant stands in for '" + name +
                               "', which is no kernel of brume::all_kernels");
    return it->second;
}

// ---- the blackbody table as an external function ---------------------------------------------

/// lut_entry reads the table `entries`, a blackbody colour table (build_blackbody_lut), instead
/// of the reference media's k ↦ (k, k/2, 1); the other externals are the reference media's.
struct blackbody_table {
    const std::vector<glm::vec3>& entries;
    template <class F, class Tag>
    auto get(Tag t) const {
        return brume::reference_media::externals::get<F>(t);
    }
    template <class F>
    auto get(ext::lut_entry) const {
        return [this](int_t<F> k) {
            const glm::vec3& e = entries[std::size_t(k)];
            return vec3<F>(F(e.x), F(e.y), F(e.z));
        };
    }
};

/// lut_lookup(T, 1000 K, 12000 K, n, table) stands in for blackbody_rgb(T): inputs of the
/// record are lut_lookup's (T, T_lo, T_hi, entries); the exact kernel reads T alone.
constexpr float lut_lo = 1000, lut_hi = 12000;

std::vector<record> lut_records(int entries, bool quick) {
    std::vector<record> rs;
    const int random = quick ? 200 : 20000;
    nm::source src(20260);
    for (int k = 0; k < random; ++k)
        rs.push_back({double(float(src.uniform(lut_lo, lut_hi))), lut_lo, lut_hi, double(entries)});
    // The nodes and the midpoints between them.
    for (int k = 0; k + 1 < entries; ++k)
        for (double f : {0.0, 0.5}) {
            const double t = lut_lo + (lut_hi - lut_lo) * (k + f) / (entries - 1);
            rs.push_back({double(float(t)), lut_lo, lut_hi, double(entries)});
        }
    return rs;
}

// ---- the rows -------------------------------------------------------------------------------

class measurer {
public:
    measurer(const kernel_report_options& o, std::ostream* progress)
        : o_(o), s_(settings_for(o.quick)), progress_(progress), specs_(nm::kernel_specs()) {
        open_gpus();
    }

    kernel_report run() {
        all_kernels::for_each([&]<class K>() { kernel_rows<K>(); });
        for (const auto& [backend, seen] : methods_)
            for (const std::string& m : seen)
                r_.timing[backend] += (r_.timing[backend].empty() ? "" : "+") + m;
        return std::move(r_);
    }

private:
    void open_gpus() {
        if (o_.native) r_.devices["native"] = "host CPU, float, one thread";
        gpu::session_options so;
        so.vulkan = o_.vulkan;
        so.gles = o_.gles;
        gpus_ = std::make_unique<gpu::session>(so);
        g_ = {gpus_->vulkan(), gpus_->gles()};
        for (const gpu::gpu_path p : {gpu::gpu_path::vulkan, gpu::gpu_path::gles}) {
            if (!gpus_->asked(p)) continue;
            const gpu::error* e = gpus_->failure(p);
            r_.devices[gpu::path_name(p)] =
                e ? std::string("unavailable: ") + e->what() : gpus_->device_description(p);
        }
    }

    const bc::adapter& adapter_of(const char* name) {
        const bc::adapter* a = bc::find_adapter(bc::adapters(), name);
        if (a == nullptr) throw std::logic_error(std::string("no conformance adapter for ") + name);
        return *a;
    }

    /// The cost columns of K on the batch b.
    template <class K>
    void costs(kernel_report_row& row, const bc::adapter& a, const bc::batch& b) {
        if (o_.native) row.native_ns = kc::native_ns_per_call<K>(b.inputs, b.n_in, s_.native);
        if (g_.vk) {
            const gpu_cost c = gpu_ns_per_call(g_, "vulkan", a, b, s_);
            row.vulkan_ns = c.ns;
            row.vulkan_noise_ns = c.noise_ns;
            methods_["vulkan"].insert(c.methods.begin(), c.methods.end());
        }
        if (g_.gl) {
            const gpu_cost c = gpu_ns_per_call(g_, "gles", a, b, s_);
            row.gles_ns = c.ns;
            row.gles_noise_ns = c.noise_ns;
            methods_["gles"].insert(c.methods.begin(), c.methods.end());
        }
    }

    template <class K>
    void kernel_rows() {
        if (!o_.kernels.empty() &&
            std::find(o_.kernels.begin(), o_.kernels.end(), K::name) == o_.kernels.end())
            return;
        if (progress_) *progress_ << "brume report: " << K::name << "\n";
        const bc::adapter& a = adapter_of(K::name);
        const bc::batch b = bc::make_batch(a, s_.gpu_batch, 1);

        kernel_report_row row;
        row.kernel = K::name;
        const nm::kernel_report m = nm::measure_kernel<K>(specs_, !o_.quick);
        row.samples = m.as_float.samples;
        row.float_max_rel = double(m.as_float.max_rel);
        row.float_max_ulp = double(m.as_float.max_ulp);
        costs<K>(row, a, b);
        const std::string name = K::name;
        const auto spec = specs_.find(name);
        const nm::stand_in variant =
            spec == specs_.end() ? nm::stand_in{} : spec->second.stands_in_for;
        if (variant.exact != nullptr) {
            // The exact kernel's inputs, within the variant's domain where it names a bound.
            const exact_kernel& e = exact_kernel_named(variant.exact, specs_);
            std::vector<record> rs = e.records(o_.quick);
            if (variant.restrict_to != nullptr) {
                const std::size_t at = offset_of(e.description, variant.restrict_to);
                std::erase_if(
                    rs, [&](const record& r) { return !(std::fabs(r[at]) <= variant.max_abs); });
            }
            const kc::approximation x =
                kc::approximation_error_of<K>(rs, false, variant.exact, e.evaluate);
            row.exact = variant.exact;
            row.measure = "rel";
            row.exact_error = x.max_error;
            row.exact_samples = x.samples;
        }
        r_.rows.push_back(row);

        // The one relation that needs more than the description: lut_lookup reads a table of
        // blackbody colours and stands in for blackbody_rgb, whose parameters differ.
        if (name == "lut_lookup") lut_rows<K>(a, b);
        if (spec != specs_.end())
            for (const nm::parameter_sweep& p : spec->second.sweeps)
                parameter_rows<K>(a, b, p.param, p.values, p.reference, p.absolute);
    }

    template <class V, class E, class ExtV = brume::reference_media::externals>
    void exact(kernel_report_row& row, const std::string& what, const std::vector<record>& rs,
               bool absolute, const std::function<record(const record&)>& to_exact = {},
               const ExtV& ext_v = ExtV{}) {
        const kc::approximation x =
            kc::approximation_error<V, E, ExtV>(rs, absolute, to_exact, ext_v);
        row.exact = what;
        row.measure = absolute ? "abs" : "rel";
        row.exact_error = x.max_error;
        row.exact_samples = x.samples;
    }

    /// K with parameter `param` pinned to each value, against the same kernel in long double
    /// with `reference` for it.
    template <class K>
    void parameter_rows(const bc::adapter& a, const bc::batch& b, const std::string& param,
                        const std::vector<int>& values, int reference, bool absolute) {
        const kernel::description d = K::describe();
        const std::size_t at = offset_of(d, param);
        for (int v : values) {
            kernel_report_row row;
            row.kernel = K::name;
            row.variant = param + " = " + std::to_string(v);
            const std::vector<record> rs = pinned(numerics_records<K>(specs_, o_.quick), at, v);
            exact<K, K>(row,
                        std::string(K::name) + ", " + param + " = " + std::to_string(reference), rs,
                        absolute, [at, reference](const record& r) {
                            record e = r;
                            e[at] = reference;
                            return e;
                        });
            costs<K>(row, a, pinned(b, at, float(v)));
            r_.rows.push_back(row);
        }
    }

    /// lut_lookup on a blackbody table of n entries over [1000, 12000] K against blackbody_rgb.
    template <class K>
    void lut_rows(const bc::adapter& a, const bc::batch& b) {
        const kernel::description d = K::describe();
        for (int n : {16, 64, 256, 1024}) {
            const std::vector<glm::dvec3> exact_table =
                build_blackbody_lut<double>(n, lut_lo, lut_hi);
            std::vector<glm::vec3> table(exact_table.begin(), exact_table.end());
            kernel_report_row row;
            row.kernel = K::name;
            row.variant = "blackbody table, entries = " + std::to_string(n);
            exact<K, describe::blackbody_rgb, blackbody_table>(
                row, "blackbody_rgb (1000 ... 12000 K)", lut_records(n, o_.quick), false,
                [](const record& r) { return record{r[0]}; }, blackbody_table{table});
            // The cost of the lookup (the GPU modules' lut_entry is the reference media's
            // formula, not a texture read), with n entries.
            bc::batch c = pinned(b, offset_of(d, "kelvin_lo"), lut_lo);
            c = pinned(c, offset_of(d, "kelvin_hi"), lut_hi);
            c = pinned(c, offset_of(d, "entries"), float(n));
            costs<K>(row, a, c);
            r_.rows.push_back(row);
        }
    }

    const kernel_report_options& o_;
    settings s_;
    std::ostream* progress_;
    std::map<std::string, nm::kernel_spec> specs_;
    std::unique_ptr<gpu::session> gpus_;
    gpu_contexts g_;
    kernel_report r_;
    std::map<std::string, std::set<std::string>> methods_;  ///< backend -> timing methods seen
};

// ---- output ---------------------------------------------------------------------------------

std::string figure(double x) {
    if (std::isnan(x)) return "";
    if (std::isinf(x)) return "inf";
    return nm::round_up(ld(x));
}

std::string ns(double x) {
    if (std::isnan(x)) return "";
    char buf[32];
    std::snprintf(buf, sizeof buf, x < 10 ? "%.2f" : x < 1000 ? "%.1f" : "%.0f", x);
    return buf;
}

std::string ns_noise(double x, double noise) {
    if (std::isnan(x)) return "";
    return std::isnan(noise) ? ns(x) : ns(x) + " +- " + ns(noise);
}

}  // namespace

kernel_report measure_kernel_report(const kernel_report_options& o, std::ostream* progress) {
    measurer m(o, progress);
    return m.run();
}

std::string kernel_report_table(const kernel_report& r) {
    struct col {
        const char* head;
        bool left;
    };
    const std::vector<col> cols = {
        {"kernel", true},         {"variant", true},    {"float max rel", false},
        {"float max ulp", false}, {"vs exact", true},   {"error vs exact", false},
        {"native ns", false},     {"vulkan ns", false}, {"gles ns", false}};
    std::vector<std::vector<std::string>> cells;
    for (const kernel_report_row& x : r.rows)
        cells.push_back({x.kernel, x.variant, figure(x.float_max_rel), figure(x.float_max_ulp),
                         x.exact, x.exact.empty() ? "" : figure(x.exact_error) + " " + x.measure,
                         ns(x.native_ns), ns_noise(x.vulkan_ns, x.vulkan_noise_ns),
                         ns_noise(x.gles_ns, x.gles_noise_ns)});
    std::vector<std::size_t> w;
    for (const col& c : cols) w.push_back(std::string(c.head).size());
    for (const auto& row : cells)
        for (std::size_t k = 0; k < row.size(); ++k) w[k] = std::max(w[k], row[k].size());
    auto line = [&](const std::vector<std::string>& v) {
        std::string s;
        for (std::size_t k = 0; k < v.size(); ++k) {
            const std::string pad(w[k] - v[k].size(), ' ');
            s += (k ? " | " : "") + (cols[k].left ? v[k] + pad : pad + v[k]);
        }
        while (!s.empty() && s.back() == ' ') s.pop_back();
        return s + "\n";
    };
    std::vector<std::string> head;
    for (const col& c : cols) head.push_back(c.head);
    std::string t = line(head);
    for (const auto& row : cells) t += line(row);
    t += "\nDevices:\n";
    for (const auto& [backend, device] : r.devices) {
        const auto how = r.timing.find(backend);
        t += "  " + backend + ": " + device +
             (how == r.timing.end() ? "" : "; timed by " + how->second) + "\n";
    }
    t +=
        "\nfloat max rel / ulp: the numerics measurement (docs/numerics.md), against long double.\n"
        "error vs exact: the variant in float against the kernel it stands in for, in long double\n"
        "(rel: to the largest reference component; abs: absolute).\n"
        "ns: per call natively (median pass of chained calls minus an empty-kernel loop) and per\n"
        "invocation on each GPU path ((t(1 + C calls) - t(1 call)) / (C x invocations), t the\n"
        "fastest dispatch or draw as timed above; +- the noise: the timings' median absolute\n"
        "deviations over C x invocations, at least the timer's resolution); see docs/report.md.\n";
    return t;
}

std::string kernel_report_csv(const kernel_report& r) {
    std::string t =
        "kernel,variant,samples,float_max_rel,float_max_ulp,exact,exact_measure,"
        "exact_max_error,exact_samples,native_ns,vulkan_ns,gles_ns,vulkan_noise_ns,"
        "gles_noise_ns\n";
    auto num = [](double x) {
        if (std::isnan(x)) return std::string();
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", x);
        return std::string(buf);
    };
    auto quoted = [](const std::string& s) {
        return s.find_first_of(",\"") == std::string::npos ? s : "\"" + s + "\"";
    };
    for (const kernel_report_row& x : r.rows)
        t += x.kernel + "," + quoted(x.variant) + "," + std::to_string(x.samples) + "," +
             num(x.float_max_rel) + "," + num(x.float_max_ulp) + "," + quoted(x.exact) + "," +
             x.measure + "," + (x.exact.empty() ? "" : num(x.exact_error)) + "," +
             (x.exact.empty() ? "" : std::to_string(x.exact_samples)) + "," + num(x.native_ns) +
             "," + num(x.vulkan_ns) + "," + num(x.gles_ns) + "," + num(x.vulkan_noise_ns) + "," +
             num(x.gles_noise_ns) + "\n";
    return t;
}

int run_kernel_report(const kernel_report_options& o) {
    for (const std::string& k : o.kernels)
        if (codegen::find_kernel(k) == nullptr) {
            std::cerr << "brume: error: unknown kernel '" << k
                      << "'; valid kernels: " << codegen::kernel_list() << "\n";
            return exit_usage;
        }
    if (!o.csv.empty() && o.csv != "-") {
        // Before measuring, which takes seconds: an unwritable --csv fails now, writing nothing.
        try {
            io::check_writable(o.csv);
        } catch (const std::exception& e) {
            std::cerr << "brume: error: --csv: " << e.what() << "\n";
            return exit_usage;
        }
    }
    const kernel_report r = measure_kernel_report(o, &std::cerr);
    std::cout << kernel_report_table(r);
    std::cout.flush();
    if (!o.csv.empty()) {
        try {
            if (o.csv == "-")
                std::cout << kernel_report_csv(r);
            else
                io::write_file(o.csv, kernel_report_csv(r));
        } catch (const std::exception& e) {
            std::cerr << "brume: error: --csv: " << e.what() << "\n";
            return exit_usage;
        }
    }
    return 0;
}

}  // namespace brume::tools
