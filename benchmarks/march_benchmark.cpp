// brume-bench-march - the march kernels against a hand-written loop of the same arithmetic.
//
//   brume-bench-march [--size=N] [Google Benchmark flags, e.g. --benchmark_repetitions=5]
//
// Renders an N × N image (default 128) of the renderer's default cloud scene with 64 primary
// and 8 shadow steps, single-threaded, through the kernels (brume::render_cloud_pixel, or
// camera_ray + march_density_box over a soft sphere) and through benchmarks/handwritten.hpp,
// in float and double. Prints Google Benchmark's table, then per case the ratio
// kernel CPU time / hand-written CPU time (goal ≤ 1.05; the median with repetitions) and whether the two images are identical bit
// for bit. Exit status 1 when an image differs.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "handwritten.hpp"

namespace {

int image_size = 128;

template <class F, bool Kernel>
void bm_render(benchmark::State& state, brume_bench::field f) {
    const brume::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    for (auto _ : state) {
        auto img = Kernel ? brume_bench::kernel_image<F>(scene, f, image_size, image_size)
                          : brume_bench::hand_image<F>(scene, f, image_size, image_size);
        benchmark::DoNotOptimize(img.data());
        benchmark::ClobberMemory();
    }
}

/// Remembers each benchmark's CPU time per iteration (the process's own time: steadier than
/// wall time on a shared machine).
class recording_reporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> seconds, median;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.error_occurred) continue;
            // With --benchmark_repetitions the median of the repetitions, else the one run.
            const std::string name = r.run_name.function_name;
            if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
                median[name] = r.GetAdjustedCPUTime() * 1e-3;  // kMillisecond
            else if (r.run_type == Run::RT_Iteration)
                seconds[name] = r.cpu_accumulated_time / static_cast<double>(r.iterations);
        }
        for (const auto& [name, t] : median) seconds[name] = t;
        ConsoleReporter::ReportRuns(runs);
    }
};

template <class F>
bool identical(brume_bench::field f) {
    const brume::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    const auto a = brume_bench::kernel_image<F>(scene, f, image_size, image_size);
    const auto b = brume_bench::hand_image<F>(scene, f, image_size, image_size);
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(F)) == 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> args;
    for (int k = 0; k < argc; ++k) {
        if (std::strncmp(argv[k], "--size=", 7) == 0) {
            image_size = std::atoi(argv[k] + 7);
            if (image_size < 1 || image_size > 4096) {
                std::fprintf(stderr, "brume-bench-march: --size must be in [1, 4096], got '%s'\n", argv[k] + 7);
                return 2;
            }
            continue;
        }
        args.push_back(argv[k]);
    }
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;

    using brume_bench::field;
    const char* fields[] = {"cloud", "sphere"};
    for (field f : {field::cloud, field::sphere}) {
        const std::string name = fields[static_cast<int>(f)];
        benchmark::RegisterBenchmark(("kernel/float/" + name).c_str(), bm_render<float, true>, f)->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("hand/float/" + name).c_str(), bm_render<float, false>, f)->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("kernel/double/" + name).c_str(), bm_render<double, true>, f)->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("hand/double/" + name).c_str(), bm_render<double, false>, f)->Unit(benchmark::kMillisecond);
    }
    recording_reporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();

    std::printf("\n%dx%d, 64 primary + 8 shadow steps, one thread%s\n", image_size, image_size,
#ifdef BRUME_NO_FORCE_INLINE
                ", built with BRUME_NO_FORCE_INLINE"
#else
                ""
#endif
    );
    std::printf("%-16s %12s %12s %8s  %s\n", "case", "kernel ms", "hand ms", "ratio", "images");
    bool all_identical = true;
    for (const char* type : {"float", "double"})
        for (field f : {field::cloud, field::sphere}) {
            const std::string key = std::string(type) + "/" + fields[static_cast<int>(f)];
            const bool same = std::strcmp(type, "float") == 0 ? identical<float>(f) : identical<double>(f);
            all_identical = all_identical && same;
            auto k = reporter.seconds.find("kernel/" + key), h = reporter.seconds.find("hand/" + key);
            if (k == reporter.seconds.end() || h == reporter.seconds.end()) {
                std::printf("%-16s %12s %12s %8s  %s\n", key.c_str(), "-", "-", "-", same ? "identical" : "DIFFER");
                continue;
            }
            std::printf("%-16s %12.2f %12.2f %8.3f  %s\n", key.c_str(), k->second * 1e3, h->second * 1e3,
                        k->second / h->second, same ? "identical" : "DIFFER");
        }
    return all_identical ? 0 : 1;
}
