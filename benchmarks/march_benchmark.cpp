// brume-bench-march - the march kernels against a hand-written loop of the same arithmetic.
//
//   brume-bench-march [--size=N] [Google Benchmark flags, e.g. --benchmark_repetitions=5]
//   brume-bench-march [--size=N] --once=PATH/TYPE/FIELD     e.g. --once=kernel/float/sphere
//
// Renders an N × N image (default 128) of the cloud of examples/scenes/noise.json with 64
// primary and 8 shadow steps, single-threaded, through the kernels (camera_ray, then
// march_density_box of cloud_density or of a soft sphere) and through benchmarks/handwritten.hpp
// (as compiled by default, "hand", and with everything inlined, "hand-flat"), in float and
// double. Prints Google Benchmark's table, then per case the ratios kernel CPU time /
// hand-written CPU time (goal ≤ 1.05; medians with repetitions) and whether the images are
// identical bit for bit. Exit status 1 when an image differs.
// --once renders one image (PATH kernel, hand or hand-flat) in the function render_once and
// exits, for instruction counts that do not depend on the machine's load:
//   valgrind --tool=callgrind --toggle-collect='*render_once*' brume-bench-march --once=...
// --paired=N also renders each case's three images in turn N times (the order rotating) and
// prints the median, min and max of the per-turn ratios, and the ratios of each path's
// fastest time: on a machine shared with other work the load changes little within a turn,
// and the fastest time is the least disturbed, so both scatter less than the table's ratios
// of medians (add --benchmark_filter=NONE for the paired ratios alone).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "handwritten.hpp"

namespace {

int image_size = 128;

enum class path { kernel, hand, hand_flat };
const char* const path_names[] = {"kernel", "hand", "hand-flat"};

template <class F>
brume_bench::image<F> image_of(path p, const brume_bench::cloud_scene<F>& scene,
                               brume_bench::field f) {
    if (p == path::kernel) return brume_bench::kernel_image<F>(scene, f, image_size, image_size);
    return brume_bench::hand_image<F>(scene, f, image_size, image_size, p == path::hand_flat);
}

template <class F>
void bm_render(benchmark::State& state, path p, brume_bench::field f) {
    const brume_bench::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    for (auto _ : state) {
        auto img = image_of<F>(p, scene, f);
        benchmark::DoNotOptimize(img.data());
        benchmark::ClobberMemory();
    }
}

/// One image, for callgrind's --toggle-collect (not inlined, so that it keeps its name).
template <class F>
[[gnu::noinline]] double render_once(path p, brume_bench::field f) {
    const brume_bench::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    const auto img = image_of<F>(p, scene, f);
    double sum = 0;
    for (F v : img) sum += double(v);
    return sum;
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

/// Whether both hand-written images equal the kernels' bit for bit.
template <class F>
bool identical(brume_bench::field f) {
    const brume_bench::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    const auto a = image_of<F>(path::kernel, scene, f);
    for (path p : {path::hand, path::hand_flat}) {
        const auto b = image_of<F>(p, scene, f);
        if (a.size() != b.size() || std::memcmp(a.data(), b.data(), a.size() * sizeof(F)) != 0)
            return false;
    }
    return true;
}

/// --paired=N: per case, N turns of the three paths, each timed in process CPU time.
template <class F>
void print_paired(brume_bench::field f, int turns, const std::string& key) {
    const brume_bench::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    std::vector<double> to_hand, to_flat;
    double fastest[3] = {1e300, 1e300, 1e300};
    for (int turn = 0; turn < turns; ++turn) {
        double seconds[3] = {};
        for (int k = 0; k < 3; ++k) {
            const int p = (turn + k) % 3;
            const std::clock_t start = std::clock();
            const auto img = image_of<F>(path(p), scene, f);
            benchmark::DoNotOptimize(img.data());
            seconds[p] = double(std::clock() - start) / CLOCKS_PER_SEC;
            fastest[p] = std::min(fastest[p], seconds[p]);
        }
        to_hand.push_back(seconds[0] / seconds[1]);
        to_flat.push_back(seconds[0] / seconds[2]);
    }
    std::printf("%-16s", key.c_str());
    for (std::vector<double>* r : {&to_hand, &to_flat}) {
        std::sort(r->begin(), r->end());
        std::printf("   %6.3f (%5.3f-%5.3f)", (*r)[r->size() / 2], r->front(), r->back());
    }
    std::printf("   %7.3f %7.3f\n", fastest[0] / fastest[1], fastest[0] / fastest[2]);
}

/// --once=PATH/TYPE/FIELD: renders that image once; exit status 2 on a bad value.
int run_once(const std::string& spec) {
    const std::string usage =
        "kernel|hand|hand-flat / float|double / cloud|sphere, e.g. kernel/float/sphere";
    const std::size_t a = spec.find('/'), b = a == std::string::npos ? a : spec.find('/', a + 1);
    if (b == std::string::npos) {
        std::fprintf(stderr, "brume-bench-march: --once must be PATH/TYPE/FIELD (%s), got '%s'\n",
                     usage.c_str(), spec.c_str());
        return 2;
    }
    const std::string p = spec.substr(0, a), type = spec.substr(a + 1, b - a - 1),
                      field = spec.substr(b + 1);
    int pi = -1;
    for (int k = 0; k < 3; ++k)
        if (p == path_names[k]) pi = k;
    if (pi < 0 || (type != "float" && type != "double") ||
        (field != "cloud" && field != "sphere")) {
        std::fprintf(stderr, "brume-bench-march: --once: unknown case '%s'; allowed: %s\n",
                     spec.c_str(), usage.c_str());
        return 2;
    }
    const auto f = field == "cloud" ? brume_bench::field::cloud : brume_bench::field::sphere;
    const double sum =
        type == "float" ? render_once<float>(path(pi), f) : render_once<double>(path(pi), f);
    std::printf("%s %dx%d: sum of the image %.17g\n", spec.c_str(), image_size, image_size, sum);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> args;
    const char* once = nullptr;
    int paired_turns = 0;
    for (int k = 0; k < argc; ++k) {
        if (std::strncmp(argv[k], "--paired=", 9) == 0) {
            paired_turns = std::atoi(argv[k] + 9);
            if (paired_turns < 1 || paired_turns > 10000) {
                std::fprintf(stderr,
                             "brume-bench-march: --paired must be in [1, 10000], got '%s'\n",
                             argv[k] + 9);
                return 2;
            }
            continue;
        }
        if (std::strncmp(argv[k], "--once=", 7) == 0) {
            once = argv[k] + 7;
            continue;
        }
        if (std::strncmp(argv[k], "--size=", 7) == 0) {
            image_size = std::atoi(argv[k] + 7);
            if (image_size < 1 || image_size > 4096) {
                std::fprintf(stderr, "brume-bench-march: --size must be in [1, 4096], got '%s'\n",
                             argv[k] + 7);
                return 2;
            }
            continue;
        }
        args.push_back(argv[k]);
    }
    if (once) return run_once(once);
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;

    using brume_bench::field;
    const char* fields[] = {"cloud", "sphere"};
    for (field f : {field::cloud, field::sphere}) {
        const std::string name = fields[static_cast<int>(f)];
        for (const char* type : {"float", "double"})
            for (path p : {path::kernel, path::hand, path::hand_flat}) {
                const std::string bm =
                    std::string(path_names[static_cast<int>(p)]) + "/" + type + "/" + name;
                if (std::strcmp(type, "float") == 0)
                    benchmark::RegisterBenchmark(bm.c_str(), bm_render<float>, p, f)
                        ->Unit(benchmark::kMillisecond);
                else
                    benchmark::RegisterBenchmark(bm.c_str(), bm_render<double>, p, f)
                        ->Unit(benchmark::kMillisecond);
            }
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
    std::printf("%-16s %10s %10s %8s %14s %8s  %s\n", "case", "kernel ms", "hand ms", "ratio",
                "hand-flat ms", "ratio", "images");
    bool all_identical = true;
    for (const char* type : {"float", "double"})
        for (field f : {field::cloud, field::sphere}) {
            const std::string key = std::string(type) + "/" + fields[static_cast<int>(f)];
            const bool same =
                std::strcmp(type, "float") == 0 ? identical<float>(f) : identical<double>(f);
            all_identical = all_identical && same;
            const auto k = reporter.seconds.find("kernel/" + key),
                       h = reporter.seconds.find("hand/" + key),
                       hf = reporter.seconds.find("hand-flat/" + key),
                       none = reporter.seconds.end();
            std::printf("%-16s", key.c_str());
            if (k == none)
                std::printf(" %10s", "-");
            else
                std::printf(" %10.2f", k->second * 1e3);
            for (auto base : {h, hf}) {
                const int width = base == h ? 10 : 14;
                if (base == none)
                    std::printf(" %*s %8s", width, "-", "-");
                else if (k == none)
                    std::printf(" %*.2f %8s", width, base->second * 1e3, "-");
                else
                    std::printf(" %*.2f %8.3f", width, base->second * 1e3,
                                k->second / base->second);
            }
            std::printf("  %s\n", same ? "identical" : "DIFFER");
        }
    if (paired_turns > 0) {
        std::printf(
            "\npaired, %d turns: kernel / hand and kernel / hand-flat CPU time, per turn: median "
            "(min-max); of the fastest turns\n",
            paired_turns);
        for (const char* type : {"float", "double"})
            for (field f : {field::cloud, field::sphere}) {
                const std::string key = std::string(type) + "/" + fields[static_cast<int>(f)];
                if (std::strcmp(type, "float") == 0)
                    print_paired<float>(f, paired_turns, key);
                else
                    print_paired<double>(f, paired_turns, key);
            }
    }
    return all_identical ? 0 : 1;
}
