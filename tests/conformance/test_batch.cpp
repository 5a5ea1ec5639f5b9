// The batches: deterministic, inside each kernel's domain, and containing the extreme cases of
// the conformance issue (σt·d from 1e-12 to 1e6, g = ±0.9999, cosθ = ±1 and within 1e-7 of it,
// T from 1 K to 1e7 K, ±0 directions for intersect_box, hundreds of steps for the marches).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <brume/kernels.hpp>

#include "brume/codegen/library.hpp"
#include "brume/conformance/adapter.hpp"
#include "brume/conformance/check.hpp"
#include "brume/conformance/tolerances.hpp"

using namespace brume::conformance;

namespace {

const adapter& get(const std::string& name) {
    const adapter* a = find_adapter(adapters(), name);
    REQUIRE_MESSAGE(a != nullptr, name);
    return *a;
}

/// Whether some record satisfies `pred`.
bool any_record(const batch& b, const std::function<bool(const float*)>& pred) {
    for (std::size_t r = 0; r < b.records; ++r)
        if (pred(b.record(r))) return true;
    return false;
}

}  // namespace

TEST_CASE("batches are deterministic for a seed and differ between seeds") {
    const adapter& a = get("hg_phase");
    const batch b1 = make_batch(a, 256, 1), b2 = make_batch(a, 256, 1), b3 = make_batch(a, 256, 2);
    CHECK(b1.inputs == b2.inputs);
    CHECK(b1.inputs != b3.inputs);
    CHECK(b1.records >= 256);
    // mt19937's sequence is fixed by the standard ([rand.predef]: the 10000th output).
    rng r(5489u);
    std::uint32_t x = 0;
    for (int i = 0; i < 10000; ++i) x = r.next();
    CHECK(x == 4123659995u);
}

TEST_CASE("no parameter is pinned to its one extreme value in most of a batch") {
    // Extreme values and their combinations must not crowd out the domain: with σa and σs
    // pinned to their one extreme (0) in every combination, march_density_box's batch once
    // held 25 records with anything to march among 457.
    for (const adapter& a : adapters()) {
        const batch b = make_batch(a, 2048, 1);
        std::size_t at = 0;
        for (const param& p : a.params) {
            if (p.extremes.size() == 1) {
                INFO(a.kernel << " " << p.name);
                const std::vector<float>& x = p.extremes[0];
                std::size_t pinned = 0;
                for (std::size_t r = 0; r < b.records; ++r)
                    if (std::equal(x.begin(), x.end(), b.record(r) + at)) ++pinned;
                rng draws(3);
                bool draw_is_extreme = true;  // a parameter whose draw is that value anyway
                for (int k = 0; k < 16; ++k)
                    draw_is_extreme = draw_is_extreme && p.draw(draws) == x;
                if (!draw_is_extreme) CHECK(pinned * 2 < b.records);
            }
            at += static_cast<std::size_t>(p.width);
        }
    }
}

TEST_CASE("march_density_box's batch marches a medium: most records have sigma_s > 0") {
    const adapter& a = get("march_density_box");
    const batch b = make_batch(a, 2048, 1);
    std::size_t with_medium = 0;
    for (std::size_t r = 0; r < b.records; ++r)
        if (b.record(r)[15] > 0 && b.record(r)[16] > 0) ++with_medium;  // medium_sigma_a, _s
    CHECK(with_medium * 2 > b.records);
}

TEST_CASE("hg batches hold g = +-0.9999 with cos_theta = +-1 and within 1e-7 of it") {
    const batch b = make_batch(get("hg_phase"), 64, 1);
    for (float g : {0.9999f, -0.9999f})
        for (float c : {1.0f, -1.0f, 0.99999988f, -0.99999988f})
            CHECK_MESSAGE(any_record(b, [&](const float* r) { return r[0] == c && r[1] == g; }),
                          "cos_theta=" << c << " g=" << g);
    CHECK(any_record(b, [](const float* r) { return r[1] == 0.0f; }));
}

TEST_CASE("transmittance batches span sigma_t * d from 1e-12 to 1e6") {
    const batch b = make_batch(get("transmittance"), 1024, 1);
    double lo = 1e300, hi = 0;
    for (std::size_t r = 0; r < b.records; ++r) {
        const double tau = double(b.record(r)[0]) * b.record(r)[1];
        if (tau > 0) lo = std::min(lo, tau);
        hi = std::max(hi, tau);
    }
    CHECK(lo <= 1e-12);
    CHECK(hi >= 1e6);
    CHECK(any_record(b, [](const float* r) { return r[0] == 0.0f || r[1] == 0.0f; }));
}

TEST_CASE("emission batches span 1 K to 1e7 K") {
    for (const char* k : {"planck", "blackbody_xyz", "blackbody_rgb", "blackbody_luminance"}) {
        const adapter& a = get(k);
        const std::size_t t = a.params.size() - 1;  // kelvin is the last parameter
        const batch b = make_batch(a, 256, 1);
        CHECK_MESSAGE(any_record(b, [&](const float* r) { return r[t] == 1.0f; }), k);
        CHECK_MESSAGE(any_record(b, [&](const float* r) { return r[t] == 1e7f; }), k);
    }
}

TEST_CASE("intersect_box batches hold +-0, subnormal and zero direction components") {
    const batch b = make_batch(get("intersect_box"), 256, 1);
    auto negative_zero = [](float x) { return x == 0.0f && std::signbit(x); };
    CHECK(
        any_record(b, [&](const float* r) { return negative_zero(r[3]) || negative_zero(r[4]); }));
    CHECK(any_record(b, [](const float* r) { return r[3] == 0 && r[4] == 0 && r[5] == 0; }));
    CHECK(any_record(b, [](const float* r) {
        return r[3] != 0 && std::fabs(r[3]) < std::numeric_limits<float>::min();
    }));
    // Domain: box_min <= box_max.
    CHECK(
        !any_record(b, [](const float* r) { return r[6] > r[9] || r[7] > r[10] || r[8] > r[11]; }));
}

TEST_CASE("march batches reach hundreds of steps") {
    CHECK(any_record(make_batch(get("march"), 256, 1), [](const float* r) { return r[8] >= 300; }));
    CHECK(any_record(make_batch(get("shadow_transmittance"), 256, 1),
                     [](const float* r) { return r[7] >= 300; }));
    CHECK(any_record(make_batch(get("march_density_box"), 256, 1),
                     [](const float* r) { return r[12] >= 200; }));
}

TEST_CASE("every adapter names a registry kernel, matches its interface and has a tolerance") {
    for (const adapter& a : adapters()) {
        INFO(a.kernel);
        CHECK(brume::codegen::find_kernel(a.kernel) != nullptr);
        CHECK(find_tolerance(a.kernel) != nullptr);
        // prepare_kernel checks names, widths and int-ness against the traced module.
        CHECK_NOTHROW(prepare_kernel(a, 16, 1));
    }
}

TEST_CASE("every described kernel has an adapter and a tolerance, in registry order") {
    std::vector<std::string> names, tolerances;
    for (const adapter& a : adapters()) names.push_back(a.kernel);
    for (const kernel_tolerance& t : kernel_tolerances()) tolerances.push_back(t.kernel);
    std::vector<std::string> registry;
    for (const brume::codegen::KernelInfo& k : brume::codegen::kernels())
        registry.push_back(k.name);
    CHECK(names == registry);
    CHECK(tolerances == registry);
    CHECK(registry == brume::kernel::names());
}
