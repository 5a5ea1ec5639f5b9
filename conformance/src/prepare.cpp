// prepare.cpp - one kernel prepared: module, batch, native double reference, bounds (check.hpp).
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

}  // namespace brume::conformance
