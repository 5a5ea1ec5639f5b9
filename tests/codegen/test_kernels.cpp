// The kernel descriptions (brume/kernel.hpp) against the consumers they drive: a kernel that
// is described but missing from the registry, from shaders/README.md or brume.glsl, or traced
// with another interface than described, fails here. (The interpreter test and the
// conformance adapters iterate the same list; tests/conformance/test_batch.cpp checks that
// every kernel has an adapter and a tolerance.)
#include <doctest/doctest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <brume/brume.hpp>

#include "brume/codegen/library.hpp"
#include "brume/codegen/reference_media.hpp"
#include "helpers.hpp"

using namespace codegen_test;

namespace {

std::string read_source_file(const std::string& relative) {
    std::ifstream in(std::string(BRUME_SOURCE_DIR) + "/" + relative, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), relative);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("the registry is the list of kernel descriptions, traced with the described interface") {
    std::vector<std::string> registry;
    for (const KernelInfo& k : kernels()) registry.push_back(k.name);
    CHECK(registry == brume::kernel::names());

    brume::all_kernels::for_each([&]<class K>() {
        INFO(K::name);
        const brume::kernel::description d = K::describe();
        const KernelInfo* k = find_kernel(K::name);
        REQUIRE(k != nullptr);
        std::vector<std::string> params;
        for (const brume::kernel::param& p : d.params) params.push_back(p.name);
        CHECK(k->params == params);
        CHECK(k->outputs == d.outputs);
        CHECK(k->boundary == K::boundary);
        CHECK_FALSE(k->doc.empty());
        CHECK_FALSE(k->header.empty());
        // Every extreme and case fits the described layout.
        for (const brume::kernel::param& p : d.params)
            for (const auto& x : p.extremes) CHECK(x.size() == static_cast<std::size_t>(p.width()));
        for (const auto& c : d.cases) CHECK(c.size() == brume::kernel::record_floats(d));
    });
}

TEST_CASE("only kernels described as boundaries become functions inside other kernels") {
    std::set<std::string> boundaries, described;
    brume::all_kernels::for_each([&]<class K>() {
        described.insert(K::name);
        if (K::boundary) boundaries.insert(K::name);
    });
    int callees = 0;
    for (const KernelInfo& k : kernels()) {
        Module m;
        trace_kernel(m, k.name);
        for (const auto& f : m.functions) {
            if (f->entry || f->defines_extern || f->name == k.name) continue;
            ++callees;
            INFO(k.name << " calls brume_" << f->name);
            // A callee that is a described kernel got its boundary from its description.
            if (described.count(f->name)) CHECK(boundaries.count(f->name) == 1);
        }
    }
    CHECK(callees > 0);  // dual_lobe_hg_phase calls brume_hg_phase, planck brume_one_minus_exp...
}

TEST_CASE("shaders/README.md and brume.glsl document every described kernel and no other") {
    const std::string readme = read_source_file("shaders/README.md");
    const std::string glsl = read_source_file("shaders/brume.glsl");
    for (const std::string& name : brume::kernel::names()) {
        INFO(name);
        CHECK(readme.find("### `brume_" + name + "`") != std::string::npos);
        CHECK(readme.find("| `spirv/" + name + ".spv` |") != std::string::npos);
        CHECK(glsl.find(" brume_" + name + "(") != std::string::npos);
        // The doc text is the header's comment: its first line appears in the README.
        CHECK(readme.find(find_kernel(name)->doc.front()) != std::string::npos);
    }
    CHECK(count_substr(readme, "### `brume_") == brume::kernel::names().size());
    CHECK(count_substr(readme, ".spv` | `") == brume::kernel::names().size());  // module rows
}

TEST_CASE("every description evaluates natively on float, double and long double") {
    using ext = brume::reference_media::externals;
    brume::all_kernels::for_each([&]<class K>() {
        INFO(K::name);
        const brume::kernel::description d = K::describe();
        brume::kernel::rng rng(7);
        const std::vector<float> rec = brume::kernel::draw_record(d, rng);
        const std::vector<double> in(rec.begin(), rec.end());
        const auto f = brume::kernel::evaluate<float, K, ext>(in);
        const auto g = brume::kernel::evaluate<double, K, ext>(in);
        const auto h = brume::kernel::evaluate<long double, K, ext>(in);
        CHECK_FALSE(f.empty());
        CHECK(f.size() == g.size());
        CHECK(g.size() == h.size());
        // Reading too few inputs is an error, not a silent default.
        if (!in.empty()) {
            const std::vector<double> fewer(in.begin(), in.end() - 1);
            CHECK_THROWS(brume::kernel::evaluate<float, K, ext>(fewer));
        }
    });
}
