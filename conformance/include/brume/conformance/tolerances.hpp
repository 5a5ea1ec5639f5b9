// brume/conformance/tolerances.hpp - the precision rules of `brume check`; kernel tolerances.
//
// A backend passes a kernel when every output it computes lies within the error that a float32
// implementation conforming to the GPU precision rules may make, measured against the native
// double instantiation of the same kernel template:
//
//     |got − ref| ≤ bound,   bound = E_spec + |v − ref| + abs_floor(kernel).
//
//   E_spec   the worst-case error of the kernel's float32 evaluation when every operation is
//            allowed exactly the error the rules below permit. It is computed for each input by
//            running the kernel template itself on `bounded` (bounded.hpp): a real value plus
//            an error bound, propagated operation by operation with these rules. So the bound
//            is input-dependent (exp's 3 + 2|x| ulp grows with the argument, a division's
//            error is amplified by what is built on it, a 200-step march accumulates 200 steps
//            of rounding) and no per-kernel error formula is written by hand: the kernel's own
//            operation graph, the one the shaders run, decides.
//   |v − ref| the method difference: v is the kernel's float32 formulation (float constants and
//            table entries, 10 instead of 17 Taylor terms, FLT_MIN instead of DBL_MIN
//            thresholds: scalar_traits<bounded>::mantissa_bits is 24, as for the shaders)
//            evaluated in real (double) arithmetic, ref the native double kernel. It is the
//            part of the float error that no rounding rule covers (a float32 program cannot
//            hold c2 = 1.438776877e7 exactly) and is computed natively from the C++ template,
//            never from the generated code, so a code-generator or driver bug cannot widen it.
//   abs_floor a per-kernel absolute allowance (table below, with its justification).
//
// Sources of the rules (quoted where the values are defined below):
//   [VK]   Vulkan 1.3 specification, appendix "Vulkan Environment for SPIR-V", section
//          "Precision and Operation of SPIR-V Instructions" (tables "Precision of core SPIR-V
//          Instructions" and "Precision of GLSL.std.450 Instructions").
//   [ES]   The OpenGL ES Shading Language 3.00, §4.5.1 "Range and Precision" (highp), and §4.7
//          (invariance and the absence of a required evaluation order).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <brume/kernels.hpp>

namespace brume::conformance {

// ---- Per-operation rules (float32 / highp) -----------------------------------------------

struct precision_rules {
    /// a + b, a − b, a · b, conversions: "correctly rounded" [VK], [ES]. Vulkan defines it as
    /// the exact result if representable, otherwise EITHER neighbouring float (the rounding
    /// mode is "implementation specific"; [ES]: "the rounding mode cannot be set and is
    /// undefined"), so the error is below 1 ulp, not 1/2 ulp.
    static constexpr double correctly_rounded_ulp = 1.0;

    /// a / b and 1.0 / b: "2.5 ULP for |b| in the range [2^-126, 2^126]" [VK], [ES]. Outside
    /// that range no bound is given: `bounded` reports such a division as unbounded.
    static constexpr double division_ulp = 2.5;
    static constexpr double division_min_divisor = 1.1754943508222875e-38;  // 2^-126
    static constexpr double division_max_divisor = 8.507059173023462e37;    // 2^126

    /// exp(x), exp2(x): "3 + 2·|x| ULP" [VK], [ES] (x the float argument).
    static constexpr double exp_ulp_base = 3.0;
    static constexpr double exp_ulp_per_unit = 2.0;

    /// log(x), log2(x): "3 ULP outside the range [0.5, 2.0]. Absolute error < 2^-21 inside the
    /// range [0.5, 2.0]" [VK], [ES].
    static constexpr double log_ulp = 3.0;
    static constexpr double log_abs_in_unit_range = 4.76837158203125e-07;  // 2^-21

    /// inversesqrt(x): "2 ULP" [VK], [ES].
    static constexpr double inversesqrt_ulp = 2.0;
    /// sqrt(x): "inherited from 1.0 / inversesqrt()" [VK], [ES]: bounded.hpp evaluates it as a
    /// 2-ulp inversesqrt followed by a 2.5-ulp division (about 4.5 ulp at first order).
    /// pow(x, y): "inherited from exp2(y · log2(x))": evaluated as that composition.
    /// mix(x, y, a): "inherited from x · (1 − a) + y · a" [VK] (GLSL's definition [ES]).
    /// clamp, min, max, abs, floor, step, comparisons: exact ("correctly rounded" of an
    /// exactly representable result, "correct result" for comparisons).
    /// length, normalize, dot: inherited from sqrt(dot(x, x)), x · inversesqrt(dot(x, x)) and
    /// the sum of products [VK]; the code generator emits exactly these scalar operations.

    /// sin(x), cos(x): "absolute error ≤ 2^-11 inside the range [−π, π]" [VK]. [ES] gives the
    /// trigonometric functions no precision at all ("built-in functions not listed above ...
    /// have undefined precision. These include, for example, the trigonometric functions").
    /// ASSUMPTION (the only rule here not taken from a specification): 2^-11 absolute for any
    /// argument, on both backends. direction_from_cos_theta calls them on 2π(u − ½), which the
    /// upward rounding of float 2π puts an ulp or two beyond ±π at u near 0 and 1; `bounded`
    /// counts those calls (docs/conformance.md).
    static constexpr double sin_cos_abs = 4.8828125e-04;  // 2^-11

    /// Denormals: "any denormalized value input into a shader or potentially generated by any
    /// instruction ... may be flushed to zero" [VK]; [ES] lets highp subnormals be flushed too.
    /// A value whose magnitude may lie below FLT_MIN is therefore allowed an extra FLT_MIN of
    /// absolute error, at every operation and at every input.
    static constexpr double flush_threshold = 1.1754943508222875e-38;  // FLT_MIN

    /// Largest finite float. Where the permitted range of a result reaches beyond it, the
    /// result may be ±inf or ±FLT_MAX [VK] "ULP": `bounded` reports it as unbounded.
    static constexpr double float_max = 3.4028234663852886e38;
};

// What the rules do NOT allow, and why the check relies on it:
//  * Reassociation. [VK] "Evaluation of Expressions" lets an implementation "rearrange
//    floating-point operations using any of the mathematical properties governing the
//    expressions in precise arithmetic" unless NoContraction is used, and [ES] fixes no
//    evaluation order either. brume's kernels are written in cancellation-free forms (HG's
//    base, the series of one_minus_exp, the slab test) whose accuracy depends on the written
//    order, so the bound assumes that order. A driver that reassociates such an expression
//    fails the check: that is a finding, not a false alarm, and its fix is `precise` /
//    NoContraction on that expression in the code generator, never a wider tolerance.
//  * Contraction into fused multiply-adds IS covered: the bound is taken against the exact
//    value, and fma(a, b, c) has a smaller error than round(round(a·b) + c).

// ---- Per-kernel table ---------------------------------------------------------------------
//
// Each kernel's tolerance is part of its one description (brume/kernel.hpp, in the kernel's
// header, with the long-form justification in a comment beside it): abs_floor is added to
// every output's bound; `derivation` summarises, for the reader of the report, what the
// propagated bound amounts to for this kernel. Never raise a floor without writing the reason
// next to it.

struct kernel_tolerance {
    std::string kernel;
    double abs_floor;        ///< absolute allowance added to every output's bound
    std::string derivation;  ///< one line: how the rules apply to this kernel
};

/// FLT_MIN: any kernel result below it may be flushed to 0 by the final store or conversion
/// (the per-operation flush allowance covers arithmetic; this covers the kernel's interface).
inline constexpr double flush_floor = kernel::flush_floor;
static_assert(flush_floor == precision_rules::flush_threshold);

/// Every described kernel's tolerance, in registry order.
inline const std::vector<kernel_tolerance>& kernel_tolerances() {
    static const std::vector<kernel_tolerance> t = [] {
        std::vector<kernel_tolerance> v;
        all_kernels::for_each([&]<class K>() {
            const kernel::description d = K::describe();
            v.push_back(kernel_tolerance{K::name, d.tolerance.abs_floor, d.tolerance.derivation});
        });
        return v;
    }();
    return t;
}

inline const kernel_tolerance* find_tolerance(std::string_view kernel) {
    for (const kernel_tolerance& t : kernel_tolerances())
        if (t.kernel == kernel) return &t;
    return nullptr;
}

}  // namespace brume::conformance
