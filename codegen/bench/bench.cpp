// brume_codegen_bench - how long the generator takes.
//
// Reports, separately: glslang's one-time process start-up; tracing and emitting the whole
// snippet library (median of repeated runs, each into a fresh module); validating it; and
// compiling + validating every kernel's SPIR-V module.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "brume/codegen/shader_tools.hpp"

using namespace brume::codegen;
using clock_type = std::chrono::steady_clock;

namespace {
double since(clock_type::time_point t0) {
    return std::chrono::duration<double>(clock_type::now() - t0).count();
}

template <class Fn>
double median_seconds(int runs, Fn&& fn) {
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = clock_type::now();
        fn();
        t.push_back(since(t0));
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 21;
    std::size_t bytes = 0, nodes = 0;
    const double first = median_seconds(1, [&] { bytes = build_library().glsl.size(); });
    const double trace_emit = median_seconds(runs, [&] {
        Library lib = build_library();
        bytes = lib.glsl.size();
        nodes = 0;
        for (const auto& f : lib.module->functions) nodes += f->nodes.size();
    });
    const double init = shader_tools::initialize();
    Library lib = build_library();
    const double validate = median_seconds(3, [&] {
        if (!validate_library(lib).ok) std::fprintf(stderr, "validation failed\n");
    });
    const double spirv = median_seconds(1, [&] { build_spirv({}); });

    std::printf("brume_codegen_bench (%zu kernels, %zu IR nodes, %zu bytes of GLSL)\n",
                kernels().size(), nodes, bytes);
    std::printf(
        "  trace + emit the snippet library : %8.2f ms  (median of %d; first run %.2f ms)\n",
        trace_emit * 1e3, runs, first * 1e3);
    std::printf(
        "  glslang start-up (once)          : %8.2f ms  (InitializeProcess + built-in tables)\n",
        init * 1e3);
    std::printf("  validate the library (ES + SPIR-V): %7.2f ms\n", validate * 1e3);
    std::printf("  all SPIR-V modules, linked        : %7.2f ms\n", spirv * 1e3);
    return 0;
}
