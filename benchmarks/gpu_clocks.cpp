// brume-bench-gpu-clocks: do the GPU clocks brume times with follow the work? Runs a shader
// of `rounds` dependent integer steps per invocation (tests/runtime/spin.comp and its GLES
// fragment twin, spin_frag.hpp) at 2000 and 16000 rounds, eight times the work, and prints the
// ratio of the fastest of 5 runs for each clock: Vulkan timestamps around the dispatch and the submit to
// fence wall time, the GLES timer query and the wall time to glFinish. A clock that follows the
// work prints about 8 (less where fixed costs are a part). A benchmark, not a test: other work
// on the machine changes the figures; the tests hold only what does not depend on load.
// Exit status 77 when neither GPU path has a device.
#include <brume/gpu/gles.hpp>
#include <brume/gpu/session.hpp>
#include <brume/gpu/vulkan.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "spin_frag.hpp"  // tests/runtime
#include "spirv/spin.spv.h"

namespace gpu = brume::gpu;

namespace {

/// Fastest dispatch (timestamps) and submit-to-fence seconds of 5 runs after a warm-up.
std::array<double, 2> vulkan_seconds(gpu::vulkan_context& vk, std::uint32_t rounds) {
    std::vector<std::uint32_t> out(4096);
    gpu::compute_job job;
    job.spirv = std::span<const std::uint32_t>(brume_spin_spv);
    job.buffers = {gpu::out(out)};
    job.push(std::array<std::uint32_t, 2>{std::uint32_t(out.size()), rounds});
    job.groups = {std::uint32_t(out.size() / 64), 1, 1};
    vk.run(job);
    std::array<double, 2> best{INFINITY, INFINITY};
    for (int k = 0; k < 5; ++k) {
        const gpu::compute_stats s = vk.run(job);
        best[0] = std::min(best[0], s.dispatch_s);
        best[1] = std::min(best[1], s.execute_s);
    }
    return best;
}

/// Fastest timer-query (NaN without one) and draw-to-glFinish seconds of 5 draws over 64x64.
std::array<double, 2> gles_seconds(gpu::gles_context& gl, unsigned rounds) {
    gpu::fragment_job job;
    job.source = gpu::test::spin_fragment_shader;
    job.width = job.height = 64;
    job.uniforms = {{"u_rounds", rounds}};
    std::vector<float> out(64 * 64 * 4);
    gl.run(job, out);
    std::array<double, 2> best{NAN, INFINITY};
    for (int k = 0; k < 5; ++k) {
        const gpu::fragment_stats s = gl.run(job, out);
        if (!std::isnan(s.gpu_s))
            best[0] = std::isnan(best[0]) ? s.gpu_s : std::min(best[0], s.gpu_s);
        best[1] = std::min(best[1], s.finish_s);
    }
    return best;
}

void print(const char* clock, double one, double eight) {
    if (std::isnan(one) || std::isnan(eight))
        std::printf("  %-26s not available\n", clock);
    else
        std::printf("  %-26s %9.3f ms -> %9.3f ms   x%.2f for x8 work\n", clock, one * 1e3,
                    eight * 1e3, eight / one);
}

}  // namespace

int main() {
    brume::gpu::session gpus;  // both paths; one the machine lacks is skipped
    int devices = 0;
    for (const gpu::gpu_path p : {gpu::gpu_path::vulkan, gpu::gpu_path::gles}) {
        if (const gpu::error* e = gpus.failure(p)) {
            if (!gpus.skipped(p)) throw *e;
            std::printf("%s: skipped (%s)\n", gpu::path_name(p), e->what());
            continue;
        }
        ++devices;
        std::printf("%s: %s\n", gpu::path_name(p), gpus.device_name(p).c_str());
        if (p == gpu::gpu_path::vulkan) {
            gpu::vulkan_context& vk = *gpus.vulkan();
            const auto one = vulkan_seconds(vk, 2000), eight = vulkan_seconds(vk, 16000);
            print("timestamps (dispatch)", vk.timestamps() ? one[0] : NAN,
                  vk.timestamps() ? eight[0] : NAN);
            print("submit to fence (wall)", one[1], eight[1]);
        } else {
            gpu::gles_context& gl = *gpus.gles();
            const auto one = gles_seconds(gl, 2000), eight = gles_seconds(gl, 16000);
            print("timer query (draw)", one[0], eight[0]);
            print("draw to glFinish (wall)", one[1], eight[1]);
        }
    }
    return devices ? 0 : 77;
}
