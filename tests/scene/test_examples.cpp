// examples/scenes/: every example loads and validates, noise.json's medium is
// brume::cloud_density, the checked-in grid is what its documented formula gives, and docs/scenes.md names
// every key the loader reads.
#include "scene_test.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <brume/noise.hpp>

#include "scene_benchmark_table.hpp"

using namespace scene_test;
namespace sc = brume::scenes;
namespace io = brume::scene_io;

namespace {

const fs::path source_dir = BRUME_SOURCE_DIR;
const fs::path examples = source_dir / "examples" / "scenes";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

glm::vec3 to_float(const sc::vec3& v) { return glm::vec3(float(v.x), float(v.y), float(v.z)); }

}  // namespace

TEST_CASE("every example scene loads and validates") {
    int count = 0;
    for (const auto& e : fs::directory_iterator(examples)) {
        if (e.path().extension() != ".json") continue;
        // smoke.json reads an OpenVDB grid: refused by a build without OpenVDB (test_vdb.cpp).
        if (e.path().filename() == "smoke.json" && !io::vdb_supported()) continue;
        CAPTURE(e.path().string());
        ++count;
        sc::scene s;
        CHECK_NOTHROW(s = io::load_scene(e.path()));
        CHECK_NOTHROW(sc::validate(s));
    }
    CHECK(count >= 4);

    const sc::scene fog = io::load_scene(examples / "fog.json");
    CHECK(std::holds_alternative<sc::height_fog>(fog.medium));
    CHECK(fog.light.sun_light.has_value());
    CHECK(fog.tweakable == std::set<std::string>{"light.sun.intensity", "medium.scale_height"});
    const sc::scene box = io::load_scene(examples / "homogeneous_box.json");
    CHECK(std::holds_alternative<sc::homogeneous_box>(box.medium));
    CHECK(std::get<sc::henyey_greenstein>(box.phase).g == 0.5);
    const sc::scene fire = io::load_scene(examples / "fire.json");
    const auto& g = std::get<sc::density_grid>(fire.medium);
    CHECK(g.dimensions == std::array<int, 3>{16, 16, 16});
    CHECK(std::holds_alternative<sc::blackbody>(fire.emission));
    const sc::scene cloud = io::load_scene(examples / "cloud.json");
    CHECK(std::get<sc::density_grid>(cloud.medium).dimensions == std::array<int, 3>{40, 40, 40});
}

TEST_CASE("noise.json's medium is brume::cloud_density") {
    const sc::scene s = io::load_scene(examples / "noise.json");
    const auto& n = std::get<sc::noise_cloud>(s.medium);
    CHECK(to_float(n.bounds.min) == glm::vec3(-1.0f));
    CHECK(to_float(n.bounds.max) == glm::vec3(1.0f));
    CHECK(std::holds_alternative<sc::no_emission>(s.emission));
    // The noise parameters are brume::cloud_density's: the same formula with the scene's
    // values gives the same float densities.
    for (const glm::vec3& p :
         {glm::vec3(0, 0, 0), glm::vec3(0.2f, -0.3f, 0.1f), glm::vec3(-0.5f, 0.4f, 0.3f),
          glm::vec3(0.7f, 0.1f, -0.2f), glm::vec3(0.05f, 0.6f, 0.45f)}) {
        const float shape = brume::fbm_noise(p * float(n.frequency), n.octaves) -
                            float(n.threshold) -
                            float(n.falloff) * (glm::length(p) - float(n.radius));
        const float rho = (shape > 0.0f ? shape : 0.0f) * float(n.density_scale);
        CAPTURE(p.x);
        CHECK(rho == brume::cloud_density(p));
    }
    CHECK(brume::cloud_density(glm::vec3(0)) > 0.5f);  // the comparison saw a non-zero density
}

TEST_CASE("blob16.nrrd holds the grid its header describes") {
    const std::string file = slurp(examples / "blob16.nrrd");
    CHECK(file.size() < 8192);
    const io::grid_data g = io::read_nrrd_grid(examples / "blob16.nrrd");
    REQUIRE(g.densities.size() == 16u * 16u * 16u);
    std::size_t k = 0, nonzero = 0;
    for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x, ++k) {
                const double cx = (x + 0.5) / 16 * 2 - 1, cy = (y + 0.5) / 16 * 2 - 1,
                             cz = (z + 0.5) / 16 * 2 - 1;
                const double r = std::sqrt(cx * cx + cy * cy + cz * cz);
                const double d = std::max(0.0, 1.0 - r / 0.9);
                const double v = std::floor(255.0 * d * d + 0.5);
                nonzero += v > 0;
                CHECK(g.densities[k] == float(v) / 255.0f);
            }
    CHECK(nonzero > 1000);
}

TEST_CASE("docs/scenes.md documents every key the loader reads") {
    const std::string doc = slurp(source_dir / "docs" / "scenes.md");
    REQUIRE(!doc.empty());
    const std::vector<std::string> keys = io::schema_keys();
    CHECK(keys.size() > 40);
    for (const std::string& key : keys) {
        CAPTURE(key);
        CHECK(doc.find("`" + key + "`") != std::string::npos);
    }
    // And every key a table row documents is one the loader reads.
    std::istringstream lines(doc);
    int rows = 0;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("| `", 0) != 0) continue;
        const std::size_t end = line.find('`', 3);
        const std::string key = line.substr(3, end - 3);
        if (key.find(".json") != std::string::npos) continue;  // the table of example files
        CAPTURE(line);
        ++rows;
        CHECK(std::find(keys.begin(), keys.end(), key) != keys.end());
    }
    CHECK(rows > 40);
    // The complete example in the text is examples/scenes/noise.json, byte for byte.
    CHECK(doc.find(slurp(examples / "noise.json")) != std::string::npos);
    // And every tweakable path of the examples is a documented key.
    for (const char* name :
         {"fog.json", "homogeneous_box.json", "noise.json", "cloud.json", "fire.json"})
        for (const std::string& path : sc::tweakable_paths(io::load_scene(examples / name))) {
            CAPTURE(path);
            CHECK(std::find(keys.begin(), keys.end(), path) != keys.end());
        }
}

TEST_CASE("docs/scenes.md's benchmark tables are brume-bench-scenes' block, a row per example") {
    // Their numbers are one machine's timings, which no test can reproduce; what a test can
    // hold is that the block is what `brume-bench-scenes --update-doc docs/scenes.md` writes
    // now: its markers, the machine line, the benchmark's columns, one row per example and one
    // per grid example and GPU read.
    namespace t = brume_bench::scene_table;
    const std::string doc = slurp(source_dir / "docs" / "scenes.md");
    const std::string begin = std::string(t::block_begin) + "\n",
                      end = std::string(t::block_end) + "\n";
    const std::size_t b = doc.find(begin), e = doc.find(end);
    REQUIRE(b != std::string::npos);
    REQUIRE(e != std::string::npos);
    REQUIRE(b < e);
    CHECK(doc.find(begin, b + 1) == std::string::npos);
    const std::string block = doc.substr(b + begin.size(), e - b - begin.size());
    CHECK(block.rfind(std::string("\n") + t::generated_by + " on ", 0) == 0);
    const std::string machine = block.substr(1, block.find('\n', 1) - 1);
    CAPTURE(machine);
    CHECK(machine.find(": Vulkan ") != std::string::npos);
    CHECK(machine.find(", GLES ") != std::string::npos);
    CHECK(machine.find(" pixels, median of ") != std::string::npos);
    CHECK(block.find(t::shader_header) != std::string::npos);
    CHECK(block.find(t::grid_header) != std::string::npos);
    auto rows_of = [&](const std::string& first_cells) {
        std::vector<std::string> rows;
        for (std::size_t at = block.find("\n" + first_cells); at != std::string::npos;
             at = block.find("\n" + first_cells, at + 1))
            rows.push_back(block.substr(at + 1, block.find('\n', at + 1) - at - 1));
        return rows;
    };
    int scenes = 0;
    for (const auto& f : fs::directory_iterator(examples)) {
        if (f.path().extension() != ".json") continue;
        ++scenes;
        const std::string name = f.path().stem().string();
        CAPTURE(name);
        const std::vector<std::string> rows = rows_of("| " + name + " | ");
        const bool grid = std::holds_alternative<sc::density_grid>(io::load_scene(f.path()).medium);
        REQUIRE(rows.size() == (grid ? 1u + t::grid_reads.size() : 1u));
        CHECK(std::count(rows[0].begin(), rows[0].end(), '|') == t::shader_columns + 1);
        for (std::size_t k = 1; k < rows.size(); ++k) {
            CHECK(std::count(rows[k].begin(), rows[k].end(), '|') == t::grid_columns + 1);
            CHECK(rows[k].find(std::string("| ") + t::grid_reads[k - 1] + " |") !=
                  std::string::npos);
        }
    }
    CHECK(scenes >= 6);
}
