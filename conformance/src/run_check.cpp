// run_check.cpp - the whole check: devices, one row per kernel x backend (check.hpp).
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
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/library.hpp"
#include "brume/conformance/tolerances.hpp"
#include "check_detail.hpp"

namespace brume::conformance {

using namespace check_detail;

// ---- The whole check -----------------------------------------------------------------------

std::size_t check_result::passed() const {
    return static_cast<std::size_t>(std::count_if(
        rows.begin(), rows.end(), [](const check_row& r) { return r.status == row_status::pass; }));
}
std::size_t check_result::skipped() const {
    return static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const check_row& r) {
        return r.status == row_status::skipped;
    }));
}
std::size_t check_result::failed() const { return rows.size() - passed() - skipped(); }

int check_result::exit_code(bool skip_unavailable) const {
    if (usage_error) return exit_usage;
    if (failed() > 0) return exit_fail;
    if (any_unavailable) return skip_unavailable ? exit_skip : exit_fail;
    return exit_pass;
}

namespace {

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

    // GPU contexts, opened once by a gpu::session; `unavailable` skips that backend,
    // `not_found` is a usage error.
    gpu::session_options so;
    so.vulkan = o.vulkan;
    so.gles = o.gles;
    so.vulkan_device = o.vulkan_device;
    so.egl_platform = o.egl_platform;
    gpu::session gpus(so);
    gpu::vulkan_context* vk = gpus.vulkan();
    gpu::gles_context* gl = gpus.gles();
    for (const gpu::gpu_path p : {gpu::gpu_path::vulkan, gpu::gpu_path::gles}) {
        if (!gpus.asked(p)) continue;
        const std::string backend = gpu::path_name(p);
        const gpu::error* e = gpus.failure(p);
        if (!e) {
            res.devices[backend] = gpus.device_description(p);
        } else if (gpus.skipped(p)) {
            res.devices[backend] = std::string("unavailable: ") + e->what();
            res.any_unavailable = true;
        } else {
            res.devices[backend] = std::string("error: ") + e->what();
            // A device or platform asked for by name that is missing or malformed is the
            // caller's mistake (exit 2), never a skip; any other failure fails the backend.
            if (e->error_kind() == gpu::error::kind::not_found ||
                e->error_kind() == gpu::error::kind::invalid_argument) {
                res.usage_error = true;
                res.usage_message = e->what();
            }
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
                r.status = row_status::not_checked;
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
                r.status = row_status::error;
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
                        r.status = res.devices["vulkan"].rfind("unavailable", 0) == 0
                                       ? row_status::skipped
                                       : row_status::error;
                        r.note = res.devices["vulkan"];
                        res.rows.push_back(std::move(r));
                        continue;
                    }
                    got = run_vulkan(*vk, k);
                } else {
                    if (!gl) {
                        r.status = res.devices["gles"].rfind("unavailable", 0) == 0
                                       ? row_status::skipped
                                       : row_status::error;
                        r.note = res.devices["gles"];
                        res.rows.push_back(std::move(r));
                        continue;
                    }
                    got = run_gles(*gl, k);
                }
                r.stats = judge(k, got);
                r.status = r.stats.pass() ? row_status::pass : row_status::fail;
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
                r.status = row_status::error;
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

}  // namespace brume::conformance
