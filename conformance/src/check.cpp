// check.cpp - preparation, backends, judgement, report and CSV of the conformance check.
#include "brume/conformance/check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/library.hpp"
#include "brume/conformance/tolerances.hpp"

namespace brume::conformance {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double flt_min = 1.1754943508222875e-38;
constexpr double flt_max = 3.4028234663852886e38;

std::string fmt(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}

std::string num(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (std::isnan(x)) return "nan";
    return fmt("%.9g", x);
}

/// Short number for the table: 0, 3.1e-07, 12, 1.5e+03.
std::string short_num(double x) {
    if (x == 0) return "0";
    if (std::isinf(x)) return "inf";
    if (std::isnan(x)) return "nan";
    if (std::fabs(x) >= 1 && std::fabs(x) < 1e4 && x == std::floor(x)) return fmt("%.0f", x);
    return fmt("%.2g", x);
}

}  // namespace

// ---- Error measures ----------------------------------------------------------------------

namespace {
/// Index of a float in the flush-to-zero ordering: 0 for |x| < FLT_MIN, ±(1 + steps above
/// FLT_MIN) otherwise.
double ftz_index(float x) {
    if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
    if (std::fabs(x) < std::numeric_limits<float>::min()) return 0;
    std::uint32_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    const double magnitude = static_cast<double>((bits & 0x7fffffffu) - 0x00800000u) + 1.0;
    return (bits >> 31) ? -magnitude : magnitude;
}
}  // namespace

double ulp_distance(double got, double ref) {
    if (std::isnan(got) || std::isnan(ref)) return inf;
    const double d = ftz_index(static_cast<float>(got)) - ftz_index(static_cast<float>(ref));
    return std::fabs(d);
}

double in_ulps(double bound, double ref) {
    return bound /
           ulp32(std::max(std::fabs(static_cast<double>(static_cast<float>(ref))), flt_min));
}

const char* to_string(not_judged w) {
    switch (w) {
        case not_judged::ambiguous:
            return "ambiguous decision";
        case not_judged::unbounded:
            return "no bound in the rules";
        case not_judged::reference_range:
            return "reference outside float range";
    }
    return "?";
}

// ---- Preparation ---------------------------------------------------------------------------

namespace {

const char* kind_name(value_kind k) {
    switch (k) {
        case value_kind::real:
            return "float";
        case value_kind::integer:
            return "int";
        case value_kind::unsigned_integer:
            return "uint";
    }
    return "?";
}

value_kind kind_of(codegen::Type t) {
    switch (t) {
        case codegen::Type::Int:
            return value_kind::integer;
        case codegen::Type::UInt:
            return value_kind::unsigned_integer;
        default:
            return value_kind::real;
    }
}

void check_interface(const adapter& a, const codegen::KernelModule& m) {
    auto fail = [&](const std::string& what) {
        throw std::runtime_error("adapter for " + a.kernel +
                                 " does not match the kernel's interface: " + what);
    };
    const std::vector<codegen::ShaderInterface::Field>& inputs = m.compute.interface.inputs;
    if (a.params.size() != inputs.size())
        fail(std::to_string(a.params.size()) + " parameters, the kernel has " +
             std::to_string(inputs.size()));
    for (std::size_t i = 0; i < a.params.size(); ++i) {
        const param& p = a.params[i];
        const codegen::ShaderInterface::Field& port = inputs[i];
        if (p.name != port.name)
            fail("parameter " + std::to_string(i) + " is '" + p.name + "', the kernel's is '" +
                 port.name + "'");
        if (p.width != port.shape.width)
            fail("parameter '" + p.name + "' has width " + std::to_string(p.width) +
                 ", the kernel's " + std::to_string(port.shape.width));
        if (p.kind != kind_of(port.shape.type) || port.shape.type == codegen::Type::Bool)
            fail("parameter '" + p.name + "' is " + kind_name(p.kind) + ", the kernel's is " +
                 codegen::glsl_type(port.shape));
    }
}

}  // namespace

prepared_kernel prepare_kernel(const adapter& a, std::size_t batch_size, std::uint32_t seed) {
    prepared_kernel k;
    k.source = &a;
    k.module = codegen::build_kernel_module(a.kernel);
    check_interface(a, k.module);
    k.n_out = k.module.compute.interface.output_floats;
    const kernel_tolerance* tol = find_tolerance(a.kernel);
    k.abs_floor = tol ? tol->abs_floor : 0.0;
    k.inputs = make_batch(a, batch_size, seed);

    const std::size_t n = k.inputs.records, n_in = k.inputs.n_in;
    k.reference.resize(n * k.n_out);
    k.bound.resize(n * k.n_out);
    k.spec_bound.resize(n * k.n_out);
    k.judged.assign(n * k.n_out, -1);
    k.ambiguity.assign(n, "");
    k.unbounded.assign(n, "");
    for (std::size_t r = 0; r < n; ++r) {
        const float* rec = k.inputs.record(r);
        // The reference reads float-subnormal inputs as (signed) 0, as every conforming GPU may
        // (precision_rules::flush_threshold); the double kernel would otherwise treat them as
        // ordinary numbers where the float formulation deliberately does not (intersect_box's
        // parallel test). The bound of such an input covers both readings.
        std::vector<float> flushed(rec, rec + n_in);
        for (float& x : flushed)
            if (std::fabs(x) < std::numeric_limits<float>::min()) x = std::copysign(0.0f, x);
        args<double> d(flushed.data(), n_in);
        a.f64(d);
        if (d.consumed() != n_in || d.outputs.size() != k.n_out)
            throw std::runtime_error("adapter for " + a.kernel + " reads " +
                                     std::to_string(d.consumed()) + " inputs and writes " +
                                     std::to_string(d.outputs.size()) +
                                     " outputs; the kernel has " + std::to_string(n_in) + " and " +
                                     std::to_string(k.n_out));
        diagnostics().reset();
        args<bounded> b(rec, n_in);
        a.bound(b);
        const bound_diagnostics diag = diagnostics();
        k.trig_outside_pi += diag.trig_outside_pi;
        k.ambiguity[r] = diag.ambiguity;
        k.unbounded[r] = diag.unbounded;
        for (std::size_t c = 0; c < k.n_out; ++c) {
            const std::size_t i = r * k.n_out + c;
            const double ref = d.outputs[c];
            const bounded& bv = b.outputs[c];
            k.reference[i] = ref;
            k.spec_bound[i] = bv.e;
            k.bound[i] = bv.e + std::fabs(bv.v - ref) + k.abs_floor;
            if (std::isnan(ref) || std::fabs(ref) > flt_max)
                k.judged[i] = static_cast<std::int8_t>(not_judged::reference_range);
            else if (diag.ambiguous > 0)
                k.judged[i] = static_cast<std::int8_t>(not_judged::ambiguous);
            else if (!std::isfinite(k.bound[i]))
                k.judged[i] = static_cast<std::int8_t>(not_judged::unbounded);
        }
    }
    return k;
}

// ---- Backends ------------------------------------------------------------------------------

std::vector<double> run_native_double(const prepared_kernel& k) { return k.reference; }

std::vector<double> run_native_float(const prepared_kernel& k) {
    std::vector<double> out;
    out.reserve(k.inputs.records * k.n_out);
    for (std::size_t r = 0; r < k.inputs.records; ++r) {
        args<float> f(k.inputs.record(r), k.inputs.n_in);
        k.source->f32(f);
        if (f.outputs.size() != k.n_out)
            throw std::runtime_error("native float evaluation of " + k.source->kernel +
                                     " wrote the wrong number of outputs");
        out.insert(out.end(), f.outputs.begin(), f.outputs.end());
    }
    return out;
}

std::vector<double> run_vulkan(gpu::vulkan_context& vk, const prepared_kernel& k,
                               const std::vector<std::uint32_t>* spirv, const std::string& entry) {
    using Buffer = codegen::ShaderInterface::Buffer;
    const codegen::ShaderInterface& iface = k.module.compute.interface;
    const std::size_t n = k.inputs.records;
    std::vector<float> in = k.inputs.inputs;
    std::vector<float> out(n * k.n_out);
    std::vector<float> unused(1, 0.0f);  // a binding below the last that the shader lacks
    gpu::compute_job job;
    job.spirv = spirv ? *spirv : k.module.spirv;
    job.entry_point = entry.empty() ? iface.entry_point : entry;
    std::uint32_t bindings = 0;
    for (const Buffer& b : iface.buffers) bindings = std::max(bindings, b.binding + 1);
    for (std::uint32_t b = 0; b < bindings; ++b) {
        const Buffer* buf = iface.buffer_at(b);
        if (buf == nullptr || (buf->holds == Buffer::Holds::inputs && in.empty()))
            job.buffers.push_back(gpu::in(unused));
        else if (buf->holds == Buffer::Holds::inputs)
            job.buffers.push_back(gpu::in(in));
        else
            job.buffers.push_back(gpu::out(out));
    }
    job.groups = {iface.groups_for(n), 1, 1};
    vk.run(job);
    return std::vector<double>(out.begin(), out.end());
}

std::vector<double> run_gles(gpu::gles_context& gl, const prepared_kernel& k,
                             const std::string* source) {
    const codegen::ShaderInterface& iface = k.module.es_fragment.interface;
    const std::size_t n = k.inputs.records, n_in = k.inputs.n_in;
    const int width = static_cast<int>(std::min<std::size_t>(n, 64));
    const int height = static_cast<int>((n + static_cast<std::size_t>(width) - 1) / width);
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    // Texture t holds input slots first_slot .. first_slot + 3 of each record, one per pixel.
    std::vector<std::vector<float>> texels(iface.textures.size(),
                                           std::vector<float>(pixels * 4, 0.0f));
    for (std::size_t p = 0; p < pixels; ++p) {
        const float* rec = k.inputs.record(p < n ? p : 0);  // padding pixels repeat record 0
        for (std::size_t t = 0; t < iface.textures.size(); ++t)
            for (std::size_t c = 0; c < 4; ++c) {
                const std::size_t slot = iface.textures[t].first_slot + c;
                if (slot < n_in) texels[t][p * 4 + c] = rec[slot];
            }
    }
    gpu::fragment_job job;
    job.source = source ? *source : k.module.es_fragment.glsl;
    job.width = width;
    job.height = height;
    job.targets = static_cast<int>(iface.targets.size());
    job.strict = false;  // the compiler may drop a sampler whose inputs the kernel ignores
    for (std::size_t t = 0; t < iface.textures.size(); ++t)
        job.textures.push_back({iface.textures[t].sampler, width, height, texels[t]});
    const std::vector<float> rgba = gl.run(job);
    // Target t (location t, the t-th block of the read-back) holds output slots
    // first_slot .. first_slot + 3.
    std::vector<double> out(n * k.n_out);
    for (std::size_t t = 0; t < iface.targets.size(); ++t) {
        const float* block = rgba.data() + t * pixels * 4;
        const std::size_t first = iface.targets[t].first_slot;
        for (std::size_t r = 0; r < n; ++r)
            for (std::size_t c = first; c < std::min(k.n_out, first + 4); ++c)
                out[r * k.n_out + c] = block[r * 4 + (c - first)];
    }
    return out;
}

// ---- Judgement -----------------------------------------------------------------------------

judgement judge(const prepared_kernel& k, const std::vector<double>& got) {
    judgement j;
    if (got.size() != k.reference.size())
        throw std::runtime_error("judge: " + std::to_string(got.size()) + " outputs, expected " +
                                 std::to_string(k.reference.size()));
    std::vector<double> floor(k.n_out, flt_min);
    for (std::size_t i = 0; i < k.reference.size(); ++i) {
        const double r = std::fabs(k.reference[i]);
        if (std::isfinite(r))
            floor[i % k.n_out] = std::max(floor[i % k.n_out], relative_floor_scale * r);
    }
    for (std::size_t i = 0; i < k.reference.size(); ++i) {
        ++j.samples;
        if (k.judged[i] != -1) {
            ++j.not_judged_counts[to_string(static_cast<not_judged>(k.judged[i]))];
            continue;
        }
        ++j.judged;
        const double ref = k.reference[i], g = got[i], bound = k.bound[i];
        const double err = g == ref ? 0.0 : (std::isnan(g) ? inf : std::fabs(g - ref));
        const double rel = err / std::max(std::fabs(ref), floor[i % k.n_out]);
        const double ulp = ulp_distance(g, ref);
        const double ratio = err == 0 ? 0.0 : (bound > 0 ? err / bound : inf);
        if (!(err <= bound)) ++j.failures;
        j.max_abs = std::max(j.max_abs, err);
        j.max_rel = std::max(j.max_rel, rel);
        j.max_ulp = std::max(j.max_ulp, ulp);
        if (ratio > j.worst_ratio || j.judged == 1) {
            j.worst_ratio = ratio;
            j.worst_record = i / k.n_out;
            j.worst_output = i % k.n_out;
            j.worst_got = g;
            j.worst_ref = ref;
            j.worst_bound = bound;
            j.tol_ulp_at_worst = in_ulps(bound, ref);
        }
    }
    return j;
}

std::string describe_inputs(const prepared_kernel& k, std::size_t r) {
    std::ostringstream s;
    const float* rec = k.inputs.record(r);
    std::size_t at = 0;
    for (const param& p : k.source->params) {
        s << (at ? " " : "") << p.name << "=";
        if (p.width > 1) s << "(";
        for (int c = 0; c < p.width; ++c)
            s << (c ? ", " : "")
              << (p.kind == value_kind::real ? num(rec[at + c]) : fmt("%.0f", rec[at + c]));
        if (p.width > 1) s << ")";
        at += static_cast<std::size_t>(p.width);
    }
    return s.str();
}

std::vector<std::string> not_judged_notes(const prepared_kernel& k, std::size_t examples) {
    std::vector<std::string> lines;
    std::map<std::string, std::size_t> counts;
    std::size_t total = 0, shown = 0;
    for (std::size_t r = 0; r < k.inputs.records; ++r) {
        std::string why;
        for (std::size_t c = 0; c < k.n_out; ++c) {
            const std::int8_t j = k.judged[r * k.n_out + c];
            if (j == -1) continue;
            ++total;
            const std::string w = to_string(static_cast<not_judged>(j));
            ++counts[w];
            if (why.empty()) {
                why = w;
                if (j == static_cast<std::int8_t>(not_judged::ambiguous))
                    why += ": " + k.ambiguity[r];
                if (j == static_cast<std::int8_t>(not_judged::unbounded))
                    why += ": " + k.unbounded[r];
            }
        }
        if (!why.empty() && shown < examples) {
            lines.push_back("    not judged: " + describe_inputs(k, r) + " (" + why + ")");
            ++shown;
        }
    }
    if (total == 0) return lines;
    std::string head = std::to_string(total) + " of " + std::to_string(k.reference.size()) +
                       " outputs not judged:";
    for (const auto& [w, n] : counts) head += " " + std::to_string(n) + " " + w + ";";
    head.pop_back();
    lines.insert(lines.begin(), head);
    return lines;
}

std::string describe_worst(const prepared_kernel& k, const judgement& j) {
    if (j.judged == 0) return "";
    std::ostringstream s;
    s << describe_inputs(k, j.worst_record) << " ";
    // Output name: the module's port and component.
    std::size_t c = j.worst_output;
    std::string name = "result";
    for (const codegen::ShaderInterface::Field& p : k.module.compute.interface.outputs) {
        if (c < p.shape.width) {
            name = p.name +
                   (p.shape.width > 1 ? std::string(".") + "xyzw"[c] : std::string());
            break;
        }
        c -= p.shape.width;
    }
    const std::size_t i = j.worst_record * k.n_out + j.worst_output;
    s << "-> " << name << ": got " << num(j.worst_got) << ", ref " << num(j.worst_ref)
      << ", |diff| " << num(std::fabs(j.worst_got - j.worst_ref)) << ", bound "
      << num(j.worst_bound) << " (spec " << num(k.spec_bound[i]) << ", method "
      << num(std::max(0.0, j.worst_bound - k.spec_bound[i] - k.abs_floor)) << ")";
    return s.str();
}

// ---- The whole check -----------------------------------------------------------------------

std::size_t check_result::passed() const {
    return static_cast<std::size_t>(std::count_if(
        rows.begin(), rows.end(), [](const check_row& r) { return r.status == "PASS"; }));
}
std::size_t check_result::skipped() const {
    return static_cast<std::size_t>(std::count_if(
        rows.begin(), rows.end(), [](const check_row& r) { return r.status == "SKIPPED"; }));
}
std::size_t check_result::failed() const { return rows.size() - passed() - skipped(); }

int check_result::exit_code(bool skip_unavailable) const {
    if (usage_error) return exit_usage;
    if (failed() > 0) return exit_fail;
    if (any_unavailable) return skip_unavailable ? exit_skip : exit_fail;
    return exit_pass;
}

namespace {

std::string native_device() {
    std::string s = "host CPU, ";
#if defined(__clang__)
    s += "clang ";
#elif defined(__GNUC__)
    s += "g++ ";
#endif
    s += __VERSION__;
    return s;
}

std::string vulkan_device(const gpu::vulkan_context& vk) {
    const gpu::vulkan_device_info& d = vk.device();
    std::string s = d.name;
    if (!d.driver_name.empty()) s += " [" + d.driver_name + " " + d.driver_info + "]";
    s += ", Vulkan " + d.api_version;
    return s;
}

std::string gles_device(const gpu::gles_context& gl) {
    const gpu::gles_info& i = gl.info();
    return i.renderer + " [" + i.version + ", EGL " + i.platform + "]";
}

std::string short_device(const std::string& d) {
    const std::size_t cut = d.find(" [");
    return cut == std::string::npos ? d : d.substr(0, cut);
}

std::string tolerance_summary(const kernel_tolerance& t) { return std::string(t.derivation); }

}  // namespace

check_result run_check(const check_options& o, std::ostream* progress) {
    check_result res;
    const std::vector<adapter>& list = o.adapter_list ? *o.adapter_list : adapters();

    std::vector<std::string> names = o.kernels;
    if (names.empty())
        for (const codegen::KernelInfo& k : codegen::kernels()) names.push_back(k.name);
    for (const std::string& n : names)
        if (codegen::find_kernel(n) == nullptr) {
            res.usage_error = true;
            res.usage_message =
                "unknown kernel '" + n + "'; valid kernels: " + codegen::kernel_list();
            return res;
        }

    std::vector<std::string> backends;
    if (o.native) backends.push_back("native-f32");
    if (o.vulkan) backends.push_back("vulkan");
    if (o.gles) backends.push_back("gles");
    if (o.native) res.devices["native-f32"] = native_device();

    // GPU contexts, created once; `unavailable` skips that backend, `not_found` is a usage error.
    std::unique_ptr<gpu::vulkan_context> vk;
    std::unique_ptr<gpu::gles_context> gl;
    auto open_failed = [&](const std::string& backend, const gpu::error& e) {
        if (e.unavailable()) {
            res.devices[backend] = std::string("unavailable: ") + e.what();
            res.any_unavailable = true;
        } else {
            res.devices[backend] = std::string("error: ") + e.what();
            // A device or platform asked for by name that is missing or malformed is the
            // caller's mistake (exit 2), never a skip; any other failure fails the backend.
            if (e.error_kind() == gpu::error::kind::not_found ||
                e.error_kind() == gpu::error::kind::invalid_argument) {
                res.usage_error = true;
                res.usage_message = e.what();
            }
        }
    };
    if (o.vulkan) {
        try {
            gpu::vulkan_options vo;
            vo.device = o.vulkan_device;
            vk = std::make_unique<gpu::vulkan_context>(vo);
            res.devices["vulkan"] = vulkan_device(*vk);
        } catch (const gpu::error& e) {
            open_failed("vulkan", e);
        }
    }
    if (o.gles) {
        try {
            gpu::gles_options go;
            go.platform = o.egl_platform;
            gl = std::make_unique<gpu::gles_context>(go);
            res.devices["gles"] = gles_device(*gl);
        } catch (const gpu::error& e) {
            open_failed("gles", e);
        }
    }
    if (res.usage_error) return res;

    for (const std::string& name : names) {
        const auto t0 = std::chrono::steady_clock::now();
        const adapter* a = find_adapter(list, name);
        const kernel_tolerance* tol = find_tolerance(name);
        auto row = [&](const std::string& backend) {
            check_row r;
            r.kernel = name;
            r.backend = backend;
            const auto d = res.devices.find(backend);
            r.device = d == res.devices.end() || d->second.rfind("unavailable", 0) == 0 ||
                               d->second.rfind("error", 0) == 0
                           ? "-"
                           : short_device(d->second);
            if (tol) r.tolerance = tolerance_summary(*tol);
            return r;
        };
        if (a == nullptr || tol == nullptr) {
            for (const std::string& b : backends) {
                check_row r = row(b);
                r.status = "NOT CHECKED";
                r.note = a == nullptr
                             ? "no adapter in conformance/src/adapters.cpp (conformance/README.md)"
                             : "no tolerance entry in "
                               "conformance/include/brume/conformance/tolerances.hpp";
                res.rows.push_back(std::move(r));
            }
            if (progress) *progress << "brume check: " << name << ": NOT CHECKED\n" << std::flush;
            continue;
        }
        prepared_kernel k;
        try {
            k = prepare_kernel(*a, o.batch, o.seed);
        } catch (const std::exception& e) {
            for (const std::string& b : backends) {
                check_row r = row(b);
                r.status = "ERROR";
                r.note = e.what();
                res.rows.push_back(std::move(r));
            }
            continue;
        }
        for (const std::string& b : backends) {
            check_row r = row(b);
            try {
                std::vector<double> got;
                if (b == "native-f32") {
                    got = run_native_float(k);
                } else if (b == "vulkan") {
                    if (!vk) {
                        r.status = res.devices["vulkan"].rfind("unavailable", 0) == 0 ? "SKIPPED"
                                                                                      : "ERROR";
                        r.note = res.devices["vulkan"];
                        res.rows.push_back(std::move(r));
                        continue;
                    }
                    got = run_vulkan(*vk, k);
                } else {
                    if (!gl) {
                        r.status =
                            res.devices["gles"].rfind("unavailable", 0) == 0 ? "SKIPPED" : "ERROR";
                        r.note = res.devices["gles"];
                        res.rows.push_back(std::move(r));
                        continue;
                    }
                    got = run_gles(*gl, k);
                }
                r.stats = judge(k, got);
                r.status = r.stats.pass() ? "PASS" : "FAIL";
                if (r.stats.judged == 0) r.note = "no output could be judged";
                if (!r.stats.pass() || o.verbose) {
                    const std::string w = describe_worst(k, r.stats);
                    r.note += (r.note.empty() ? "" : "; ") + std::string("worst: ") + w;
                    if (r.stats.failures > 0)
                        r.note = std::to_string(r.stats.failures) + " of " +
                                 std::to_string(r.stats.judged) + " outputs beyond the bound; " +
                                 r.note;
                }
            } catch (const std::exception& e) {
                r.status = "ERROR";
                r.note = e.what();
            }
            res.rows.push_back(std::move(r));
        }
        if (progress) {
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            *progress << "brume check: " << name << ": " << k.inputs.records << " inputs, "
                      << fmt("%.2f s", s) << "\n"
                      << std::flush;
        }
        // Reference-side notes (the same for every backend): inputs left out, trig range.
        std::string note;
        for (const std::string& line : not_judged_notes(k, o.verbose ? 5 : 2))
            note += (note.empty() ? "" : "\n") + line;
        if (k.trig_outside_pi > 0)
            note += (note.empty() ? "" : "\n") + std::to_string(k.trig_outside_pi) +
                    " sin/cos calls outside [-pi, pi], where only the assumed 2^-11 bound applies";
        if (!note.empty()) res.kernel_notes.emplace_back(name, note);
    }
    return res;
}

// ---- Report --------------------------------------------------------------------------------

void print_report(const check_result& r, std::ostream& out,
                  const std::vector<std::string>& before_summary) {
    if (r.usage_error) {
        out << "brume check: " << r.usage_message << "\n";
        return;
    }
    const std::vector<std::string> head = {"kernel",  "backend", "device",   "max abs", "max rel",
                                           "max ulp", "tol ulp", "tol used", "result"};
    std::vector<std::vector<std::string>> cells;
    for (const check_row& row : r.rows) {
        const bool stats = row.status == "PASS" || row.status == "FAIL";
        const judgement& j = row.stats;
        cells.push_back(
            {row.kernel, row.backend, row.device, stats ? short_num(j.max_abs) : "-",
             stats ? short_num(j.max_rel) : "-", stats ? short_num(j.max_ulp) : "-",
             stats ? short_num(j.tol_ulp_at_worst) : "-",
             stats ? (j.worst_ratio < 99.99 ? fmt("%.0f%%", j.worst_ratio * 100) : ">9999%") : "-",
             row.status});
    }
    std::vector<std::size_t> w(head.size());
    for (std::size_t c = 0; c < head.size(); ++c) {
        w[c] = head[c].size();
        for (const auto& line : cells) w[c] = std::max(w[c], line[c].size());
    }
    auto print_line = [&](const std::vector<std::string>& line) {
        std::string s;
        for (std::size_t c = 0; c < line.size(); ++c) {
            const bool right = c >= 3 && c + 1 < line.size();
            const std::string pad(w[c] - line[c].size(), ' ');
            s += (c ? " | " : "") +
                 (right ? pad + line[c] : line[c] + (c + 1 < line.size() ? pad : ""));
        }
        out << s << "\n";
    };
    print_line(head);
    std::string rule;
    for (std::size_t c = 0; c < head.size(); ++c) rule += (c ? "-|-" : "") + std::string(w[c], '-');
    out << rule << "\n";
    for (const auto& line : cells) print_line(line);

    bool any_note = false;
    std::vector<std::string> not_checked;  // one note per kernel, not per backend
    for (const check_row& row : r.rows) {
        if (row.note.empty()) continue;
        if (row.status == "NOT CHECKED") {
            if (std::find(not_checked.begin(), not_checked.end(), row.kernel) != not_checked.end())
                continue;
            not_checked.push_back(row.kernel);
            if (!any_note) out << "\nNotes:\n";
            any_note = true;
            out << "  " << row.kernel << ": NOT CHECKED: " << row.note << "\n";
            continue;
        }
        if (row.status == "SKIPPED") continue;  // the device section gives the reason once
        if (!any_note) out << "\nNotes:\n";
        any_note = true;
        out << "  " << row.kernel << " / " << row.backend << ": " << row.note << "\n";
    }
    for (const auto& [kernel, note] : r.kernel_notes) {
        if (!any_note) out << "\nNotes:\n";
        any_note = true;
        std::istringstream lines(note);
        std::string line;
        bool first = true;
        while (std::getline(lines, line)) {
            out << (first ? "  " + kernel + ": " : "  ") << line << "\n";
            first = false;
        }
    }
    out << "\nDevices:\n";
    for (const auto& [backend, device] : r.devices)
        out << "  " << backend << ": " << device << "\n";
    out << "  reference: native double (" << native_device() << ")\n";
    out << "\n";
    if (r.skipped() > 0) out << r.skipped() << " skipped (backend unavailable, see Devices)\n";
    for (const std::string& line : before_summary) out << line << "\n";
    out << r.passed() << " passed, " << r.failed() << " failed\n";
}

std::string to_csv(const check_result& r) {
    auto q = [](const std::string& s) {
        if (s.find_first_of(",\"\n") == std::string::npos) return s;
        std::string t = "\"";
        for (char c : s) t += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
        return t + "\"";
    };
    std::string s =
        "kernel,backend,device,status,outputs,judged,failures,max_abs,max_rel,max_ulp,"
        "tolerance_ulp_at_worst,tolerance_used,tolerance,note\n";
    for (const check_row& row : r.rows) {
        const judgement& j = row.stats;
        const bool stats = row.status == "PASS" || row.status == "FAIL";
        s += q(row.kernel) + "," + q(row.backend) + "," + q(row.device) + "," + q(row.status) + ",";
        s += std::to_string(j.samples) + "," + std::to_string(j.judged) + "," +
             std::to_string(j.failures) + ",";
        s += (stats ? num(j.max_abs) : "") + "," + (stats ? num(j.max_rel) : "") + "," +
             (stats ? num(j.max_ulp) : "") + "," + (stats ? num(j.tol_ulp_at_worst) : "") + "," +
             (stats ? num(j.worst_ratio) : "") + ",";
        s += q(row.tolerance) + "," + q(row.note) + "\n";
    }
    return s;
}

}  // namespace brume::conformance
