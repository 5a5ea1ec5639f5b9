// The pixel shaders' runners on each GPU backend (Vulkan on lavapipe, GLES on llvmpipe in CI),
// one test per backend from one parameterised case: the integer hashes of brume's noise
// (hash_pcg, hash_lattice) bit for bit against native. The scenes on the GPU are
// tests/render/test_scenes.cpp's.
// Without a device for a backend its cases exit with 77: CTest reports them as skipped, with
// the runtime's reason in the output.
#include <chrono>

#include "render_gpu_test.hpp"

using namespace render_test;
namespace gpu = brume::gpu;

namespace {

struct vulkan {
    static constexpr const char* name = "vulkan";
    static std::string device() { return gpu::test::vulkan().device().name; }
    /// The image and the seconds the backend reports for it (the dispatch on Vulkan).
    static image run(const pixel_shaders& s, int w, int h, double* seconds = nullptr) {
        return run_vulkan(gpu::test::vulkan(), s, w, h, seconds);
    }
};

struct gles {
    static constexpr const char* name = "gles";
    static std::string device() { return gpu::test::gles().info().renderer; }
    static image run(const pixel_shaders& s, int w, int h, double* seconds = nullptr) {
        gpu::gles_context& gl = gpu::test::gles();
        const auto t0 = std::chrono::steady_clock::now();
        image img = run_gles(gl, s, w, h);
        if (seconds) *seconds = gpu::test::seconds_since(t0);
        return img;
    }
};

}  // namespace

TYPE_TO_STRING(vulkan);
TYPE_TO_STRING(gles);

TEST_CASE_TEMPLATE("integer hashes match native bit for bit on 10^5 values", B, vulkan, gles) {
    const image probe = B::run(probe_shaders(), probe_w, probe_h);
    const std::size_t bad = hash_mismatches(native_probe(), probe);
    std::printf("%s on %s: %zu of %d hash_pcg / hash_lattice pixels differ\n", B::name,
                B::device().c_str(), bad, probe_w * probe_h);
    CHECK(bad == 0);
    // The check can fail: one flipped bit of one hash is one mismatch.
    image flipped = probe;
    flipped.pixel(123, 45)[1] = static_cast<float>(static_cast<int>(flipped.pixel(123, 45)[1]) ^ 1);
    CHECK(hash_mismatches(native_probe(), flipped) == bad + 1);
}

TEST_CASE_TEMPLATE("a pixel workgroup size chosen in the generator renders the same hashes", B,
                   vulkan, gles) {
    const image probe = B::run(hash_probe_shaders({16, 4, 0}), probe_w, probe_h);
    CHECK(hash_mismatches(native_probe(), probe) == 0);
}
