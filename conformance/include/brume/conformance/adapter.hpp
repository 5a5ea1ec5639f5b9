// brume/conformance/adapter.hpp - how the conformance check evaluates one kernel natively and
// where its inputs come from.
//
// An adapter is made from a kernel's one description (brume/kernel.hpp): its parameters
// (domain, extreme values) flattened into the compute entry point's inputs
// (kernel::leaf_params: vecN as N floats, int/uint as a float holding the value, a struct as
// its fields), its cases, constrain and cost, and its generic evaluate, run on float, double
// and `bounded`. `args<F>` is the `a` that evaluate reads (kernel::args_base):
//
// `a.f()`, `a.i()`, `a.u()`, `a.v2()`, `a.v3()`, `a.v4()` read the next input as F, int_t<F>,
// uint_t<F>, vecN<F>, and kernel::read<S>(a) a described struct field by field;
// `a.external(ext::density{})` is the reference medium (reference_media.hpp, exactly as in
// the SPIR-V and fragment modules); `a.out(x)` appends an output (F, vecN<F>, bool_t<F> as
// 1/0, int_t<F>, uint_t<F>, a described struct's fields in order) in the order of the compute
// module's outputs (return value, then out parameters). There is nothing per kernel in
// conformance/: a kernel with a description is checked (docs/codegen.md, "Adding a kernel").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <brume/math.hpp>

#include <brume/codegen/reference_media.hpp>
#include <brume/kernel.hpp>

#include "bounded.hpp"

namespace brume::conformance {

// ---- Deterministic draws (brume/kernel.hpp) ------------------------------------------------

using kernel::rng;
using kernel::scalar_draw;
using kernel::vec3_draw;

// ---- Parameters ---------------------------------------------------------------------------

enum class value_kind { real, integer, unsigned_integer };

/// One kernel parameter, as the compute entry point reads it.
struct param {
    std::string name;  ///< must equal the kernel's parameter name (checked against the module)
    int width = 1;     ///< 1 for scalars, N for vecN
    value_kind kind = value_kind::real;
    std::function<std::vector<float>(rng&)> draw;  ///< a value within the kernel's domain
    std::vector<std::vector<float>> extremes;      ///< values every batch contains
};

// ---- Native evaluation --------------------------------------------------------------------

/// The inputs of one record, read in order as F, and the outputs appended in order.
template <class F>
class args : public kernel::args_base<args<F>> {
public:
    using scalar = F;
    using output = std::conditional_t<std::is_same_v<F, bounded>, bounded, double>;
    using kernel::args_base<args>::out;

    args(const float* in, std::size_t n) : in_(in), n_(n) {}

    F f() { return scalar_from(next()); }
    int_t<F> i() { return int_t<F>(static_cast<int>(next())); }
    uint_t<F> u() { return uint_t<F>(static_cast<std::uint32_t>(next())); }

    template <class Tag>
    auto external(Tag tag) const {
        return reference_media::externals::get<F>(tag);
    }

    void out(const F& x) { outputs.push_back(to_output(x)); }
    template <class B>
    requires std::is_same_v<B, bool_t<F>>
    void out(const B& b) {
        if constexpr (std::is_same_v<F, bounded>)
            outputs.push_back(bounded::make(b.v ? 1.0 : 0.0, b.certain ? 0.0 : 1.0));
        else
            outputs.push_back(b ? 1.0 : 0.0);
    }
    template <class I>
    requires(std::is_same_v<I, int_t<F>> || std::is_same_v<I, uint_t<F>>) void out(const I& k) {
        if constexpr (std::is_same_v<F, bounded>)
            outputs.push_back(bounded(k));  // float(k): the conversion's rounding
        else
            outputs.push_back(static_cast<double>(k));
    }

    std::size_t consumed() const { return at_; }
    std::vector<output> outputs;

private:
    float next() { return at_ < n_ ? in_[at_++] : (++at_, 0.0f); }
    static F scalar_from(float x) {
        if constexpr (std::is_same_v<F, bounded>)
            return bounded::input(x);
        else
            return static_cast<F>(x);
    }
    static output to_output(const F& x) {
        if constexpr (std::is_same_v<F, bounded>)
            return x;
        else
            return static_cast<double>(x);
    }
    const float* in_;
    std::size_t n_;
    std::size_t at_ = 0;
};

/// F of an args<F> (for callables inside a generic evaluate).
using kernel::scalar_of;

template <class F>
using evaluator = std::function<void(args<F>&)>;

struct adapter {
    std::string kernel;         ///< registry name
    std::vector<param> params;  ///< in the compute entry point's order
    /// Whole records (the extreme cases that involve several parameters together).
    std::vector<std::vector<float>> cases;
    /// Fix-up applied to drawn records (e.g. order box_min <= box_max); may be empty.
    std::function<void(std::vector<float>&)> constrain;
    /// Relative cost of one evaluation: the batch has max(n / cost, extremes) records.
    double cost = 1;
    evaluator<float> f32;
    evaluator<double> f64;
    evaluator<bounded> bound;
};

/// The adapter of described kernel K: its parameters, cases, constrain and cost, and its
/// evaluate as the three evaluators.
template <kernel::kernel_description K>
adapter make_adapter() {
    kernel::description d = K::describe();
    adapter a;
    a.kernel = K::name;
    for (kernel::param& p : kernel::leaf_params(d)) {
        param q;
        q.name = p.name;
        q.width = p.width();
        q.kind = p.type == kernel::value_type::integer            ? value_kind::integer
                 : p.type == kernel::value_type::unsigned_integer ? value_kind::unsigned_integer
                                                                  : value_kind::real;
        q.draw = std::move(p.draw);
        q.extremes = std::move(p.extremes);
        a.params.push_back(std::move(q));
    }
    a.cases = std::move(d.cases);
    a.constrain = std::move(d.constrain);
    a.cost = d.cost;
    a.f32 = [](args<float>& r) { K::evaluate(r); };
    a.f64 = [](args<double>& r) { K::evaluate(r); };
    a.bound = [](args<bounded>& r) { K::evaluate(r); };
    return a;
}

/// Every adapter: one per kernel of brume::all_kernels, in registry order.
const std::vector<adapter>& adapters();
const adapter* find_adapter(const std::vector<adapter>& list, const std::string& kernel);

/// Floats per record of an adapter's parameters.
std::size_t record_floats(const adapter& a);

// ---- Batches ------------------------------------------------------------------------------

struct batch {
    std::size_t n_in = 0;  ///< floats per record
    std::size_t records = 0;
    std::vector<float> inputs;  ///< records × n_in
    const float* record(std::size_t r) const { return inputs.data() + r * n_in; }
};

/// The batch of one kernel: its explicit cases, every parameter's extremes (the others drawn),
/// the product of the extremes of parameters with two or more when it has at most 512
/// combinations (the others drawn), then draws: up to n / cost records in all and at least
/// n / (4·cost). Deterministic for a given (adapter, n, seed).
batch make_batch(const adapter& a, std::size_t n, std::uint32_t seed);

}  // namespace brume::conformance
