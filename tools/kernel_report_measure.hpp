// kernel_report_measure.hpp - the measurements of `brume report --kernels` that are templates
// over a kernel description (brume/kernel.hpp), so that tests can run them on descriptions of
// their own (a deliberately broken variant).
//
//   approximation_error<V, E>   V in float against E in long double on the same records: the
//                               error a cheaper variant V makes in place of the exact kernel E.
//   native_ns_per_call<K>       K's native float cost: a chain of calls over a batch.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <brume/codegen/reference_media.hpp>
#include <brume/kernels.hpp>

#include <brume/conformance/numerics.hpp>

namespace brume::tools::kernel_cost {

using record = brume_numerics::record;
using ld = long double;

struct approximation {
    double max_error = 0;  ///< relative (to the largest reference component) or absolute
    long samples = 0;
    std::string worst;  ///< the inputs of the worst sample
};

/// V in float on each record against E in long double on exact(record) (the record itself
/// when `exact` is empty): max over records of max_i |v_i − e_i| / max(max_j |e_j|, FLT_MIN)
/// (relative) or max_i |v_i − e_i| (absolute). Non-finite results count as infinite error.
/// The same against `reference(record)`, the long-double outputs of the kernel `exact_name`
/// (a kernel chosen at run time: a variant's stands_in_for).
template <class V, class ExtV = brume::reference_media::externals>
approximation approximation_error_of(const std::vector<record>& records, bool absolute,
                                     const std::string& exact_name,
                                     const std::function<std::vector<ld>(const record&)>& reference,
                                     const ExtV& ext_v = ExtV{}) {
    approximation a;
    const brume::kernel::description d = V::describe();
    for (const record& r : records) {
        const std::vector<ld> got = brume::kernel::evaluate<float, V>(r, ext_v);
        const std::vector<ld> ref = reference(r);
        if (got.size() != ref.size())
            throw std::logic_error(std::string(V::name) + " writes " + std::to_string(got.size()) +
                                   " outputs, " + exact_name + " " + std::to_string(ref.size()));
        ld scale = ld(std::numeric_limits<float>::min());
        for (ld x : ref) scale = std::max(scale, std::fabs(x));
        double err = 0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            const ld e = std::fabs(got[i] - ref[i]);
            const double v = std::isfinite(double(e)) ? double(absolute ? e : e / scale)
                                                      : std::numeric_limits<double>::infinity();
            err = std::max(err, v);
        }
        ++a.samples;
        if (err > a.max_error || (a.samples == 1 && err == 0)) {
            a.max_error = std::max(a.max_error, err);
            a.worst = brume_numerics::show_record<float>(d, r);
        }
    }
    return a;
}

/// The external functions of V and of E are `ext_v` and `ext_e`.
template <class V, class E, class ExtV = brume::reference_media::externals,
          class ExtE = brume::reference_media::externals>
approximation approximation_error(const std::vector<record>& records, bool absolute,
                                  const std::function<record(const record&)>& exact = {},
                                  const ExtV& ext_v = ExtV{}, const ExtE& ext_e = ExtE{}) {
    return approximation_error_of<V, ExtV>(
        records, absolute, E::name,
        [&](const record& r) {
            return brume::kernel::evaluate<ld, E>(exact ? exact(r) : r, ext_e);
        },
        ext_v);
}

/// The argument reader of the cost loop: inputs read as F from one record of floats, the
/// first one moved by the previous call's outputs as the generator's cost modules do
/// (codegen::build_cost_module: + clamp(s, −1, 1)·2^−100 for a real, + clamp(s, 0, 1) for an
/// integer), outputs summed into `sum`: each call depends on the one before.
template <class F, class Ext>
class chain_args : public brume::kernel::args_base<chain_args<F, Ext>> {
public:
    using scalar = F;
    using brume::kernel::args_base<chain_args>::out;

    chain_args(const float* in, F previous) : in_(in), previous_(previous) {}

    F f() {
        F x = F(in_[at_++]);
        if (at_ == 1) x = x + std::clamp(previous_, F(-1), F(1)) * F(0x1p-100);
        return x;
    }
    int i() {
        int x = int(in_[at_++]);
        if (at_ == 1) x += int(std::clamp(previous_, F(0), F(1)));
        return x;
    }
    std::uint32_t u() {
        auto x = std::uint32_t(in_[at_++]);
        if (at_ == 1) x += std::uint32_t(std::clamp(previous_, F(0), F(1)));
        return x;
    }
    template <class Tag>
    auto external(Tag tag) const {
        return Ext::template get<F>(tag);
    }
    void out(F x) { sum += x; }
    void out(bool b) { sum += b ? F(1) : F(0); }
    void out(int x) { sum += F(x); }
    void out(std::uint32_t x) { sum += F(x); }

    F sum = 0;

private:
    const float* in_;
    F previous_;
    std::size_t at_ = 0;
};

/// Keeps the chain's last value alive.
inline volatile float sink = 0;

struct cost_settings {
    double seconds_per_repeat = 2e-3;  ///< each timed pass lasts about this long
    int repeats = 9;                   ///< median of this many passes
};

/// Median seconds per call of `eval(args)` over calls cycling through the records, each call
/// fed the previous one's output sum (chain_args).
template <class Eval>
double median_seconds_per_call(const std::vector<float>& inputs, std::size_t n_in,
                               const cost_settings& s, Eval&& eval) {
    using clock = std::chrono::steady_clock;
    const std::size_t records = n_in == 0 ? 1 : inputs.size() / n_in;
    static const float none = 0;
    auto pass = [&](std::size_t calls) {
        float previous = 0;
        const auto t0 = clock::now();
        for (std::size_t c = 0, r = 0; c < calls; ++c, r = r + 1 == records ? 0 : r + 1) {
            chain_args<float, brume::reference_media::externals> a(
                n_in == 0 ? &none : inputs.data() + r * n_in, previous);
            eval(a);
            previous = a.sum;
        }
        const double t = std::chrono::duration<double>(clock::now() - t0).count();
        sink = previous;
        return t;
    };
    std::size_t calls = 16;
    for (double t = pass(calls); t < s.seconds_per_repeat / 4 && calls < (std::size_t(1) << 26);
         t = pass(calls))
        calls *= 4;
    std::vector<double> per_call;
    for (int k = 0; k < s.repeats; ++k) per_call.push_back(pass(calls) / double(calls));
    std::nth_element(per_call.begin(), per_call.begin() + per_call.size() / 2, per_call.end());
    return per_call[per_call.size() / 2];
}

/// K's native float cost in ns per call: the median pass of chained calls (above) over the
/// records (n_in floats each), minus the same loop reading every input and summing them
/// without the kernel (the empty-kernel baseline); never below 0.
template <class K>
double native_ns_per_call(const std::vector<float>& inputs, std::size_t n_in,
                          const cost_settings& s) {
    const double kernel = median_seconds_per_call(inputs, n_in, s, [](auto& a) { K::evaluate(a); });
    const double empty = median_seconds_per_call(inputs, n_in, s, [n_in](auto& a) {
        for (std::size_t k = 0; k < n_in; ++k) a.out(a.f());
    });
    return std::max(0.0, (kernel - empty) * 1e9);
}

}  // namespace brume::tools::kernel_cost
