// brume_add_shaders' generator pieces (brume/codegen/embed.hpp, describe_trace.hpp): the header
// embedding the shaders, a project's registered kernels and external definitions. Each test
// case runs in a process of its own (CTest), so registrations do not leak between cases.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include <brume/brume.hpp>

#include "brume/codegen/describe_trace.hpp"
#include "brume/codegen/embed.hpp"
#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"

namespace embed = brume::codegen::embed;
using brume::codegen::Error;

namespace {

/// A project's density: brume_density = 2 + p.x (distinctive text in the shader).
struct slope_medium {
    using external = brume::ext::density;
    template <class F>
    static F evaluate(const brume::vec3<F>& p) {
        return F(2) + p.x;
    }
};

/// A pixel kernel reading an external without a registered definition.
struct shadowed_pixel {
    static constexpr const char* name = "shadowed_pixel";
    static constexpr bool boundary = false;
    static brume::kernel::description describe() {
        namespace k = brume::kernel;
        return {.params = {k::integer("x", 0, 3), k::integer("y", 0, 3), k::integer("width", 4, 4),
                           k::integer("height", 4, 4)}};
    }
    static void evaluate(auto& a) {
        using F = brume::kernel::scalar_of<decltype(a)>;
        auto x = a.i();
        auto y = a.i();
        (void)a.i();
        (void)a.i();
        auto sigma = a.external(brume::ext::sigma_t{});
        F s = sigma(brume::vec3<F>(F(x), F(y), F(0)));
        a.out(brume::vec4<F>(s, s, s, F(1)));
    }
};

/// A kernel that takes brume's name.
struct hg_phase_again {
    static constexpr const char* name = "hg_phase";
    static constexpr bool boundary = false;
    static brume::kernel::description describe() {
        return {.params = {brume::kernel::real("c", brume::kernel::uniform(-1, 1))}};
    }
    static void evaluate(auto& a) { a.out(a.f()); }
};

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("brume_add_shaders formats are glsl and spirv, and an unknown one is named") {
    CHECK_NOTHROW(embed::check_formats({"glsl", "spirv"}));
    CHECK_THROWS_WITH_AS(embed::check_formats({"glsl", "hlsl"}),
                         "unknown format 'hlsl'; the formats are: glsl, spirv", Error);
    CHECK_THROWS_AS(embed::check_formats({}), Error);
}

TEST_CASE("the embedded header holds each file's text, interface and all, once") {
    const std::vector<embed::item> set = embed::kernel_set("phase_set", {"hg_phase"}, {"glsl", "spirv"});
    REQUIRE(set.size() == 2);
    CHECK(set[0].file == "phase_set.glsl");
    CHECK(contains(set[0].glsl, "float brume_hg_phase(float cos_theta, float g)"));
    CHECK(set[1].spirv.at(0) == 0x07230203u);
    const std::string h = embed::header("app::shaders", set);
    CHECK(contains(h, "namespace app::shaders {"));
    CHECK(contains(h, "inline constexpr brume::embedded::shader phase_set_glsl = {"));
    CHECK(contains(h, "inline constexpr std::uint32_t phase_set_spv_words[] = {"));
    CHECK(contains(h, "\"float brume_hg_phase(float cos_theta, float g) {\\n\""));
    CHECK(contains(h, "all[] = {&phase_set_glsl, &phase_set_spv};"));
    CHECK_FALSE(contains(embed::header("app", set, true), "all[]"));
    CHECK_THROWS_AS(embed::header("not a namespace", set), Error);
    std::vector<embed::item> twice = {set[0], set[0]};
    CHECK_THROWS_AS(embed::header("app", twice), Error);
}

TEST_CASE("a registered external definition defines brume_density in the snippet and modules") {
    // Without it the snippet only declares brume_density.
    const std::string before = brume::codegen::build_library({"march_density_box"}).glsl;
    CHECK_FALSE(contains(before, "float brume_density(vec3 p) {"));
    brume::codegen::register_extern_definition<slope_medium>();
    const brume::codegen::Library lib = brume::codegen::build_library({"march_density_box"});
    CHECK(contains(lib.glsl, "float brume_density(vec3 p) {"));
    CHECK(contains(lib.glsl, "return 2.0 + p.x;"));
    std::string what;
    const auto check = brume::codegen::validate_library(lib, &what);
    CHECK_MESSAGE(check.ok, what << ": " << check.log);
    // The kernel's SPIR-V module takes it instead of the reference media.
    const auto km = brume::codegen::build_kernel_module("march_density_box");
    CHECK(contains(km.compute.glsl, "return 2.0 + p.x;"));
    CHECK_THROWS_AS(brume::codegen::register_extern_definition<slope_medium>(), Error);
}

TEST_CASE("a registered pixel kernel needs every external it reaches defined") {
    brume::codegen::register_kernel<shadowed_pixel>();
    CHECK(embed::is_pixel_kernel("shadowed_pixel"));
    CHECK_FALSE(embed::is_pixel_kernel("hg_phase"));
    CHECK(embed::registered_user_kernels() == std::vector<std::string>{"shadowed_pixel"});
    CHECK_THROWS_WITH_AS(embed::pixel_kernel("shadowed_pixel", {"glsl"}),
                         doctest::Contains("no registered definition defines: brume_sigma_t"), Error);
    CHECK_THROWS_WITH_AS(embed::pixel_kernel("hg_phase", {"glsl"}),
                         doctest::Contains("is not a pixel entry"), Error);
}

TEST_CASE("a registered kernel may not take a brume kernel's name") {
    CHECK_THROWS_WITH_AS(brume::codegen::register_kernel<hg_phase_again>(),
                         doctest::Contains("brume has a kernel of that name"), Error);
}
