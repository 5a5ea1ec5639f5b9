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

#include "brume/codegen/generate.hpp"
#include "brume/codegen/interp.hpp"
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

TEST_CASE(
    "every external function a kernel calls is one of brume::ext::all, documented and defined") {
    // The one table of externals (brume/kernel.hpp) drives the declarations' docs, the reference
    // definitions and register_extern_definition: a tag a kernel calls but the list misses
    // would have neither.
    std::set<std::string> listed;
    brume::ext::all::for_each([&]<class Tag>() { listed.insert(Tag::name); });
    std::set<std::string> documented;
    for (const brume::codegen::ExternInfo& e : brume::codegen::extern_functions()) {
        CHECK_FALSE(e.doc.empty());
        documented.insert(e.name);
    }
    CHECK(documented == listed);
    std::set<std::string> called;
    for (const brume::codegen::KernelInfo& k : brume::codegen::kernels())
        for (const std::string& x : k.externs) called.insert(x);
    CHECK(called == listed);  // and each one is called by some kernel
    brume::codegen::Module m;
    brume::codegen::define_reference_externs(
        m, std::vector<std::string>(listed.begin(), listed.end()));
    CHECK_THROWS_WITH_AS(
        brume::codegen::define_reference_externs(m, {"no_such_medium"}),
        doctest::Contains("no reference definition for external function 'no_such_medium'"),
        brume::codegen::Error);
}

TEST_CASE("every struct that brume.glsl declares is documented in shaders/README.md") {
    const std::string readme = read_source_file("shaders/README.md");
    const std::string glsl = read_source_file("shaders/brume.glsl");
    std::size_t structs = 0;
    for (std::size_t at = glsl.find("\nstruct brume_"); at != std::string::npos;
         at = glsl.find("\nstruct brume_", at + 1)) {
        const std::size_t name_at = at + 8, end = glsl.find(' ', name_at);
        const std::string name = glsl.substr(name_at, end - name_at);  // brume_<name>
        INFO(name);
        CHECK(readme.find("### Struct `" + name + "`") != std::string::npos);
        ++structs;
    }
    // ray, box_interval, exponential_fog, march_settings, march_result, density_medium, directional_light,
    // pinhole_camera: the structs of the kernels' signatures.
    CHECK(structs == 8);  // homogeneous_box_sun_integral takes a ray too
    CHECK(count_substr(readme, "### Struct `brume_") == structs);
}

TEST_CASE("a structure<> parameter that disagrees with BRUME_STRUCT is an error naming both") {
    using namespace brume::kernel;
    const param good = structure<brume::ray>(
        "view", {vector3("origin", components(uniform(0, 1), uniform(0, 1), uniform(0, 1))),
                 vector3("direction", unit_vector())});
    CHECK(good.width() == 6);
    CHECK(good.struct_name == "ray");
    CHECK_THROWS_WITH(structure<brume::ray>("view", {vector3("origin", unit_vector())}),
                      doctest::Contains("1 fields described, BRUME_STRUCT(ray) has 2"));
    CHECK_THROWS_WITH(
        structure<brume::ray>(
            "view", {vector3("direction", unit_vector()), vector3("origin", unit_vector())}),
        doctest::Contains("field 0 is 'direction' in the description, 'origin' in BRUME_STRUCT"));
    CHECK_THROWS_WITH(
        structure<brume::march_settings>(
            "settings", {real("steps", uniform(1, 2)), real("offset", uniform(0, 1)),
                         real("exit_transmittance", uniform(0, 1))}),
        doctest::Contains("field 'steps' is described as float, BRUME_STRUCT's is int"));
    // Leaves are named parameter_field, as the compute modules' inputs.
    description d{.params = {good, real("t", uniform(0, 1))}};
    const std::vector<param> leaves = leaf_params(d);
    REQUIRE(leaves.size() == 3);
    CHECK(leaves[0].name == "view_origin");
    CHECK(leaves[1].name == "view_direction");
    CHECK(leaves[2].name == "t");
    CHECK(record_floats(d) == 7);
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

TEST_CASE("a cost module calls the kernel the asked number of times, chained, with its interface") {
    // brume report --kernels times calls = 1 and 1 + C and takes the difference: the two must
    // have the same interface, and the chain must leave normal inputs' results unchanged.
    for (const char* name : {"hg_phase", "shadow_transmittance", "hash_pcg"}) {
        INFO(name);
        const KernelModule one = build_kernel_module(name);
        const KernelModule five = build_cost_module(name, 5);
        CHECK(five.compute.interface.input_floats == one.compute.interface.input_floats);
        CHECK(five.compute.interface.output_floats == one.compute.interface.output_floats);
        CHECK(five.es_fragment.interface.textures.size() ==
              one.es_fragment.interface.textures.size());
        CHECK(build_cost_module(name, 1).compute.glsl == one.compute.glsl);
        // The loop holds the first four calls; the last is after it.
        const bool loops_itself = std::string(name) == "shadow_transmittance";
        CHECK((one.compute.glsl.find("for (") == std::string::npos || loops_itself));
        CHECK(five.compute.glsl.find("for (int") != std::string::npos);
    }
    CHECK_THROWS_AS(build_cost_module("hg_phase", 0), Error);

    // Interpreted: 5 chained calls of hg_phase give the one call's value at normal inputs.
    Module m1, m5;
    const TracedKernel t1 = trace_kernel(m1, "hg_phase");
    const TracedKernel t5 = trace_kernel(m5, "hg_phase", 5);
    Interpreter i1(m1), i5(m5);
    for (float c : {-1.0f, -0.3f, 0.5f, 0.99f})
        for (float g : {-0.9f, 0.2f, 0.7f}) {
            const float a = i1.run_floats(*t1.entry, {c, g}).at(0);
            const float b = i5.run_floats(*t5.entry, {c, g}).at(0);
            CHECK(a == b);
        }
}
