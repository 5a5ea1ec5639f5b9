// kernel_report.hpp - `brume report --kernels`: every kernel's float error and cost, and the
// cheaper variants' error against the kernel they stand in for (docs/report.md, "Kernel report").
//
// Errors come from the numerics measurement (brume/conformance/numerics.hpp, the one behind
// docs/numerics.md); a variant's error against its exact kernel is the variant in float on the
// same inputs against the exact kernel in long double (kernel_report_measure.hpp). Costs are ns
// per call natively and per invocation on Vulkan and GLES, from the conformance batch of each
// kernel and the generator's cost modules (codegen::build_cost_module).
#pragma once

#include <iosfwd>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace brume::tools {

struct kernel_report_options {
    bool native = true, vulkan = true, gles = true;  ///< the cost columns to measure
    /// Few samples and repeats (CI): the error columns use the description's inputs only
    /// (brume-numerics --reduced), the costs a few short repeats. Not the documented figures.
    bool quick = false;
    std::string csv;                   ///< also write the CSV here ("-": standard output); "" none
    std::vector<std::string> kernels;  ///< only these kernels (and their variants); empty: all
};

inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

struct kernel_report_row {
    std::string kernel;   ///< the library kernel (codegen::kernels() name)
    std::string variant;  ///< "" for the kernel as listed; "steps = 4", "entries = 64", ...
    long samples = 0;     ///< inputs of the float error measurement (0: not measured)
    double float_max_rel = not_measured, float_max_ulp = not_measured;  ///< vs long double
    std::string exact;    ///< what the variant stands in for ("" for plain kernels)
    std::string measure;  ///< "rel" or "abs": how the error against `exact` is measured
    double exact_error = not_measured;  ///< max error against `exact` in long double
    long exact_samples = 0;
    double native_ns = not_measured, vulkan_ns = not_measured, gles_ns = not_measured;
    /// The GPU costs' noise in ns per invocation: the median absolute deviations of the two
    /// sets of timings summed, over C x invocations, and never below the timer's resolution.
    double vulkan_noise_ns = not_measured, gles_noise_ns = not_measured;
};

struct kernel_report {
    std::vector<kernel_report_row> rows;
    std::map<std::string, std::string> devices;  ///< backend -> device, or "unavailable: ..."
    /// GPU backend -> how its runs were timed: "timestamp" (Vulkan timestamp queries around the
    /// dispatch), "timer_query" (GLES GL_TIME_ELAPSED_EXT) or "wall" (Vulkan vkQueueSubmit to
    /// its fence; GLES the draw call to glFinish); "+"-joined when the runs differed.
    std::map<std::string, std::string> timing;
};

/// Measures the report; `progress` (may be null) gets a line per kernel. Throws on errors.
kernel_report measure_kernel_report(const kernel_report_options& o, std::ostream* progress);

/// The table printed on standard output, with the devices and the method below it.
std::string kernel_report_table(const kernel_report& r);
/// One CSV line per row, with a header line; unmeasured cells are empty.
std::string kernel_report_csv(const kernel_report& r);

/// The command: table on stdout, CSV (atomically) when asked. 0 on success, 2 for an
/// unknown kernel or an unwritable CSV (both checked before measuring: no partial file).
int run_kernel_report(const kernel_report_options& o);

}  // namespace brume::tools
