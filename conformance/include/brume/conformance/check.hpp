// brume/conformance/check.hpp - kernel conformance: every public kernel on one batch of inputs,
// natively in double (the reference) and float, on Vulkan (SPIR-V compute) and on GLES (GLSL
// ES 3.00 fragment shaders), judged against the GPU precision rules (tolerances.hpp).
//
//     brume::conformance::check_options o;           // all kernels, all backends
//     brume::conformance::check_result r = brume::conformance::run_check(o);
//     brume::conformance::print_report(r, std::cout);
//     return r.exit_code();
//
// The shaders are generated in-process from the current kernels (codegen::build_kernel_module),
// never read from shaders/, and bound as their interfaces (codegen::ShaderInterface) say. docs/conformance.md explains the
// error measures and the tolerances.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapter.hpp"
#include "bounded.hpp"
#include "brume/codegen/generate.hpp"

namespace brume::gpu {
class vulkan_context;
class gles_context;
struct compute_stats;
struct fragment_stats;
}  // namespace brume::gpu

namespace brume::conformance {

inline constexpr int exit_pass = 0;
inline constexpr int exit_fail = 1;   ///< a kernel left its tolerance, was NOT CHECKED or errored
inline constexpr int exit_usage = 2;  ///< bad arguments, unwritable CSV, unknown device request
inline constexpr int exit_skip = 77;  ///< --skip-unavailable and a GPU backend has no device

// ---- Error measures (measures.cpp) --------------------------------------------------------

/// Distance in float ulps between `got` and `ref` rounded to float, counted in the
/// flush-to-zero float format (every |x| < FLT_MIN counts as 0, as GPUs may flush them);
/// ±0 are equal, equal infinities are 0 apart, a NaN is infinitely far.
double ulp_distance(double got, double ref);

/// `bound` expressed in ulps of the float nearest `ref` (its binade's ulp, FLT_MIN's below).
double in_ulps(double bound, double ref);

/// The relative error floor of one output: relative errors are |got − ref| / max(|ref|, floor)
/// with floor = 1e-6 × the largest |ref| of that output over the batch (at least FLT_MIN), so
/// that results near 0 (a transmittance of 1e-30) do not dominate the relative column.
inline constexpr double relative_floor_scale = 1e-6;

// ---- One kernel, prepared -------------------------------------------------------------------

/// Why an input's output is not judged.
enum class not_judged {
    ambiguous,  ///< a structural decision (loop exit, table index) the rules leave open
    unbounded,  ///< the rules give no bound (division by a divisor outside [2^-126, 2^126]...)
    reference_range,  ///< the double reference is NaN or beyond FLT_MAX: no float can match it
};
const char* to_string(not_judged w);

/// The reference side of one kernel's check: the batch, the native double outputs, the bound
/// of each output and whether it is judged.
struct prepared_kernel {
    const adapter* source = nullptr;
    codegen::KernelModule module;  ///< SPIR-V, ES fragment shader and their interfaces
    batch inputs;
    std::size_t n_out = 0;
    std::vector<double> reference;       ///< native double, records × n_out
    std::vector<double> bound;           ///< allowed |got − reference|, records × n_out
    std::vector<double> spec_bound;      ///< E_spec part of `bound` (bounded::e)
    std::vector<std::int8_t> judged;     ///< -1 judged, else a not_judged value, records × n_out
    std::vector<std::string> ambiguity;  ///< per record: the first ambiguous decision, or ""
    std::vector<std::string> unbounded;  ///< per record: operations whose rule gave no bound
    int trig_outside_pi = 0;             ///< sin/cos calls outside [−π, π] over the batch
    double abs_floor = 0;
};

/// Traces and compiles the kernel, checks that the adapter matches the module's interface
/// (parameter names, widths, int-ness, output count), builds the batch and evaluates the
/// reference and the bounds. Throws std::runtime_error (or codegen::Error) on a mismatch.
prepared_kernel prepare_kernel(const adapter& a, std::size_t batch_size, std::uint32_t seed);

/// Outputs of a backend: records × n_out values (floats widened to double).
std::vector<double> run_native_float(const prepared_kernel& k);
std::vector<double> run_native_double(const prepared_kernel& k);
/// Runs `spirv` (default: the kernel's module) with entry point `entry` (default: the kernel);
/// `stats`, when not null, receives the run's timings.
std::vector<double> run_vulkan(gpu::vulkan_context& vk, const prepared_kernel& k,
                               const std::vector<std::uint32_t>* spirv = nullptr,
                               const std::string& entry = "", gpu::compute_stats* stats = nullptr);
/// Runs `source` (default: the kernel's ES fragment shader; another text must have the same
/// interface) over the batch, one pixel per record, inputs in the interface's textures, every
/// output group in its own render target, all in one draw.
std::vector<double> run_gles(gpu::gles_context& gl, const prepared_kernel& k,
                             const std::string* source = nullptr,
                             gpu::fragment_stats* stats = nullptr);

/// The statistics of one backend on one kernel.
struct judgement {
    std::size_t samples = 0;  ///< outputs (records × n_out)
    std::size_t judged = 0;
    std::map<std::string, std::size_t> not_judged_counts;  ///< reason -> outputs
    std::size_t failures = 0;                              ///< judged outputs beyond their bound
    double max_abs = 0, max_rel = 0, max_ulp = 0;
    double worst_ratio = 0;       ///< max |got − ref| / bound over judged outputs
    double tol_ulp_at_worst = 0;  ///< that output's bound, in ulps of its reference
    std::size_t worst_record = 0, worst_output = 0;
    double worst_got = 0, worst_ref = 0, worst_bound = 0;
    bool pass() const { return failures == 0 && judged > 0; }
};
judgement judge(const prepared_kernel& k, const std::vector<double>& got);

/// "origin=(0, 0, -3) direction=... -> got ..., ref ..., bound ..." for the report.
std::string describe_worst(const prepared_kernel& k, const judgement& j);
/// "cos_theta=1 g=0.9999" for record r.
std::string describe_inputs(const prepared_kernel& k, std::size_t r);
/// Lines describing the inputs that are not judged (reasons, counts, the first few records).
std::vector<std::string> not_judged_notes(const prepared_kernel& k, std::size_t examples);

// ---- The whole check ----------------------------------------------------------------------

struct check_options {
    std::vector<std::string> kernels;  ///< empty: every kernel of the registry
    bool native = true, vulkan = true, gles = true;
    std::size_t batch = 1024;  ///< records per kernel (divided by an adapter's cost)
    std::uint32_t seed = 1;
    std::string
        vulkan_device;         ///< as gpu::vulkan_options::device ("" = BRUME_VULKAN_DEVICE / auto)
    std::string egl_platform;  ///< as gpu::gles_options::platform ("" = BRUME_EGL_PLATFORM / auto)
    bool verbose = false;      ///< worst input of every row, not only of failures
    /// The adapters to use (default: adapters()). Tests pass a reduced list to see NOT CHECKED.
    const std::vector<adapter>* adapter_list = nullptr;
};

/// The outcome of one kernel on one backend.
enum class row_status {
    pass,         ///< every judged output within its bound
    fail,         ///< an output beyond its bound, or none could be judged
    not_checked,  ///< no adapter or no tolerance entry: counts as a failure
    skipped,      ///< the backend has no device (with --skip-unavailable: exit 77)
    error,        ///< preparation or the backend threw
};
/// "PASS", "FAIL", "NOT CHECKED", "SKIPPED", "ERROR": the table's and the CSV's words.
const char* to_string(row_status s);

struct check_row {
    std::string kernel;
    std::string backend;  ///< "native-f32", "vulkan", "gles"
    std::string device;
    row_status status = row_status::error;
    judgement stats;
    std::string tolerance;  ///< summary of the kernel's tolerance entry
    std::string note;       ///< worst input, reason, error message
};

struct check_result {
    std::vector<check_row> rows;
    /// backend -> device description, or "unavailable: <reason>"
    std::map<std::string, std::string> devices;
    /// kernel -> inputs not judged (and why), sin/cos outside [−π, π]: the same for every backend
    std::vector<std::pair<std::string, std::string>> kernel_notes;
    bool any_unavailable = false;
    bool usage_error = false;  ///< a requested device/platform does not exist (not_found)
    std::string usage_message;
    std::size_t passed() const;
    std::size_t failed() const;  ///< FAIL, NOT CHECKED, ERROR
    std::size_t skipped() const;
    /// exit_pass, exit_fail, exit_usage, or exit_skip (only with skip_unavailable).
    int exit_code(bool skip_unavailable) const;
};

/// Runs the check; `progress` (may be null) gets one line per kernel as it goes.
check_result run_check(const check_options& options, std::ostream* progress = nullptr);

/// The table, notes (worst inputs, inputs not judged), devices, the lines `before_summary`,
/// and last, alone on its line, "N passed, M failed".
void print_report(const check_result& r, std::ostream& out,
                  const std::vector<std::string>& before_summary = {});

/// One CSV row per kernel × backend, with a header line.
std::string to_csv(const check_result& r);

}  // namespace brume::conformance
