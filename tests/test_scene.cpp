// brume::scenes (include/brume/scene.hpp): the defaults are a valid scene, every value with a
// domain is checked and named by its path, and the tweakable paths follow the chosen variants.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <brume/scene.hpp>

namespace sc = brume::scenes;

namespace {

/// The message validate() gives for `s`, or "" when it passes.
std::string problem(const sc::scene& s) {
    try {
        sc::validate(s);
    } catch (const sc::scene_error& e) {
        return e.what();
    }
    return "";
}

std::string problem_with(const std::function<void(sc::scene&)>& change) {
    sc::scene s;
    change(s);
    return problem(s);
}

}  // namespace

TEST_CASE("the default scene and the default of every variant validate") {
    CHECK(problem(sc::scene{}) == "");
    for (const sc::medium& m : {sc::medium{sc::homogeneous_box{}}, sc::medium{sc::height_fog{}},
                                sc::medium{sc::noise_cloud{}}}) {
        sc::scene s;
        s.medium = m;
        s.phase = sc::dual_lobe{};
        s.emission = sc::blackbody{};
        s.light.sun_light = sc::sun{};
        s.light.ambient = sc::vec3(0.1);
        s.march.offset = sc::jittered{};
        CHECK(problem(s) == "");
    }
    sc::density_grid g;
    g.densities = {0.5f};
    sc::scene s;
    s.medium = g;
    CHECK(problem(s) == "");
}

TEST_CASE("validate names the field, the allowed range and the value") {
    CHECK(problem_with([](sc::scene& s) {
              sc::height_fog f;
              f.scale_height = -1;
              s.medium = f;
          }) == "medium.scale_height: must be finite and > 0, got -1");
    CHECK(problem_with([](sc::scene& s) {
              std::get<sc::homogeneous_box>(s.medium).sigma_s = -0.5;
          }) == "medium.sigma_s: must be finite and >= 0, got -0.5");
    CHECK(problem_with([](sc::scene& s) {
              std::get<sc::homogeneous_box>(s.medium).sigma_a =
                  std::numeric_limits<double>::infinity();
          }) == "medium.sigma_a: must be finite and >= 0, got inf");
    CHECK(problem_with(
              [](sc::scene& s) { std::get<sc::homogeneous_box>(s.medium).bounds.max.y = -2; }) ==
          "medium.box: min must be below max in every component, got min (-1, -1, -1) and max (1, "
          "-2, 1)");
    CHECK(problem_with([](sc::scene& s) { s.phase = sc::henyey_greenstein{1.0}; }) ==
          "phase.g: must be in (-1, 1), got 1");
    CHECK(problem_with([](sc::scene& s) {
              s.phase = sc::dual_lobe{0.5, -0.2, 1.5};
          }) == "phase.blend: must be in [0, 1], got 1.5");
    CHECK(problem_with([](sc::scene& s) {
              s.phase = sc::dual_lobe{0.5, -1.0, 0.5};
          }) == "phase.g2: must be in (-1, 1), got -1");
    CHECK(problem_with([](sc::scene& s) { s.march.steps = 0; }) ==
          "march.steps: must be an integer in [1, 16384], got 0");
    CHECK(problem_with([](sc::scene& s) { s.march.exit_transmittance = 2; }) ==
          "march.exit_transmittance: must be in [0, 1], got 2");
    CHECK(problem_with([](sc::scene& s) { s.march.offset = -0.1; }) ==
          "march.offset: must be in [0, 1], got -0.1");
    CHECK(problem_with([](sc::scene& s) { s.camera.fov_y = 180; }) ==
          "camera.fov_y: must be in (0, 180), got 180");
    CHECK(problem_with([](sc::scene& s) { s.camera.target = s.camera.eye; }) ==
          "camera.target: must differ from camera.eye, both are (0, 0, 3)");
    CHECK(problem_with([](sc::scene& s) { s.camera.up = sc::vec3(0, 0, 2); }) ==
          "camera.up: must not be parallel to target - eye (0, 0, -3), got (0, 0, 2)");
    CHECK(problem_with([](sc::scene& s) { s.camera.up = sc::vec3(0); }) ==
          "camera.up: must be non-zero");
    CHECK(problem_with([](sc::scene& s) { s.image.width = 8193; }) ==
          "image.width: must be an integer in [1, 8192], got 8193");
    CHECK(problem_with([](sc::scene& s) { s.image.height = 0; }) ==
          "image.height: must be an integer in [1, 8192], got 0");
    CHECK(problem_with([](sc::scene& s) { s.background.z = -1; }) ==
          "background[2]: must be finite and >= 0, got -1");
    CHECK(problem_with([](sc::scene& s) { s.light.ambient = sc::vec3(0.1, std::nan(""), 0); }) ==
          "light.ambient[1]: must be finite and >= 0, got nan");
}

TEST_CASE("validate checks the sun, the emission and the procedural noise") {
    CHECK(problem_with([](sc::scene& s) {
              s.light.sun_light = sc::sun{};
              s.light.sun_light->direction = sc::vec3(0, 2, 0);
          }) ==
          "light.sun.direction: must have unit length (within 0.0001), got length 2; normalised it "
          "is "
          "(0, 1, 0)");
    CHECK(problem_with([](sc::scene& s) {
              s.light.sun_light = sc::sun{};
              s.light.sun_light->direction = sc::vec3(0);
          }) == "light.sun.direction: must have unit length (within 0.0001), got length 0");
    CHECK(problem_with([](sc::scene& s) {
              s.light.sun_light = sc::sun{};
              s.light.sun_light->shadow_steps = 0;
          }) == "light.sun.shadow_steps: must be an integer in [1, 1024], got 0");
    CHECK(problem_with([](sc::scene& s) {
              s.light.sun_light = sc::sun{};
              s.light.sun_light->intensity = -3;
          }) == "light.sun.intensity: must be finite and >= 0, got -3");
    CHECK(problem_with([](sc::scene& s) {
              sc::blackbody b;
              b.kelvin_lo = 0;
              s.emission = b;
          }) == "emission.kelvin_lo: must be finite and > 0, got 0");
    CHECK(problem_with([](sc::scene& s) {
              sc::blackbody b;
              b.lut_size = 1;
              s.emission = b;
          }) == "emission.lut_size: must be an integer in [2, 4096], got 1");
    CHECK(problem_with([](sc::scene& s) {
              sc::noise_cloud n;
              n.octaves = 9;
              s.medium = n;
          }) == "medium.octaves: must be an integer in [1, 8], got 9");
    CHECK(problem_with([](sc::scene& s) {
              sc::noise_cloud n;
              n.frequency = 0;
              s.medium = n;
          }) == "medium.frequency: must be finite and > 0, got 0");
    // A small deviation from unit length is accepted: directions are written with few digits.
    CHECK(problem_with([](sc::scene& s) {
              s.light.sun_light = sc::sun{};
              s.light.sun_light->direction = sc::vec3(0.6, 0.80005, 0);
          }) == "");
}

TEST_CASE("validate checks a grid's dimensions, size and densities") {
    auto grid = [](std::array<int, 3> d, std::vector<float> v) {
        sc::density_grid g;
        g.dimensions = d;
        g.densities = std::move(v);
        return [g](sc::scene& s) { s.medium = g; };
    };
    CHECK(problem_with(grid({2, 1, 1}, {0, 1})) == "");
    CHECK(problem_with(grid({2, 0, 1}, {})) ==
          "medium.dimensions[1]: must be an integer in [1, 4096], got 0");
    CHECK(problem_with(grid({2, 2, 1}, {0, 1, 2})) ==
          "medium.data: must hold nx*ny*nz = 4 densities, got 3");
    CHECK(problem_with(grid({2, 2, 1}, {0, 1, -2, 0})) ==
          "medium.data[2]: densities must be finite and >= 0, got -2 at voxel (0, 1, 0)");
    CHECK(problem_with(grid({4096, 4096, 4096}, {})) ==
          "medium.dimensions: at most 268435456 voxels, got 68719476736");
}

TEST_CASE("tweakable paths are those of the chosen variants, and others are rejected") {
    sc::scene s;
    CHECK(sc::tweakable_paths(s).count("medium.sigma_s") == 1);
    CHECK(sc::tweakable_paths(s).count("medium.scale_height") == 0);
    CHECK(sc::tweakable_paths(s).count("light.sun.intensity") == 0);
    CHECK(sc::tweakable_paths(s).count("march.offset") == 1);
    CHECK(sc::tweakable_paths(s).count("image.width") == 0);
    s.medium = sc::height_fog{};
    s.light.sun_light = sc::sun{};
    s.march.offset = sc::jittered{};
    const std::set<std::string> p = sc::tweakable_paths(s);
    CHECK(p.count("medium.scale_height") == 1);
    CHECK(p.count("medium.box.min") == 0);  // an unbounded fog has no box
    CHECK(p.count("light.sun.intensity") == 1);
    CHECK(p.count("march.offset") == 0);
    sc::noise_cloud n;
    s.medium = n;
    CHECK(sc::tweakable_paths(s).count("medium.octaves") == 0);
    CHECK(sc::tweakable_paths(s).count("medium.threshold") == 1);

    s.tweakable = {"medium.threshold", "light.sun.colour"};
    CHECK(problem(s) == "");
    s.tweakable.insert("medium.scale_height");
    const std::string e = problem(s);
    CHECK(e.rfind("tweakable: \"medium.scale_height\" is not a tweakable value of this scene; it "
                  "offers: ",
                  0) == 0);
    CHECK(e.find("medium.threshold") != std::string::npos);
}

TEST_CASE("the camera's fov and the sun's irradiance convert to the kernels' forms") {
    sc::camera c;
    c.fov_y = 90;
    CHECK(sc::tan_half_fov_y(c) == doctest::Approx(1.0).epsilon(1e-15));
    c.fov_y = 60;
    CHECK(sc::tan_half_fov_y(c) == doctest::Approx(1.0 / std::sqrt(3.0)).epsilon(1e-15));
    sc::sun s;
    s.colour = sc::vec3(1, 0.5, 0.25);
    s.intensity = 8;
    CHECK(sc::irradiance(s) == sc::vec3(8, 4, 2));
}
