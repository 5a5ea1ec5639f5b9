// The scene schema (brume/scene_schema.hpp) and its consumers: every row is read by the
// loader, written by the writer, checked by validate, offered as a tweakable with a slider
// (or not, with a reason), read by bind_values, and documented in docs/scenes.md's generated
// tables. A key missing from any consumer fails here.
#include <brume/scene_io/schema_doc.hpp>
#include <brume/scene_io/write.hpp>
#include <brume/scene_render.hpp>

#include <cmath>
#include <set>
#include <sstream>

#include "scene_test.hpp"

namespace {

using namespace scene_test;
namespace sc = brume::scenes;
namespace io = brume::scene_io;

const fs::path source_dir = BRUME_SOURCE_DIR;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A valid scene that has a value for `k`: the schema's default scene for it (its variant
/// chosen, every optional part present), an ambient term of 0.25 and a grid of one voxel.
sc::scene scene_with(const sc::scene_key& k) {
    sc::scene s = sc::default_scene_for(k);
    if (!k.variant.empty()) {
        const std::string section(k.section());
        REQUIRE(sc::find_key(section.substr(0, section.find('.')) + ".type")->chosen(s) ==
                k.variant);
    }
    s.light.ambient = sc::vec3(0.25);
    if (auto* g = std::get_if<sc::density_grid>(&s.medium)) g->densities = {0.5f};
    return s;
}

/// Every combination of one variant per object, with its optional parts, for bind_values.
std::vector<sc::scene> every_variant() {
    std::vector<sc::scene> out;
    for (const sc::scene_key& k : sc::scene_keys())
        if (!k.variant.empty()) out.push_back(scene_with(k));
    return out;
}

/// A valid value of `k` other than `v` (the struct's default).
double changed(const sc::scene_key& k, double v) {
    const sc::key_domain& d = k.domain;
    switch (d.kind) {
        case sc::key_domain::open:
        case sc::key_domain::closed:
            return v == 0.25 * d.lo + 0.75 * d.hi ? 0.5 * (d.lo + d.hi) : 0.25 * d.lo + 0.75 * d.hi;
        case sc::key_domain::integer:
            return v + 1.0 <= d.hi ? v + 1.0 : v - 1.0;
        default:
            return v + 0.375;
    }
}

struct recording {
    std::set<std::string>* read;
    double real(const char* p, double x) const { return read->insert(p), x; }
    int integer(const char* p, int x) const { return read->insert(p), x; }
    glm::dvec3 vector(const char* p, const sc::vec3& x) const { return read->insert(p), x; }
    double tan_half_angle(const char* p, double x) const { return read->insert(p), x; }
};

}  // namespace

TEST_CASE("docs/scenes.md's key tables are what the scene schema generates (brume docs)") {
    const std::string doc = slurp(source_dir / "docs" / "scenes.md");
    REQUIRE(doc.find("<!-- scene-keys: medium:grid -->") != std::string::npos);
    CHECK(io::update_scene_doc(doc) == doc);
    // The generator fills a block from the table, and refuses a block it cannot fill.
    const std::string filled =
        io::update_scene_doc("<!-- scene-keys: image -->\nstale\n<!-- scene-keys: end -->\n");
    CHECK(filled.find("stale") == std::string::npos);
    CHECK(filled.find("| `image.width` | integer | pixels | 96 |") != std::string::npos);
    CHECK_THROWS_AS(
        (void)io::update_scene_doc("<!-- scene-keys: nothing -->\n<!-- scene-keys: end -->"),
        std::invalid_argument);
    // Every key of the schema is in the docs.
    for (const sc::scene_key& k : sc::scene_keys()) {
        CAPTURE(k.path);
        CHECK(doc.find("`" + std::string(k.path) + "`") != std::string::npos);
    }
}

TEST_CASE("every example scene, written by the writer and read again, is equal to the original") {
    int examples = 0;
    for (const auto& e : fs::directory_iterator(source_dir / "examples" / "scenes")) {
        if (e.path().extension() != ".json") continue;
        CAPTURE(e.path().string());
        ++examples;
        const sc::scene s = io::load_scene(e.path());
        const std::string text = io::write_scene(s);
        const sc::scene back = io::parse_scene(text, e.path().parent_path(), "written");
        CHECK(back == s);
        CHECK(io::write_scene(back) == text);
    }
    CHECK(examples >= 6);
}

TEST_CASE("every numeric key is written, read back and validated through its row") {
    int rows = 0;
    for (const sc::scene_key& k : sc::scene_keys()) {
        if (!k.numeric()) continue;
        CAPTURE(k.path);
        CAPTURE(k.variant);
        ++rows;
        sc::scene s = scene_with(k);
        REQUIRE(k.present(s));
        // A changed, valid value survives the writer and the loader.
        if (k.real) *k.real(s) = changed(k, *k.real(s));
        if (k.integer) *k.integer(s) = int(changed(k, *k.integer(s)));
        if (k.vector) {
            sc::vec3& v = *k.vector(s);
            v = k.type == sc::key_type::direction ? glm::normalize(v + sc::vec3(0.25, 0.0, 0.5))
                                                  : v + sc::vec3(0.125, 0.25, 0.375);
            if (k.path == "medium.box.min") v -= sc::vec3(1.0);
        }
        REQUIRE_NOTHROW(sc::validate(s));
        const sc::scene back = io::parse_scene(io::write_scene(s), ".", "written");
        CHECK(back == s);
        // Outside its domain, validate names it.
        sc::scene bad = scene_with(k);
        if (k.real) *k.real(bad) = NAN;
        if (k.integer) *k.integer(bad) = int(k.domain.hi) + 1;
        if (k.vector) (*k.vector(bad)).x = NAN;
        std::string path;
        try {
            sc::validate(bad);
        } catch (const sc::scene_error& e) {
            path = e.path();
        }
        CHECK(path.rfind(std::string(k.path), 0) == 0);
        // A tweakable row has a slider, a literal one its reason and none.
        CHECK((k.slider.kind != sc::slider_rule::none) == k.tweakable());
        if (k.tweakable()) {
            const auto [lo, hi] = k.slider.range(1.0);
            CHECK(lo < hi);
        }
    }
    CHECK(rows > 40);
}

TEST_CASE("bind_values reads every tweakable value of every variant, by its path") {
    std::set<std::string> offered, read;
    for (const sc::scene& s : every_variant()) {
        const std::set<std::string> t = sc::tweakable_paths(s);
        offered.insert(t.begin(), t.end());
        (void)sc::bind_values<double>(s, recording{&read});
    }
    CHECK(offered.size() >= 30);
    for (const std::string& p : offered) {
        CAPTURE(p);
        CHECK(read.count(p) == 1);
    }
    // tweakable_paths is the table's: a height fog offers its scale height, a box none.
    sc::scene fog;
    fog.medium = sc::height_fog{};
    CHECK(sc::tweakable_paths(fog).count("medium.scale_height") == 1);
    CHECK(sc::tweakable_paths(fog).count("medium.box.min") == 0);
    CHECK(sc::tweakable_paths(sc::scene{}).count("medium.scale_height") == 0);
    CHECK(sc::tweakable_paths(sc::scene{}).count("image.width") == 0);
}

TEST_CASE("write_scene_keys writes the keys asked for, nested, as members to paste") {
    sc::scene s;
    s.light.sun_light.emplace();
    s.light.sun_light->shadow_steps = 12;
    s.march.steps = 96;
    s.march.offset = sc::jittered{};
    // Each object on one line, however long.
    s.march.integrator = sc::integrator::recipe_marched_shadow;
    const std::string long_line =
        io::write_scene_keys(s, {"march.integrator", "march.steps", "march.exit_transmittance",
                                 "march.offset", "march.density_cutoff"});
    CHECK(long_line.find('\n') == std::string::npos);
    CHECK(long_line.size() > 100);
    const std::string f =
        io::write_scene_keys(s, {"march.steps", "march.offset", "light.sun.shadow_steps"});
    CHECK(f ==
          "\"march\": { \"steps\": 96, \"offset\": \"jitter\" },\n\"light\": { \"sun\": { "
          "\"shadow_steps\": 12 } }");
    const sc::scene back = io::parse_scene(
        "{\"brume_scene\": 1, \"medium\": {\"type\": \"homogeneous\"},\n" + f + "}", ".");
    CHECK(back.march.steps == 96);
    CHECK(std::holds_alternative<sc::jittered>(back.march.offset));
    CHECK(back.light.sun_light->shadow_steps == 12);
}
