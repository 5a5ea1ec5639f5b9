// measures.cpp - error measures and the judgement of one backend's outputs (check.hpp).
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
#include "check_detail.hpp"

namespace brume::conformance {

using namespace check_detail;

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

const char* to_string(row_status s) {
    switch (s) {
        case row_status::pass:
            return "PASS";
        case row_status::fail:
            return "FAIL";
        case row_status::not_checked:
            return "NOT CHECKED";
        case row_status::skipped:
            return "SKIPPED";
        case row_status::error:
            return "ERROR";
    }
    return "?";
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
            name = p.name + (p.shape.width > 1 ? std::string(".") + "xyzw"[c] : std::string());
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

}  // namespace brume::conformance
