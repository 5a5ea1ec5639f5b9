// Described structs (BRUME_STRUCT) crossing the tracer: function parameters and results as
// GLSL structs, loop and if_stmt state, entry inputs/outputs and uniforms flattened into leaf
// fields, traced constants of native structs; interpretation equals native float.
#include <doctest/doctest.h>

#include <brume/brume.hpp>

#include "brume/codegen/shader_tools.hpp"
#include "helpers.hpp"

using namespace codegen_test;
namespace st = brume::codegen::shader_tools;

namespace brume::struct_test {

// A march-like loop whose state is a described struct, with a branch on a struct state too.
template <class F>
march_result<F> absorb(const ray<F>& r, F sigma, int_t<F> steps) {
    march_result<F> start{vec3<F>(F(0)), F(1)};
    return bounded_loop<F>(steps, start, [&](int_t<F> i, march_result<F>& s) {
        vec3<F> p = r.origin + r.direction * (F(i) * F(0.25));
        F density = max(F(1) - dot(p, p), F(0));
        s = if_stmt<F>(density > F(0), s, [&](march_result<F>& m) {
            m.radiance = m.radiance + vec3<F>(density) * m.transmittance;
            m.transmittance = m.transmittance * exp(-sigma * density);
        });
        return s.transmittance > F(0.05);
    });
}

// A struct of described structs: what march_density_box takes besides the ray, and a pixel
// that takes it whole.
template <class F>
struct cloud_scene {
    pinhole_camera<F> camera;
    vec3<F> box_min;
    vec3<F> box_max;
    march_settings<F> settings;
    density_medium<F> medium;
    directional_light<F> light;
};
BRUME_STRUCT(cloud_scene, camera, box_min, box_max, settings, medium, light)

template <class F>
vec4<F> render_cloud_pixel(int_t<F> x, int_t<F> y, int_t<F> width, int_t<F> height,
                           const cloud_scene<F>& scene) {
    ray<F> view = camera_ray(scene.camera, x, y, width, height);
    march_result<F> m =
        march_density_box(view, scene.box_min, scene.box_max, scene.settings, scene.medium,
                          scene.light, [](const vec3<F>& p) { return cloud_density<F>(p); });
    return vec4<F>(m.radiance.x, m.radiance.y, m.radiance.z, m.transmittance);
}

// A struct holding a different layout under a name already used by brume::ray.
namespace other {
template <class F>
struct ray {
    F t;
};
BRUME_STRUCT(ray, t)
}  // namespace other

}  // namespace brume::struct_test

using namespace brume::struct_test;

namespace {

template <class F>
brume::ray<F> test_ray(int k) {
    const float a = 0.37f * static_cast<float>(k);
    return {brume::vec3<F>(F(-2.5f + 0.1f * k), F(0.3f * std::sin(a)), F(0.2f)),
            brume::vec3<F>(F(1.0f), F(0.05f * k - 0.3f), F(-0.1f))};
}

std::vector<float> flat(const brume::ray<float>& r) {
    return {r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y, r.direction.z};
}

}  // namespace

TEST_CASE("BRUME_STRUCT describes names and fields in order") {
    using brume::ray;
    static_assert(brume::described<ray<float>>);
    static_assert(brume::described<brume::struct_test::cloud_scene<double>>);
    static_assert(!brume::described<float>);
    static_assert(!brume::described<glm::vec3>);
    CHECK(std::string(brume::struct_name<ray<float>>()) == "ray");
    CHECK(brume::field_count<brume::struct_test::cloud_scene<float>>() == 6);
    ray<float> r{{1, 2, 3}, {4, 5, 6}};
    std::string names;
    float sum = 0;
    brume::for_each_field(r, [&](const char* n, glm::vec3& v) {
        names += std::string(n) + ";";
        sum += v.x;
        v.y = -1;  // a reference: the struct is modified
    });
    CHECK(names == "origin;direction;");
    CHECK(sum == 5.0f);
    CHECK(r.origin.y == -1.0f);
    CHECK(r.direction.y == -1.0f);
}

TEST_CASE("structs cross a function boundary as GLSL structs and round-trip exactly") {
    Module m;
    Entry e(m, "t");
    brume::ray<Float> r{e.input<Vec3>("origin"), e.input<Vec3>("direction")};
    const Vec3 lo(Float(-1)), hi(Float(1));
    auto span = function(
        "hit_box", {"r", "lo", "hi"},
        [](const brume::ray<Float>& rr, const Vec3& a, const Vec3& b) {
            return brume::intersect_box(rr, a, b);
        },
        r, lo, hi);
    // The struct result passes on whole to another function.
    Float width = function(
        "span_width", {"s"},
        [](const brume::box_interval<Float>& s) {
            return select(s.hit, s.t_exit - max(s.t_enter, Float(0)), Float(0));
        },
        span);
    e.output("span", span);  // an entry output: flattened into span_t_enter, span_t_exit, span_hit
    e.output("width", width);
    e.finish();
    const Function& entry = e.function();
    REQUIRE(entry.outputs.size() == 4);
    CHECK(entry.outputs[0].name == "span_t_enter");
    CHECK(entry.outputs[2].name == "span_hit");
    CHECK(entry.outputs[2].shape.type == Type::Bool);

    const Function* hit = m.find_by_name("hit_box");
    REQUIRE(hit != nullptr);
    CHECK(hit->params[0].structure != none);
    CHECK(hit->params[0].width() == 6);
    CHECK(hit->outputs[0].structure != none);
    const std::string lib = emit_library(m, m.order);
    CHECK(lib.find("struct brume_ray {\n    vec3 origin;\n    vec3 direction;\n};\n") !=
          std::string::npos);
    CHECK(lib.find("struct brume_box_interval {\n    float t_enter;\n    float t_exit;\n    bool "
                   "hit;\n};\n") != std::string::npos);
    CHECK(lib.find("brume_box_interval brume_hit_box(brume_ray r, vec3 lo, vec3 hi) {") !=
          std::string::npos);
    CHECK(lib.find("float brume_span_width(brume_box_interval s) {") != std::string::npos);
    CHECK(lib.find("r.origin.x") != std::string::npos);
    CHECK(count_substr(lib, "struct brume_ray {") == 1);

    // The caller passes the call's struct result on by name.
    const std::string main_text = emit_compute_shader(m, entry).glsl;
    CHECK(main_text.find("brume_span_width(t0)") != std::string::npos);

    Interpreter in(m);
    for (int k = 0; k < 40; ++k) {
        const brume::ray<float> nr = test_ray<float>(k);
        const brume::box_interval<float> want =
            brume::intersect_box(nr, glm::vec3(-1), glm::vec3(1));
        const std::vector<std::uint32_t> got = in.run(entry, [&] {
            std::vector<std::uint32_t> bits;
            for (float f : flat(nr)) bits.push_back(float_bits(f));
            return bits;
        }());
        REQUIRE(got.size() == 4);
        CHECK(same_float(bits_float(got[0]), want.t_enter));
        CHECK(same_float(bits_float(got[1]), want.t_exit));
        CHECK((got[2] != 0) == want.hit);
        const float w = want.hit ? want.t_exit - brume::max(want.t_enter, 0.0f) : 0.0f;
        CHECK(same_float(bits_float(got[3]), w));
    }
}

TEST_CASE("a described struct is loop state and if_stmt state, interpretation equals native") {
    Module m;
    Entry e(m, "t");
    brume::ray<Float> r{e.input<Vec3>("origin"), e.input<Vec3>("direction")};
    Float sigma = e.input<Float>("sigma");
    e.output("m", function(
                      "absorb", {"r", "sigma", "steps"},
                      [](const brume::ray<Float>& rr, Float s, Int n) { return absorb(rr, s, n); },
                      r, sigma, Int(24)));
    e.finish();
    const std::string lib = emit_library(m, m.order);
    CHECK(lib.find("brume_march_result brume_absorb(brume_ray r, float sigma, int steps) {") !=
          std::string::npos);
    CHECK(lib.find("if (") != std::string::npos);
    Interpreter in(m);
    for (int k = 0; k < 30; ++k) {
        const brume::ray<float> nr = test_ray<float>(k);
        const float sg = 0.5f + 0.25f * static_cast<float>(k % 7);
        const brume::march_result<float> want = absorb(nr, sg, 24);
        std::vector<float> args = flat(nr);
        args.push_back(sg);
        const std::vector<float> got = in.run_floats(e.function(), args);
        REQUIRE(got.size() == 4);
        CHECK(same_float(got[0], want.radiance.x));
        CHECK(same_float(got[1], want.radiance.y));
        CHECK(same_float(got[2], want.radiance.z));
        CHECK(same_float(got[3], want.transmittance));
    }
}

TEST_CASE("nested structs: the cloud pixel takes the scene struct, equals the native pixel") {
    Module m;
    Entry e(m, "cloud");
    Int x = e.input<Int>("x"), y = e.input<Int>("y");
    const brume::struct_test::cloud_scene<float> native = [] {
        brume::struct_test::cloud_scene<float> s{};
        s.camera = {{0.0f, 0.3f, 3.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 0.42f};
        s.box_min = glm::vec3(-1);
        s.box_max = glm::vec3(1);
        s.settings = {16, 0.5f, 0.01f};
        s.medium = {0.2f, 6.0f, 0.2f, 3};
        s.light = {{-0.48f, 0.6f, 0.64f}, {24.0f, 22.8f, 21.0f}};
        return s;
    }();
    // The scene as traced constants, generically, field by field.
    const brume::struct_test::cloud_scene<Float> scene = traced_constant(native);
    CHECK(e.function().nodes[scene.settings.steps.node()].op == Op::Const);
    CHECK(e.function().nodes[scene.light.irradiance.y.node()].aux == float_bits(22.8f));
    e.output("pixel",
             function(
                 "render_cloud_pixel", {"x", "y", "width", "height", "scene"},
                 [](Int px, Int py, Int w, Int h, const brume::struct_test::cloud_scene<Float>& s) {
                     return brume::struct_test::render_cloud_pixel(px, py, w, h, s);
                 },
                 x, y, Int(24), Int(16), scene));
    e.finish();

    const Function* f = m.find_by_name("render_cloud_pixel");
    REQUIRE(f != nullptr);
    REQUIRE(f->params.size() == 5);
    CHECK(f->params[4].name == "scene");
    CHECK(f->params[4].width() == 29);
    const std::string lib = emit_library(m, m.order);
    CHECK(lib.find("vec4 brume_render_cloud_pixel(int x, int y, int width, int height, "
                   "brume_cloud_scene scene) {") != std::string::npos);
    // Declared once each, nested structs before the structs that hold them.
    const std::size_t camera_at = lib.find("struct brume_pinhole_camera {");
    const std::size_t scene_at = lib.find("struct brume_cloud_scene {");
    REQUIRE(camera_at != std::string::npos);
    REQUIRE(scene_at != std::string::npos);
    CHECK(camera_at < scene_at);
    CHECK(lib.find("    brume_pinhole_camera camera;\n") != std::string::npos);
    CHECK(lib.find("scene.camera.eye.x") != std::string::npos);
    for (const char* s : {"struct brume_pinhole_camera {", "struct brume_march_settings {",
                          "struct brume_density_medium {", "struct brume_directional_light {",
                          "struct brume_cloud_scene {"})
        CHECK_MESSAGE(count_substr(lib, s) == 1, s);

    Interpreter in(m);
    for (auto [px, py] : {std::pair{12, 8}, std::pair{10, 5}, std::pair{0, 0}, std::pair{15, 9}}) {
        const glm::vec4 want =
            brume::struct_test::render_cloud_pixel<float>(px, py, 24, 16, native);
        const std::vector<std::uint32_t> got =
            in.run(e.function(), {static_cast<std::uint32_t>(px), static_cast<std::uint32_t>(py)});
        REQUIRE(got.size() == 4);
        for (int c = 0; c < 4; ++c) CHECK(same_float(bits_float(got[c]), want[c]));
    }

    // Valid in both dialects.
    const std::string es = emit_es_fragment_shader(m, e.function()).glsl;
    const st::Check ces = st::check_glsl_es(es, st::Stage::Fragment);
    CHECK_MESSAGE(ces.ok, ces.log);
    std::vector<std::uint32_t> words;
    std::string log;
    const std::string vk = emit_compute_shader(m, e.function()).glsl;
    REQUIRE_MESSAGE(st::compile_spirv(vk, st::Stage::Compute, "main", words, log), log);
    const st::Check v = st::validate_spirv(words);
    CHECK_MESSAGE(v.ok, v.log);
}

TEST_CASE("struct inputs and uniforms are flattened into leaf fields by name") {
    Module m;
    Entry e(m, "t");
    auto light = uniform<brume::directional_light<Float>>("sun");
    auto cam = e.input<brume::pinhole_camera<Float>>("cam");
    e.output("o", dot(light.to_light, cam.eye) + cam.tan_half_fov_y);
    e.finish();
    REQUIRE(m.uniforms.size() == 2);
    CHECK(m.uniforms[0].name == "sun_to_light");
    CHECK(m.uniforms[1].name == "sun_irradiance");
    const Function& f = e.function();
    REQUIRE(f.params.size() == 4);
    CHECK(f.params[0].name == "cam_eye");
    CHECK(f.params[3].name == "cam_tan_half_fov_y");
    CHECK(f.flat_params() == 10);
    Interpreter in(m);
    in.uniforms = {{float_bits(1), float_bits(2), float_bits(3)}, {0, 0, 0}};
    std::vector<float> args(10, 0.0f);
    args[0] = 4, args[1] = 5, args[2] = 6, args[9] = 0.5f;
    CHECK(in.run_floats(f, args).at(0) == 32.5f);
    const std::string es = emit_es_fragment_shader(m, f).glsl;
    const st::Check ces = st::check_glsl_es(es, st::Stage::Fragment);
    CHECK_MESSAGE(ces.ok, ces.log);
}

TEST_CASE("two different structs under one name are an error") {
    Module m;
    Entry e(m, "t");
    Vec3 p = e.input<Vec3>("p");
    (void)function(
        "a", {"r"}, [](const brume::ray<Float>& r) { return r.origin.x; }, brume::ray<Float>{p, p});
    CHECK_THROWS_WITH_AS(
        (void)function(
            "b", {"r"}, [](const other::ray<Float>& r) { return r.t; }, other::ray<Float>{p.x}),
        doctest::Contains("two different structs are both named 'ray'"), Error);
}

TEST_CASE("traced_constant maps every native field to its literal") {
    Module m;
    Entry e(m, "t");
    const brume::density_medium<float> native{0.1f, 1e-30f, -0.25f, 7};
    const brume::density_medium<Float> traced = traced_constant(native);
    const Function& f = e.function();
    CHECK(f.nodes[traced.sigma_a.node()].aux == float_bits(0.1f));
    CHECK(f.nodes[traced.sigma_s.node()].aux == float_bits(1e-30f));
    CHECK(f.nodes[traced.hg_g.node()].aux == float_bits(-0.25f));
    CHECK(static_cast<std::int32_t>(f.nodes[traced.shadow_steps.node()].aux) == 7);
    const brume::box_interval<double> b{0.5, 2.0, true};
    const brume::box_interval<Float> tb = traced_constant(b);
    CHECK(f.nodes[tb.hit.node()].type == Type::Bool);
    CHECK(f.nodes[tb.hit.node()].aux == 1);
    e.output("x", traced.sigma_a);
    e.finish();
}

TEST_CASE("a field of a struct parameter passed on whole is written by its path") {
    Module m;
    Function& f = trace<Vec3, Vec3>(m, "lit", {"to_light", "irradiance"}, [](Vec3 a, Vec3 b) {
        return function(
            "sun_power", {"light"},
            [](const brume::directional_light<Float>& l) {
                return function(
                    "sum3", {"v"}, [](const Vec3& v) { return v.x + v.y + v.z; }, l.irradiance);
            },
            brume::directional_light<Float>{a, b});
    });
    (void)f;
    const std::string lib = emit_library(m, m.order);
    CHECK(lib.find("float brume_sun_power(brume_directional_light light) {\n"
                   "    return brume_sum3(light.irradiance);\n}\n") != std::string::npos);
    CHECK(lib.find("return brume_sun_power(brume_directional_light(to_light, irradiance));") !=
          std::string::npos);
}
