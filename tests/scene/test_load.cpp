// brume::scene_io::parse_scene / load_scene: defaults for absent keys, and every class of bad
// input reported with the source, the JSON path and what is allowed.
#include "scene_test.hpp"

#include <string>

using namespace scene_test;
namespace sc = brume::scenes;
using brume::scene_io::parse_scene;

namespace {

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("absent keys take their documented defaults") {
    const sc::scene s = parse_scene(minimal(), ".");
    const sc::scene d;
    const auto& box = std::get<sc::homogeneous_box>(s.medium);
    CHECK(box.sigma_a == 0.1);
    CHECK(box.sigma_s == 1.0);
    CHECK(box.bounds.min == sc::vec3(-1));
    CHECK(box.bounds.max == sc::vec3(1));
    CHECK(std::holds_alternative<sc::isotropic>(s.phase));
    CHECK(!s.light.sun_light);
    CHECK(!s.light.ambient);
    CHECK(std::holds_alternative<sc::no_emission>(s.emission));
    CHECK(s.march.steps == 64);
    CHECK(s.march.exit_transmittance == 0.01);
    CHECK(std::get<double>(s.march.offset) == 0.5);
    CHECK(s.camera.eye == sc::vec3(0, 0, 3));
    CHECK(s.camera.fov_y == 45);
    CHECK(s.image.width == 96);
    CHECK(s.image.height == 64);
    CHECK(s.background == sc::vec3(0));
    CHECK(s.tweakable.empty());

    // Inside a present object, each absent key keeps its own default.
    const sc::scene t = parse_scene(minimal(R"(, "light": {"sun": {"intensity": 3}},
        "phase": {"type": "dual_lobe", "g2": 0.1}, "emission": {"type": "blackbody", "kelvin_hi": 3000},
        "march": {"offset": "jitter"})",
                                            R"({"type": "height_fog", "scale_height": 2})"),
                                    ".");
    const auto& fog = std::get<sc::height_fog>(t.medium);
    CHECK(fog.scale_height == 2);
    CHECK(fog.sigma_s == 0.1);
    CHECK(!fog.bounds);
    REQUIRE(t.light.sun_light);
    CHECK(t.light.sun_light->intensity == 3);
    CHECK(t.light.sun_light->shadow_steps == 8);
    CHECK(t.light.sun_light->direction == sc::vec3(0, 1, 0));
    const auto& lobes = std::get<sc::dual_lobe>(t.phase);
    CHECK(lobes.g1 == 0.8);
    CHECK(lobes.g2 == 0.1);
    CHECK(lobes.blend == 0.2);
    const auto& bb = std::get<sc::blackbody>(t.emission);
    CHECK(bb.kelvin_hi == 3000);
    CHECK(bb.kelvin_lo == 800);
    CHECK(bb.lut_size == 256);
    CHECK(std::holds_alternative<sc::jittered>(t.march.offset));
}

TEST_CASE("the version field is required and must be 1") {
    CHECK(load_error_of(R"({"medium": {"type": "homogeneous"}})") ==
          "t.json: brume_scene: missing; a scene file starts with \"brume_scene\": 1");
    CHECK(load_error_of(R"({"brume_scene": 2, "medium": {"type": "homogeneous"}})") ==
          "t.json: brume_scene: version 2 is not supported; this build reads version 1");
    CHECK(load_error_of(R"({"brume_scene": "1", "medium": {"type": "homogeneous"}})") ==
          "t.json: brume_scene: expected the version integer 1, got string \"1\"");
    CHECK(load_error_of(R"({"brume_scene": 1})") ==
          "t.json: medium: missing; every scene has a medium");
}

TEST_CASE("an unknown key is named with the valid keys and the nearest one") {
    CHECK(load_error_of(minimal(R"(, "camra": {})")) ==
          "t.json: camra: unknown key in a brume scene; valid keys: background, brume_scene, "
          "camera, emission, "
          "image, light, march, medium, phase, tweakable; did you mean 'camera'?");
    CHECK(load_error_of(minimal("", R"({"type": "homogeneous", "sigma": 1})")) ==
          "t.json: medium.sigma: unknown key in the medium of type 'homogeneous'; valid keys: box, "
          "sigma_a, "
          "sigma_s, type; did you mean 'sigma_a'?");
    // A key of another variant is unknown in this one.
    CHECK(contains(load_error_of(minimal("", R"({"type": "homogeneous", "scale_height": 1})")),
                   "t.json: medium.scale_height: unknown key in the medium of type 'homogeneous'"));
    CHECK(contains(load_error_of(minimal(R"(, "light": {"sun": {"color": [1, 1, 1]}})")),
                   "t.json: light.sun.color: unknown key in the sun; valid keys: colour, "
                   "direction, intensity, "
                   "shadow_steps; did you mean 'colour'?"));
    CHECK(load_error_of(minimal(R"(, "march": {"xyzzy": 1})")) ==
          "t.json: march.xyzzy: unknown key in the march; valid keys: density_cutoff, "
          "exit_transmittance, integrator, offset, shadow_distance, span, steps");
    CHECK(load_error_of(minimal("", R"({"type": "homogenous"})")) ==
          "t.json: medium.type: 'homogenous' is not one of: homogeneous, height_fog, grid, noise; "
          "did you mean "
          "'homogeneous'?");
    CHECK(load_error_of(minimal("", R"({"sigma_a": 1})")) ==
          "t.json: medium.type: missing; one of: homogeneous, height_fog, grid, noise");
}

TEST_CASE("a value of the wrong type is named by its path") {
    CHECK(load_error_of(minimal("", R"({"type": "homogeneous", "sigma_a": "0.1"})")) ==
          "t.json: medium.sigma_a: expected a number, got string \"0.1\"");
    CHECK(load_error_of(minimal(R"(, "camera": {"eye": [0, 1]})")) ==
          "t.json: camera.eye: expected an array of 3 numbers, got array [0,1]");
    CHECK(load_error_of(minimal(R"(, "camera": {"eye": [0, true, 1]})")) ==
          "t.json: camera.eye[1]: expected a number, got boolean true");
    CHECK(load_error_of(minimal(R"(, "march": {"steps": 12.5})")) ==
          "t.json: march.steps: expected an integer, got number 12.5");
    CHECK(load_error_of(minimal(R"(, "march": {"offset": [0.5]})")) ==
          "t.json: march.offset: expected a number in [0, 1] or the string 'jitter', got array "
          "[0.5]");
    CHECK(load_error_of(minimal(R"(, "march": {"offset": "random"})")) ==
          "t.json: march.offset: 'random' is not one of: jitter");
    CHECK(load_error_of(minimal(R"(, "image": 5)")) ==
          "t.json: image: expected an object (the image), got number 5");
    CHECK(load_error_of(minimal(R"(, "tweakable": "medium.sigma_a")")) ==
          "t.json: tweakable: expected an array of value paths, got string \"medium.sigma_a\"");
    CHECK(load_error_of(minimal(R"(, "march": {"steps": 1e20})")) ==
          "t.json: march.steps: expected an integer in the int range, got number 1e+20");
    CHECK(contains(load_error_of("[1, 2"), "t.json: [2]: line 1, column 6: not valid JSON: "));
    CHECK(load_error_of("[1, 2]") == "t.json: expected an object (a brume scene), got array [1,2]");
    // An integral number written as a float is an integer.
    CHECK(parse_scene(minimal(R"(, "march": {"steps": 32.0})"), ".").march.steps == 32);
}

TEST_CASE("a value out of range is named by its path with the allowed range") {
    CHECK(load_error_of(minimal("", R"({"type": "height_fog", "scale_height": -1})")) ==
          "t.json: medium.scale_height: must be finite and > 0, got -1");
    CHECK(load_error_of(minimal(R"(, "phase": {"type": "henyey_greenstein", "g": -1.5})")) ==
          "t.json: phase.g: must be in (-1, 1), got -1.5");
    CHECK(load_error_of(minimal(R"(, "march": {"steps": 0})")) ==
          "t.json: march.steps: must be an integer in [1, 16384], got 0");
    CHECK(load_error_of(minimal(R"(, "image": {"width": 10000})")) ==
          "t.json: image.width: must be an integer in [1, 8192], got 10000");
    CHECK(contains(
        load_error_of(minimal("", R"({"type": "homogeneous", "sigma_s": 1e999})")),
        "t.json: medium.sigma_s: line 1, column 65: the number '1e999' does not fit a double"));
    CHECK(load_error_of(minimal(R"(, "light": {"sun": {"direction": [1, 1, 0]}})")) ==
          "t.json: light.sun.direction: must have unit length (within 0.0001), got length "
          "1.4142135623730951; "
          "normalised it is (0.7071067811865475, 0.7071067811865475, 0)");
}

TEST_CASE("tweakable entries are checked against the scene's values") {
    const sc::scene s =
        parse_scene(minimal(R"(, "tweakable": ["medium.sigma_s", "camera.fov_y"])"), ".");
    CHECK(s.tweakable == std::set<std::string>{"camera.fov_y", "medium.sigma_s"});
    const std::string e =
        load_error_of(minimal(R"(, "tweakable": ["medium.sigma_s", "medium.sigma_z"])"));
    CHECK(contains(e,
                   "t.json: tweakable[1]: 'medium.sigma_z' is not a tweakable value of this scene; "
                   "it offers: "));
    CHECK(contains(e, "did you mean 'medium.sigma_a'?"));
    CHECK(contains(load_error_of(minimal(R"(, "tweakable": ["image.width"])")),
                   "t.json: tweakable[0]: 'image.width' is not a tweakable value"));
    CHECK(load_error_of(minimal(R"(, "tweakable": [3])")) ==
          "t.json: tweakable[0]: expected a value path string, got number 3");
}

TEST_CASE("load_scene names the file it cannot open") {
    const fs::path missing = scratch("load_missing") / "nope.json";
    CHECK(error_of<brume::scene_io::load_error>([&] {
              (void)brume::scene_io::load_scene(missing);
          }) == missing.string() + ": the scene file cannot be opened (No such file or directory)");
    const fs::path bad = missing.parent_path() / "bad.json";
    write_text(bad, minimal(R"(, "march": {"steps": -4})"));
    CHECK(error_of<brume::scene_io::load_error>([&] { (void)brume::scene_io::load_scene(bad); }) ==
          bad.string() + ": march.steps: must be an integer in [1, 16384], got -4");
}

TEST_CASE("march.span marches a grid over its content or its box: other values are refused") {
    CHECK(parse_scene(minimal(), ".").march.span == sc::march_span::content);
    CHECK(parse_scene(minimal(R"(, "march": {"span": "box"})"), ".").march.span ==
          sc::march_span::box);
    CHECK(parse_scene(minimal(R"(, "march": {"span": "content"})"), ".").march.span ==
          sc::march_span::content);
    CHECK(load_error_of(minimal(R"(, "march": {"span": "hull"})")) ==
          "t.json: march.span: 'hull' is not one of: content, box");
}

TEST_CASE("march.integrator picks brume's march or a recipe baseline: other names are refused") {
    const sc::scene d = parse_scene(minimal(), ".");
    CHECK(d.march.integrator == sc::integrator::brume);
    CHECK(d.march.density_cutoff == 0.001);
    CHECK(d.march.shadow_distance == 0.3);
    const sc::scene r = parse_scene(
        minimal(
            R"(, "march": {"integrator": "recipe", "density_cutoff": 0.01, "shadow_distance": 0.5})"),
        ".");
    CHECK(r.march.integrator == sc::integrator::recipe);
    CHECK(r.march.density_cutoff == 0.01);
    CHECK(r.march.shadow_distance == 0.5);
    CHECK(parse_scene(minimal(R"(, "march": {"integrator": "recipe_marched_shadow"})"), ".")
              .march.integrator == sc::integrator::recipe_marched_shadow);
    CHECK(load_error_of(minimal(R"(, "march": {"integrator": "seed"})")) ==
          "t.json: march.integrator: 'seed' is not one of: brume, recipe, recipe_marched_shadow");
    CHECK(contains(load_error_of(minimal(R"(, "march": {"shadow_distance": 0})")),
                   "march.shadow_distance: must be finite and > 0, got 0"));
    CHECK(contains(load_error_of(minimal(R"(, "march": {"density_cutoff": -1})")),
                   "march.density_cutoff: must be finite and >= 0, got -1"));
}
