// Vulkan compute through brume::gpu::vulkan_context. The shaders are tests/runtime/*.comp,
// compiled to SPIR-V by glslangValidator at build time (runtime/CMakeLists.txt).
#include <doctest/doctest.h>

#include "gpu_test.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "spirv/double.spv.h"
#include "spirv/hash.spv.h"
#include "spirv/ids.spv.h"
#include "spirv/spin.spv.h"

namespace gpu = brume::gpu;
using gpu::test::or_skip;
using gpu::test::vulkan;

namespace {

template <std::size_t N>
std::span<const std::uint32_t> words(const std::uint32_t (&a)[N]) {
    return {a, N};
}

gpu::compute_job doubling_job(const std::vector<float>& in, std::vector<float>& out) {
    gpu::compute_job job;
    job.spirv = words(brume_double_spv);
    job.buffers = {gpu::in(in), gpu::out(out)};
    job.push(std::uint32_t(in.size()));
    job.groups = {std::uint32_t((in.size() + 255) / 256), 1, 1};
    return job;
}

// The same steps as mix_bits in hash.comp, in 32-bit unsigned arithmetic.
std::uint32_t mix_bits(std::uint32_t x, std::uint32_t seed) {
    x ^= seed;
    x *= 0x9E3779B1u;
    x ^= x >> 15;
    x *= 0x2C1B3C6Du;
    x ^= x << 7;
    x += seed;
    x ^= x >> 12;
    return x;
}

template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

}  // namespace

TEST_CASE("vk_result_name names results by their enumerator") {
    CHECK(gpu::vk_result_name(0) == "VK_SUCCESS");
    CHECK(gpu::vk_result_name(-4) == "VK_ERROR_DEVICE_LOST");
    CHECK(gpu::vk_result_name(-2) == "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    CHECK(gpu::vk_result_name(-9) == "VK_ERROR_INCOMPATIBLE_DRIVER");
    CHECK(gpu::vk_result_name(-12345) == "VkResult(-12345)");
}

TEST_CASE("vulkan device creation reports a name and a driver") {
    gpu::vulkan_context& vk = vulkan();
    const auto& d = vk.device();
    CHECK_FALSE(d.name.empty());
    CHECK_FALSE(d.type.empty());
    CHECK(d.compute);
    const auto all = or_skip([] { return gpu::vulkan_devices(); });
    REQUIRE(d.index < all.size());
    CHECK(all[d.index].name == d.name);
    for (const auto& e : all)
        std::printf("  device %u: %s (%s, Vulkan %s, driver \"%s\" \"%s\")\n", e.index,
                    e.name.c_str(), e.type.c_str(), e.api_version.c_str(), e.driver_name.c_str(),
                    e.driver_info.c_str());
}

TEST_CASE("vulkan compute doubles 1e5 floats exactly") {
    gpu::vulkan_context& vk = vulkan();
    const std::size_t n = 100000;
    std::vector<float> in(n), out(n, -1.0f);
    for (std::size_t i = 0; i < n; ++i) in[i] = float(i) * 0.37f - 1234.5f;

    const gpu::compute_stats first = vk.run(doubling_job(in, out));
    for (std::size_t i = 0; i < n; ++i)
        if (out[i] != in[i] * 2.0f) REQUIRE(out[i] == in[i] * 2.0f);  // one report, not 1e5

    std::fill(out.begin(), out.end(), 0.0f);
    const auto t = std::chrono::steady_clock::now();
    const gpu::compute_stats second = vk.run(doubling_job(in, out));
    const double wall = gpu::test::seconds_since(t);
    CHECK_FALSE(first.pipeline_cached);
    CHECK(second.pipeline_cached);
    bool all_equal = true;
    for (std::size_t i = 0; i < n; ++i) all_equal = all_equal && out[i] == in[i] * 2.0f;
    CHECK(all_equal);
    std::printf(
        "1e5 floats x2: first run %.2f ms (prepare %.2f incl. pipeline, execute %.2f, read back "
        "%.2f); cached run %.2f ms wall (prepare %.2f, execute %.2f, read back %.2f)\n",
        1e3 * (first.prepare_s + first.execute_s + first.read_back_s), 1e3 * first.prepare_s,
        1e3 * first.execute_s, 1e3 * first.read_back_s, 1e3 * wall, 1e3 * second.prepare_s,
        1e3 * second.execute_s, 1e3 * second.read_back_s);
}

TEST_CASE("vulkan integer hash matches the C++ computation bit for bit") {
    gpu::vulkan_context& vk = vulkan();
    const std::uint32_t count = 65537;  // not a multiple of the workgroup size
    std::vector<std::uint32_t> out(count + 63, 0xdeadbeefu);
    for (std::uint32_t seed : {0u, 1u, 0x8badf00du}) {
        std::fill(out.begin(), out.end(), 0xdeadbeefu);
        gpu::compute_job job;
        job.spirv = words(brume_hash_spv);
        job.buffers = {gpu::out(out)};
        struct {
            std::uint32_t count, seed;
        } params{count, seed};
        job.push(params);
        job.groups = {(count + 63) / 64, 1, 1};
        vk.run(job);
        std::uint32_t mismatches = 0, first_bad = 0;
        for (std::uint32_t i = 0; i < count; ++i)
            if (out[i] != mix_bits(i, seed) && mismatches++ == 0) first_bad = i;
        CHECK_MESSAGE(mismatches == 0, "seed ", seed, ": first mismatch at ", first_bad);
        // `out` buffers start zero-filled; invocations past `count` write nothing.
        for (std::uint32_t i = count; i < out.size(); ++i) CHECK(out[i] == 0u);
    }
}

TEST_CASE("vulkan dispatch covers x y and z workgroups") {
    gpu::vulkan_context& vk = vulkan();
    const std::uint32_t gx = 3, gy = 2, gz = 5, nx = gx * 4, ny = gy * 2, nz = gz;
    std::vector<std::uint32_t> out(nx * ny * nz, ~0u);
    gpu::compute_job job;
    job.spirv = words(brume_ids_spv);
    job.buffers = {gpu::out(out)};
    job.groups = {gx, gy, gz};
    vk.run(job);
    bool ok = true;
    for (std::uint32_t z = 0; z < nz; ++z)
        for (std::uint32_t y = 0; y < ny; ++y)
            for (std::uint32_t x = 0; x < nx; ++x)
                ok = ok && out[(z * ny + y) * nx + x] == (x | y << 10 | z << 20);
    CHECK(ok);
}

TEST_CASE("vulkan rejects bad SPIR-V with a clear error and stays usable") {
    gpu::vulkan_context& vk = vulkan();
    std::vector<float> in(1000, 1.5f), out(1000);

    auto expect_invalid = [&](std::span<const std::uint32_t> spirv, const std::string& what,
                              const char* entry = "main") {
        gpu::compute_job job = doubling_job(in, out);
        job.spirv = spirv;
        job.entry_point = entry;
        try {
            vk.run(job);
            FAIL("no error for ", what);
        } catch (const gpu::shader_error& e) {
            INFO(what, ": ", std::string(e.what()));
            CHECK(e.error_kind() == gpu::error::kind::invalid_shader);
            CHECK(e.step() == "validate SPIR-V");
            CHECK(std::string(e.what()).find("brume::gpu (vulkan): validate SPIR-V") == 0);
            MESSAGE(what, " -> ", std::string(e.what()));
        }
    };

    const std::vector<std::uint32_t> garbage = {0x12345678u, 0xffffffffu, 0u, 42u, 7u, 9u};
    expect_invalid(garbage, "garbage words");
    expect_invalid({}, "an empty module");
    const auto good = words(brume_double_spv);
    expect_invalid(good.first(good.size() / 2), "a truncated module");
    std::vector<std::uint32_t> swapped(good.begin(), good.end());
    for (auto& w : swapped) w = __builtin_bswap32(w);
    expect_invalid(swapped, "a byte-swapped module");
    // The first OpFunction (opcode 54) turned into an opcode that does not exist.
    std::vector<std::uint32_t> corrupt(good.begin(), good.end());
    for (std::size_t i = 5; i < corrupt.size(); i += corrupt[i] >> 16)
        if ((corrupt[i] & 0xffffu) == 54) {
            corrupt[i] = (corrupt[i] & 0xffff0000u) | 0xfffeu;
            break;
        }
    expect_invalid(corrupt, "a module with a corrupted instruction");
    expect_invalid(good, "a missing entry point", "not_main");

    const auto msg = message_of([&] {
        gpu::compute_job job = doubling_job(in, out);
        job.entry_point = "kernel";
        vk.run(job);
    });
    CHECK(msg.find("no GLCompute entry point named \"kernel\"; the module has: \"main\"") !=
          std::string::npos);

    // The context still works after all that.
    vk.run(doubling_job(in, out));
    CHECK(out[999] == 3.0f);
}

TEST_CASE("vulkan checks a job against the shader interface") {
    gpu::vulkan_context& vk = vulkan();
    std::vector<float> in(256, 1.0f), out(256);
    auto kind_and_message = [&](gpu::compute_job job) {
        try {
            vk.run(job);
        } catch (const gpu::error& e) {
            MESSAGE(std::string(e.what()));
            return std::pair(e.error_kind(), std::string(e.what()));
        }
        return std::pair(gpu::error::kind::failed, std::string("(no exception)"));
    };
    using k = gpu::error::kind;

    auto job = doubling_job(in, out);
    job.buffers.pop_back();
    auto [k1, m1] = kind_and_message(job);
    CHECK(k1 == k::invalid_argument);
    CHECK(m1.find("set 0, binding 1 but the job has 1 buffer(s)") != std::string::npos);

    job = doubling_job(in, out);
    job.push_constants.clear();
    auto [k2, m2] = kind_and_message(job);
    CHECK(k2 == k::invalid_argument);
    CHECK(m2.find("push-constant block needs at least 4 bytes") != std::string::npos);

    job = doubling_job(in, out);
    job.buffers[1].size = 0;
    auto [k3, m3] = kind_and_message(job);
    CHECK(k3 == k::invalid_argument);
    CHECK(m3.find("buffer 1 is empty") != std::string::npos);

    job = doubling_job(in, out);
    job.push_constants.resize(100000);
    auto [k4, m4] = kind_and_message(job);
    CHECK(k4 == k::invalid_argument);

    job = doubling_job(in, out);
    job.groups = {0xffffffffu, 1, 1};
    auto [k5, m5] = kind_and_message(job);
    CHECK(k5 == k::invalid_argument);
    CHECK(m5.find("maxComputeWorkGroupCount") != std::string::npos);
}

TEST_CASE("vulkan context reuses one device for many runs") {
    gpu::vulkan_context& vk = vulkan();
    for (std::size_t n : {1u, 255u, 256u, 257u, 4097u, 1u, 65536u}) {
        std::vector<float> in(n), out(n);
        for (std::size_t i = 0; i < n; ++i) in[i] = float(i) + 0.25f;
        vk.run(doubling_job(in, out));
        bool ok = true;
        for (std::size_t i = 0; i < n; ++i) ok = ok && out[i] == 2.0f * in[i];
        CHECK_MESSAGE(ok, "n = ", n);
    }
    // inout: binding 0 uploads `v`, binding 1 uploads it too and writes the result back into
    // it, so each run doubles what the previous one left there.
    std::vector<float> v(512, 3.0f);
    gpu::compute_job job;
    job.spirv = words(brume_double_spv);
    job.buffers = {gpu::in(v), gpu::inout(v)};
    job.push(std::uint32_t(v.size()));
    job.groups = {2, 1, 1};
    vk.run(job);
    CHECK(v[0] == 6.0f);
    vk.run(job);
    CHECK(v[0] == 12.0f);
    CHECK(v[511] == 12.0f);
}

namespace {

// Fastest dispatch and submit-to-fence seconds of `repeats` runs of spin.comp (`rounds`
// dependent steps per invocation over 4096 invocations), after one warm-up run. The fastest,
// not the median: other work on the machine (a parallel test, lavapipe's own threads) only
// adds time, and a median of a few short runs once inverted the 8x ratio under load.
std::pair<double, double> spin_seconds(gpu::vulkan_context& vk, std::uint32_t rounds, int repeats) {
    std::vector<std::uint32_t> out(4096);
    gpu::compute_job job;
    job.spirv = words(brume_spin_spv);
    job.buffers = {gpu::out(out)};
    job.push(std::array<std::uint32_t, 2>{std::uint32_t(out.size()), rounds});
    job.groups = {std::uint32_t(out.size() / 64), 1, 1};
    vk.run(job);
    std::vector<double> dispatch, wall;
    for (int k = 0; k < repeats; ++k) {
        const gpu::compute_stats s = vk.run(job);
        dispatch.push_back(s.dispatch_s);
        wall.push_back(s.execute_s);
    }
    return {*std::min_element(dispatch.begin(), dispatch.end()),
            *std::min_element(wall.begin(), wall.end())};
}

}  // namespace

// Whether the timestamps follow the work (eight times the rounds, about eight times the time)
// depends on what else the machine runs: brume-bench-gpu-clocks prints that ratio.
TEST_CASE("vulkan timestamps time the dispatch, inside its submission") {
    gpu::vulkan_context& vk = vulkan();
    const auto& d = vk.device();
    std::printf("  timestamps: %s (valid bits %u, period %g ns)\n", vk.timestamps() ? "yes" : "no",
                d.timestamp_valid_bits, d.timestamp_period_ns);
    // lavapipe has them; a device without them is told apart from a runtime that lost them.
    const std::string driver = d.driver_name + " " + d.name;
    if (driver.find("llvmpipe") != std::string::npos) CHECK(vk.timestamps());
    CHECK(vk.timestamps() == (d.timestamp_valid_bits > 0 && d.timestamp_period_ns > 0));
    if (!vk.timestamps()) return;
    const auto [one, one_wall] = spin_seconds(vk, 2000, 5);
    const auto [eight, eight_wall] = spin_seconds(vk, 16000, 5);
    std::printf("  dispatch %.3g ms / %.3g ms (x8 work); submit to fence %.3g / %.3g ms\n",
                one * 1e3, eight * 1e3, one_wall * 1e3, eight_wall * 1e3);
    CHECK(one > 0);
    CHECK(eight > 0);
    // The dispatch lies inside its submission.
    CHECK(one <= one_wall * 1.01 + 1e-6);
    CHECK(eight <= eight_wall * 1.01 + 1e-6);
}

TEST_CASE("vulkan without timestamps reports no dispatch time, only wall time") {
    (void)vulkan();  // skips here when there is no Vulkan at all
    gpu::vulkan_options o;
    o.timestamps = false;
    gpu::vulkan_context vk(o);
    CHECK_FALSE(vk.timestamps());
    std::vector<std::uint32_t> out(64);
    gpu::compute_job job;
    job.spirv = words(brume_spin_spv);
    job.buffers = {gpu::out(out)};
    job.push(std::array<std::uint32_t, 2>{64u, 10u});
    const gpu::compute_stats s = vk.run(job);
    CHECK(std::isnan(s.dispatch_s));
    CHECK(s.execute_s > 0);
    CHECK(out[1] != 0);
}

TEST_CASE("an explicitly requested vulkan device that does not exist is an error not a skip") {
    (void)vulkan();  // skips here when there is no Vulkan at all

    auto expect_not_found = [](const gpu::vulkan_options& o) {
        try {
            gpu::vulkan_context c(o);
            FAIL("device \"", o.device, "\" was accepted as ", c.device().name);
        } catch (const gpu::error& e) {
            MESSAGE(std::string(e.what()));
            CHECK(e.error_kind() == gpu::error::kind::not_found);
            CHECK_FALSE(e.unavailable());
            CHECK(std::string(e.what()).find("the devices are:") != std::string::npos);
        }
    };
    expect_not_found({.device = "nonexistent-device"});
    expect_not_found({.device = "999"});

    // The option wins over the environment; the environment wins over the automatic choice.
    const char* saved = std::getenv("BRUME_VULKAN_DEVICE");
    const std::string saved_value = saved ? saved : "";
    ::setenv("BRUME_VULKAN_DEVICE", "nonexistent-device", 1);
    {
        gpu::vulkan_context by_index({.device = "0"});
        CHECK(by_index.chosen_by() == "option");
        CHECK(by_index.device().index == 0);
        try {
            gpu::vulkan_context c;
            FAIL("BRUME_VULKAN_DEVICE=nonexistent-device was ignored");
        } catch (const gpu::error& e) {
            CHECK(e.error_kind() == gpu::error::kind::not_found);
            CHECK(std::string(e.what()).find("BRUME_VULKAN_DEVICE=\"nonexistent-device\"") !=
                  std::string::npos);
        }
        // A case-insensitive substring of the chosen device's name selects it.
        std::string name = vulkan().device().name;
        for (char& c : name) c = char(std::toupper(static_cast<unsigned char>(c)));
        ::setenv("BRUME_VULKAN_DEVICE", name.substr(0, 4).c_str(), 1);
        gpu::vulkan_context by_name;
        CHECK(by_name.chosen_by() == "BRUME_VULKAN_DEVICE");
    }
    if (saved)
        ::setenv("BRUME_VULKAN_DEVICE", saved_value.c_str(), 1);
    else
        ::unsetenv("BRUME_VULKAN_DEVICE");
}
