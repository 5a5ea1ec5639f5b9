// brume/conformance/numerics.hpp - the measurement behind brume-numerics, docs/numerics.md and
// the error columns of `brume report --kernels` (header-only).
//
// The kernels measured are brume::all_kernels (brume/kernels.hpp), in its order, and each is
// evaluated through its one description (brume/kernel.hpp): kernel::evaluate<F, K>(r, media)
// runs K::evaluate on a flat record of inputs, in F = float or double, and the result is
// compared with a reference evaluated in long double on the same F inputs (cast up exactly).
// No kernel call is written here.
//
// Inputs of every kernel: its description's cases, each parameter's extremes (the other
// parameters drawn), and draws from its domain (a fixed count divided by the description's
// cost, extremes mixed in), all from kernel::rng seeded by the kernel's name; plus, for the
// kernels whose worst case needs denser or targeted sampling, an extra sample set named by the
// description's numerics() (log-spaced grids and a fixed-seed mt19937_64 with a hand-made
// uniform conversion, so every platform draws the same inputs; brume/kernel_numerics.hpp), as
// flat records in the description's parameter order, rounded to F. The reference is an
// independent long-double formula where the description's numerics() names one (defined beside
// the kernel, like its extra samples), otherwise the long-double instantiation of the same
// description; the table says which. The external functions (the medium a march samples,
// the table a lookup reads) are the code generator's reference media, with the shadow rays'
// extinction scaled up (see `media`).
//
// Error measures (the `relative to` column of the table), chosen per output: the kinds of a
// kernel's outputs (bool, int, uint, F, vecN<F>) are read off one evaluation.
//   |ref|      scalar F outputs: rel = |f − r| / max(|r|, N),  N the smallest normal F (so
//              results that underflow count by their absolute error against N);
//              ulp = |f − fl(r)| / ulp(fl(r)), fl(r) the reference rounded to F, ulp(y) the
//              spacing of F at |y| (2^(e−p) for |y| in [2^(e−1), 2^e), p significand bits;
//              denorm_min below N).
//   largest component (vector outputs): rel = max_i |f_i − r_i| / max_j |r_j| and
//              ulp = max_i |f_i − fl(r_i)| / ulp(max_j |r_j|).
//   1 (cosθ), 1 (absolute): absolute error, and ulp in units of ulp(1) = ε (for results that
//              span [−1, 1] and cross 0, or noise values of order 1).
//   exact      bool, int and uint outputs must equal the reference.
// A kernel's figure is the largest over its outputs. A sample is `bad` when the kernel returns
// a non-finite value where the reference is finite, a value outside the range it promises
// (≥ 0 unless its entry says otherwise; cosθ in [−1, 1]), or an exact output that differs from
// the reference (intersect_box's hit flag). The test tests/test_numerics_doc.cpp requires no
// bad samples.
//
// Used by examples/numerics.cpp (the tool), tools/kernel_report.cpp (brume report --kernels)
// and tests/test_numerics_doc.cpp (which checks the figures quoted in docs/numerics.md against
// a fresh measurement).
#pragma once

#include <brume/brume.hpp>
#include <brume/codegen/reference_media.hpp>
#include <brume/kernels.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace brume_numerics {

// The types and helpers of the descriptions' numerics (brume/kernel_numerics.hpp).
using namespace brume::kernel::numerics;

// ---- error bookkeeping ------------------------------------------------------------------------

/// Spacing of F at |y|: 2^(e − p) for |y| in [2^(e−1), 2^e); denorm_min below the normal range.
template <class F>
ld ulp_of(ld y) {
    y = std::fabs(y);
    if (y < ld(std::numeric_limits<F>::min())) return ld(std::numeric_limits<F>::denorm_min());
    int e = 0;
    std::frexp(y, &e);
    return std::ldexp(ld(1), e - std::numeric_limits<F>::digits);
}

/// Shortest round-trip-ish text of an input value (9 digits for float, 17 for double).
template <class F>
std::string num(F x) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", std::numeric_limits<F>::max_digits10, double(x));
    return buf;
}

struct stats {
    ld max_rel = 0;
    ld max_ulp = 0;
    long samples = 0;
    long bad = 0;
    std::string worst;      ///< inputs of the sample with the largest relative error
    std::string first_bad;  ///< inputs and result of the first bad sample
};

// ---- deterministic inputs ---------------------------------------------------------------------

// ---- references in long double ----------------------------------------------------------------

template <class F>
std::string num(const glm::vec<3, F>& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

// ---- the external functions -------------------------------------------------------------------

/// The external functions of the descriptions: the code generator's reference media
/// (codegen/include/brume/codegen/reference_media.hpp), except that the shadow rays'
/// extinction is 20/(1 + |p|²), twenty times the reference medium's, so that a shadow ray's
/// optical depth reaches ~60 (its error grows with the depth: the stiff case is the one to
/// measure).
struct media : brume::reference_media::externals {
    using brume::reference_media::externals::get;
    template <class F>
    static auto get(brume::ext::sigma_t) {
        return [](const brume::vec3<F>& p) { return F(20) * brume::ext::sigma_t::reference<F>(p); };
    }
};

// ---- extra samples: records in each description's parameter order -----------------------------

// ---- what each description adds (its numerics()), keyed by the kernel's name -------------------

/// Every kernel's numerics entry, by name: its description's numerics() (the domain sampled, the
/// stable form, the independent reference and the extra samples, defined beside the kernel).
inline std::map<std::string, kernel_spec> kernel_specs() {
    std::map<std::string, kernel_spec> s;
    brume::all_kernels::for_each([&]<class K>() {
        if constexpr (requires { K::numerics(); }) s[K::name] = K::numerics();
    });
    return s;
}

// ---- the kinds of a kernel's outputs ----------------------------------------------------------

/// A run of outputs measured together: a scalar or a vector, real or exact.
struct output_group {
    bool exact = false;  ///< bool, int or uint: must equal the reference
    int width = 1;
};

/// Reads a record through native_args (the same reader kernel::evaluate uses) and notes the
/// type of each output, which kernel::evaluate's long-double outputs no longer carry.
template <class F, class Externals>
class output_kinds {
public:
    using scalar = F;
    explicit output_kinds(const record& in, Externals externals = {})
        : externals_(std::move(externals)), in_(in, externals_) {}

    F f() { return in_.f(); }
    brume::int_t<F> i() { return in_.i(); }
    brume::uint_t<F> u() { return in_.u(); }
    brume::vec2<F> v2() { return in_.v2(); }
    brume::vec3<F> v3() { return in_.v3(); }
    brume::vec4<F> v4() { return in_.v4(); }
    template <class Tag>
    auto external(Tag tag) const {
        return in_.external(tag);
    }

    void out(F) { groups.push_back({false, 1}); }
    void out(bool) { groups.push_back({true, 1}); }
    void out(int) { groups.push_back({true, 1}); }
    void out(std::uint32_t) { groups.push_back({true, 1}); }
    template <int N>
    void out(const glm::vec<N, F>&) {
        groups.push_back({false, N});
    }
    template <class T>
    requires brume::described<T>
    void out(const T& v) {
        brume::for_each_field(v, [&](const char*, const auto& field) { out(field); });
    }

    std::vector<output_group> groups;

private:
    Externals externals_;
    brume::kernel::native_args<F, Externals> in_;
};

/// The kernel's output groups, with its real outputs regrouped as the spec says.
inline std::vector<output_group> regroup(const std::vector<output_group>& order,
                                         const kernel_spec& spec, const char* name) {
    if (spec.groups.empty()) return order;
    int real = 0, wanted = 0;
    for (const output_group& x : order) real += x.exact ? 0 : x.width;
    for (int w : spec.groups) wanted += w;
    if (wanted != real)
        throw std::logic_error(std::string(name) + ": the numerics entry groups " +
                               std::to_string(wanted) + " real outputs, the kernel has " +
                               std::to_string(real));
    std::vector<output_group> out;
    for (const output_group& x : order)
        if (x.exact) out.push_back(x);
    for (int w : spec.groups) out.push_back({false, w});
    return out;
}

// ---- the measurement --------------------------------------------------------------------------

/// FNV-1a of the kernel name: every kernel draws its own stream.
inline std::uint32_t name_seed(const char* s) {
    std::uint32_t h = 2166136261u;
    for (; *s; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 16777619u;
    return h;
}

/// Description draws per kernel (divided by the description's cost).
inline constexpr double description_draws = 4000;

/// The scalar and vector leaves of a parameter (a struct parameter, where a description has
/// them, contributes its fields) with their offsets in the record.
struct leaf {
    std::size_t offset;
    const brume::kernel::param* param;
};
template <class P>
void collect_leaves(const P& p, std::size_t& offset, std::vector<leaf>& out) {
    if constexpr (requires { p.fields; }) {
        if (!p.fields.empty()) {
            for (const auto& f : p.fields) collect_leaves(f, offset, out);
            return;
        }
    }
    out.push_back({offset, &p});
    offset += std::size_t(p.width());
}

/// The description's inputs: its cases, each parameter's extremes with the other parameters
/// drawn, then draws with extremes mixed in (one record for a kernel without parameters).
inline std::vector<record> description_records(const brume::kernel::description& d,
                                               const char* name) {
    namespace k = brume::kernel;
    std::vector<std::vector<float>> recs = d.cases;
    k::rng r(name_seed(name));
    std::size_t offset = 0;
    std::vector<leaf> leaves;
    for (const k::param& p : d.params) collect_leaves(p, offset, leaves);
    for (const leaf& l : leaves)
        for (const auto& x : l.param->extremes) {
            std::vector<float> rec = k::draw_record(d, r);
            std::copy(x.begin(), x.end(), rec.begin() + std::ptrdiff_t(l.offset));
            if (d.constrain) d.constrain(rec);
            recs.push_back(std::move(rec));
        }
    if (k::record_floats(d) == 0) {
        recs.push_back({});
    } else {
        const auto n = std::size_t(std::ceil(description_draws / std::max(d.cost, 1.0)));
        for (std::size_t i = 0; i < n; ++i) recs.push_back(k::draw_record(d, r, 0.08));
    }
    std::vector<record> out;
    for (const auto& rec : recs) {
        if (rec.size() != k::record_floats(d))
            throw std::logic_error(std::string(name) + ": a description record has " +
                                   std::to_string(rec.size()) + " floats, the parameters " +
                                   std::to_string(k::record_floats(d)));
        out.emplace_back(rec.begin(), rec.end());
    }
    return out;
}

/// The inputs of a record, named by the description's parameters.
template <class F>
std::string show_record(const brume::kernel::description& d, const record& r) {
    std::string s;
    std::size_t at = 0;
    for (const auto& p : d.params) {
        if (!s.empty()) s += ", ";
        s += p.name + " = ";
        const auto w = std::size_t(p.width());
        if (w != 1) s += "(";
        for (std::size_t c = 0; c < w && at < r.size(); ++c, ++at)
            s += (c ? ", " : "") + num(F(r[at]));
        if (w != 1) s += ")";
    }
    return s;
}

template <class F>
class recorder {
public:
    recorder(const brume::kernel::description& d, const kernel_spec& spec,
             std::vector<output_group> groups)
        : d_(d), spec_(spec), groups_(std::move(groups)) {}

    /// One sample: the kernel's outputs in F against the reference's.
    void sample(const record& in, const std::vector<ld>& got, const std::vector<ld>& ref) {
        ++s.samples;
        if (got.size() != ref.size() || got.size() != width())
            return bad(in, std::to_string(got.size()) + " outputs, the reference " +
                               std::to_string(ref.size()) + ", the kernel's kinds " +
                               std::to_string(width()));
        // Exact outputs first (their positions among the kernel's outputs), then the real ones.
        std::vector<ld> g, r;
        bool flags_set = true;
        std::size_t at = 0;
        for (const output_group& k : kernel_order_) {
            for (int c = 0; c < k.width; ++c, ++at) {
                if (!k.exact) {
                    g.push_back(got[at]);
                    r.push_back(ref[at]);
                } else if (got[at] != ref[at]) {
                    bad(in, "output " + std::to_string(at) + " is " + num(double(got[at])) +
                                ", the reference " + num(double(ref[at])));
                } else if (ref[at] == 0) {
                    flags_set = false;
                }
            }
        }
        if (spec_.only_where_flags_set && !flags_set) return;
        ld rel = 0, ulp = 0;
        std::size_t k = 0;
        for (const output_group& grp : groups_) {
            if (grp.exact) continue;
            ld scale = 0;
            for (int c = 0; c < grp.width; ++c)
                scale = std::max(scale, std::fabs(r[k + std::size_t(c)]));
            scale = std::max(scale, ld(std::numeric_limits<F>::min()));
            for (int c = 0; c < grp.width; ++c, ++k) {
                const ld x = g[k], y = r[k];
                if (!std::isfinite(x) && std::isfinite(y)) bad(in, "non-finite " + num(double(x)));
                if (x < spec_.lo || x > spec_.hi) bad(in, "out of range: " + num(double(x)));
                if (x == y) continue;
                if (!std::isfinite(y) || !std::isfinite(x)) {
                    rel = ulp = std::numeric_limits<ld>::infinity();
                    continue;
                }
                const ld rounded = ld(F(y));
                if (spec_.how == measure::absolute) {
                    rel = std::max(rel, std::fabs(x - y));
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(1));
                } else if (grp.width == 1) {
                    rel = std::max(rel, std::fabs(x - y) / scale);
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(rounded));
                } else {
                    rel = std::max(rel, std::fabs(x - y) / scale);
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(scale));
                }
            }
        }
        if (std::isnan(rel) || std::isnan(ulp)) rel = ulp = std::numeric_limits<ld>::infinity();
        s.max_ulp = std::max(s.max_ulp, ulp);
        if (rel > s.max_rel) {
            s.max_rel = rel;
            s.worst = show_record<F>(d_, in);
        }
    }

    /// The kernel's own output kinds, in its order (before the spec's regrouping).
    void kernel_order(std::vector<output_group> k) { kernel_order_ = std::move(k); }

    stats s;

private:
    std::size_t width() const {
        std::size_t n = 0;
        for (const output_group& g : kernel_order_) n += std::size_t(g.width);
        return n;
    }
    void bad(const record& in, const std::string& why) {
        if (s.bad++ == 0) s.first_bad = show_record<F>(d_, in) + ": " + why;
    }

    const brume::kernel::description& d_;
    const kernel_spec& spec_;
    std::vector<output_group> groups_;
    std::vector<output_group> kernel_order_;
};

// ---- the table --------------------------------------------------------------------------------

struct kernel_report {
    std::string kernel;
    std::string domain;
    std::string stable_form;
    std::string reference;
    std::string relative_to;
    stats as_float;
    stats as_double;
};

/// The default "error relative to" text of a kernel's outputs.
inline std::string relative_to_text(const std::vector<output_group>& groups, measure how) {
    std::vector<std::string> parts;
    auto add = [&](const std::string& t) {
        if (std::find(parts.begin(), parts.end(), t) == parts.end()) parts.push_back(t);
    };
    for (const output_group& g : groups) {
        if (g.exact)
            add("exact");
        else if (how == measure::absolute)
            add("1 (absolute)");
        else
            add(g.width == 1 ? "\\|ref\\|" : "largest component");
    }
    std::string t;
    for (const auto& p : parts) t += (t.empty() ? "" : "; ") + p;
    return t;
}

/// K's row. `with_extra` false: the description's inputs only (brume-numerics --reduced, a
/// quick run; its figures are not the quoted ones). `extra_every` n > 1: every n-th extra
/// record only (the sanitizer build's lean run; figures at most the quoted ones).
template <class K>
kernel_report measure_kernel(const std::map<std::string, kernel_spec>& specs,
                             bool with_extra = true, std::size_t extra_every = 1) {
    namespace k = brume::kernel;
    static const kernel_spec no_spec{};
    const auto found = specs.find(K::name);
    const kernel_spec& spec = found == specs.end() ? no_spec : found->second;
    const k::description d = K::describe();

    const std::vector<record> described = description_records(d, K::name);
    output_kinds<float, media> probe(described.front());
    K::evaluate(probe);
    const std::vector<output_group> order = probe.groups;
    const std::vector<output_group> groups = regroup(order, spec, K::name);

    auto reference = [&](const record& r) {
        return spec.ref ? spec.ref(r) : k::evaluate<ld, K>(r, media{});
    };
    std::vector<std::vector<ld>> described_refs;
    for (const record& r : described) described_refs.push_back(reference(r));

    auto run = [&]<class F>(precision p) {
        recorder<F> rec(d, spec, groups);
        rec.kernel_order(order);
        for (std::size_t i = 0; i < described.size(); ++i)
            rec.sample(described[i], k::evaluate<F, K>(described[i], media{}), described_refs[i]);
        if (spec.extra && with_extra) {
            const std::vector<record> extra = spec.extra(p);
            for (std::size_t i = 0; i < extra.size(); i += std::max<std::size_t>(extra_every, 1)) {
                const record& r = extra[i];
                if (r.size() != k::record_floats(d))
                    throw std::logic_error(std::string(K::name) + ": an extra record has " +
                                           std::to_string(r.size()) + " values, the parameters " +
                                           std::to_string(k::record_floats(d)));
                rec.sample(r, k::evaluate<F, K>(r, media{}), reference(r));
            }
        }
        return rec.s;
    };

    kernel_report out;
    out.kernel = K::name;
    out.domain = spec.domain ? std::string("description ∪ ") + spec.domain : "description";
    out.stable_form = spec.stable_form;
    out.reference = spec.reference ? spec.reference : "the kernel in long double";
    out.relative_to = spec.relative_to ? spec.relative_to : relative_to_text(groups, spec.how);
    out.as_float = run.template operator()<float>(precision::single);
    out.as_double = run.template operator()<double>(precision::twice);
    return out;
}

/// Every kernel of brume::all_kernels, in its order (`with_extra`, `extra_every` as for
/// measure_kernel).
inline std::vector<kernel_report> measure_all(bool with_extra = true, std::size_t extra_every = 1) {
    const auto specs = kernel_specs();
    std::vector<kernel_report> out;
    brume::all_kernels::for_each(
        [&]<class K>() { out.push_back(measure_kernel<K>(specs, with_extra, extra_every)); });
    return out;
}

/// x rounded up to two significant digits, as text that strtod reads back as a value ≥ x
/// ("0" for 0, "inf" for non-finite). The doc quotes these, so it never understates.
inline std::string round_up(ld x) {
    if (x == 0) return "0";
    if (!std::isfinite(x)) return "inf";
    if (x < 1e4L && x == std::floor(x)) return std::to_string(static_cast<long>(x));  // ulp counts
    int e = int(std::floor(std::log10(x)));
    ld m = std::ceil(x / std::pow(ld(10), ld(e - 1)) * (1 - 1e-15L));  // 10 … 100
    if (m < 10) {
        m *= 10;
        --e;
    }
    if (m >= 100) {
        m = 10;
        ++e;
    }
    const int digits = int(m);
    char buf[32];
    if (e >= -4 && e <= 2) {
        // Plain decimal: the value is digits·10^(e−1).
        const ld v = ld(digits) * std::pow(ld(10), ld(e - 1));
        const int decimals = std::max(0, 1 - e);
        std::snprintf(buf, sizeof buf, "%.*Lf", decimals, v);
    } else {
        std::snprintf(buf, sizeof buf, "%d.%de%d", digits / 10, digits % 10, e);
    }
    return buf;
}

inline const char* table_header() {
    return "| kernel | domain sampled | stable form | long-double reference (same inputs) | error "
           "relative to | "
           "samples | float max rel | float max ulp | double max rel | double max ulp |\n"
           "|---|---|---|---|---|---:|---:|---:|---:|---:|\n";
}

inline std::string markdown_table(const std::vector<kernel_report>& rows) {
    std::string t = table_header();
    for (const kernel_report& r : rows) {
        t += "| `" + r.kernel + "` | " + r.domain + " | " + r.stable_form + " | " + r.reference +
             " | " + r.relative_to + " | " + std::to_string(r.as_float.samples) + " | " +
             round_up(r.as_float.max_rel) + " | " + round_up(r.as_float.max_ulp) + " | " +
             round_up(r.as_double.max_rel) + " | " + round_up(r.as_double.max_ulp) + " |\n";
    }
    return t;
}

// ---- docs/numerics.md, generated ---------------------------------------------------------------

inline constexpr const char* table_begin = "<!-- numerics-table:begin -->";
inline constexpr const char* table_end = "<!-- numerics-table:end -->";
inline constexpr const char* measured_prefix = "Measured (from the table): ";

/// The sentence that closes each kernel's section of docs/numerics.md: its row's figures.
inline std::string measured_sentence(const kernel_report& r) {
    return std::string(measured_prefix) + "float max rel " + round_up(r.as_float.max_rel) +
           ", max ulp " + round_up(r.as_float.max_ulp) + "; double max rel " +
           round_up(r.as_double.max_rel) + ", max ulp " + round_up(r.as_double.max_ulp) + ".";
}

/// `doc` (docs/numerics.md) with what the measurement `rows` makes of it: the table between
/// table_begin and table_end, and in each kernel's section (from "### `name`" to the next
/// heading) the line that starts with measured_prefix. Only these are generated; the prose is
/// the doc's. Throws std::runtime_error naming what is missing: a marker, a kernel's section,
/// or its measured line (once per section).
inline std::string updated_doc(const std::string& doc, const std::vector<kernel_report>& rows) {
    const std::size_t b = doc.find(table_begin), e = doc.find(table_end);
    if (b == std::string::npos || e == std::string::npos || e < b)
        throw std::runtime_error(std::string("the table markers ") + table_begin + " and " +
                                 table_end + " are missing or out of order");
    std::string out = doc.substr(0, b) + table_begin + "\n" + markdown_table(rows) + doc.substr(e);
    for (const kernel_report& r : rows) {
        const std::string heading = "\n### `" + r.kernel + "`\n";
        const std::size_t at = out.find(heading);
        if (at == std::string::npos)
            throw std::runtime_error("no section '### `" + r.kernel + "`'");
        const std::size_t next = out.find("\n#", at + heading.size());
        const std::size_t stop = next == std::string::npos ? out.size() : next;
        const std::size_t line = out.find(std::string("\n") + measured_prefix, at);
        if (line == std::string::npos || line >= stop)
            throw std::runtime_error("the section of `" + r.kernel + "` has no line starting '" +
                                     measured_prefix + "'");
        if (out.find(std::string("\n") + measured_prefix, line + 1) < stop)
            throw std::runtime_error("the section of `" + r.kernel + "` has two lines starting '" +
                                     measured_prefix + "'");
        const std::size_t line_end = out.find('\n', line + 1);
        out.replace(line + 1, (line_end == std::string::npos ? out.size() : line_end) - line - 1,
                    measured_sentence(r));
    }
    return out;
}

}  // namespace brume_numerics
