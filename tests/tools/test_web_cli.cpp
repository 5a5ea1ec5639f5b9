// `brume web SCENE.json -o DIR` as a user runs it: the page's files and manifest, and bad input
// (a scene WebGL2 cannot serve, a folder that is there, one that cannot be written): exit 2, a
// message naming the problem, and nothing written or half-written. The page in a browser is
// tests/tools/web_browser.cpp.
#include "run_tool.hpp"

#if defined(BRUME_HAVE_SCENES)

#include <nlohmann/json.hpp>

namespace {

const fs::path examples = fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes";

fs::path write_file(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
}

/// The names in `dir`, sorted.
std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

/// A raw grid of nx x ny x nz bytes and a scene placing it.
fs::path grid_scene(const std::string& name, int nx, int ny, int nz) {
    const fs::path raw = scratch() / (name + ".raw");
    write_file(raw, std::string(std::size_t(nx) * ny * nz, char(100)));
    return write_file(scratch() / (name + ".json"),
                      R"({"brume_scene": 1, "medium": {"type": "grid", "file": ")" + raw.string() +
                          R"(", "voxel_type": "u8", "dimensions": [)" + std::to_string(nx) + ", " +
                          std::to_string(ny) + ", " + std::to_string(nz) + "]}}");
}

}  // namespace

TEST_CASE(
    "brume web writes a page: index.html, brume.js, the shaders, the textures, the manifest") {
    const fs::path dir = scratch() / "fire-page";
    const Run r = run_cli("web " + q(examples / "fire.json") + " -o " + q(dir) +
                          " --width 80 --height 40 --tweakable phase.blend");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(contains(r.err, "python3 -m http.server"));
    CHECK(listing(dir) == std::vector<std::string>{"brume.js", "density.bin", "emission.bin",
                                                   "index.html", "manifest.json", "scene.frag",
                                                   "scene.vert"});
    // The page's sources are the repository's files, byte for byte.
    CHECK(slurp(dir / "brume.js") == slurp(fs::path(BRUME_SOURCE_DIR) / "tools/web/brume.js"));
    CHECK(slurp(dir / "index.html") == slurp(fs::path(BRUME_SOURCE_DIR) / "tools/web/index.html"));
    // The shaders are brume glsl's WebGL2 program for the same scene.
    const std::string frag = slurp(dir / "scene.frag");
    CHECK(frag.rfind("#version 300 es\n", 0) == 0);
    CHECK(contains(frag, "uniform vec3 brume_camera_eye;"));
    CHECK(contains(frag, "uniform float brume_phase_blend;"));
    CHECK(contains(slurp(dir / "scene.vert"), "gl_VertexID"));

    const auto m = nlohmann::json::parse(slurp(dir / "manifest.json"));
    CHECK(m.at("brume_web") == 1);
    CHECK(m.at("image") == nlohmann::json({{"width", 80}, {"height", 40}}));
    CHECK(m.at("extensions").at(0).at("name") == "EXT_color_buffer_float");
    std::map<std::string, nlohmann::json> uniforms;
    for (const auto& u : m.at("uniforms")) uniforms[u.at("path").get<std::string>()] = u;
    // The scene's own two tweakables, the added one, and the eye the orbit drives.
    CHECK(uniforms.size() == 4);
    REQUIRE(uniforms.count("camera.eye") == 1);
    CHECK(uniforms["camera.eye"].at("control") == "orbit");
    CHECK(uniforms["camera.eye"].at("value") == nlohmann::json({0.0, 0.0, 3.5}));
    REQUIRE(uniforms.count("light.sun.intensity") == 1);
    const auto& intensity = uniforms["light.sun.intensity"];
    CHECK(intensity.at("control") == "slider");
    CHECK(intensity.at("name") == "brume_light_sun_intensity");
    CHECK(intensity.at("value") == nlohmann::json({2.0}));
    CHECK(intensity.at("min").at(0).get<double>() == 0.0);  // an intensity is >= 0
    CHECK(intensity.at("max").at(0).get<double>() > 2.0);
    REQUIRE(uniforms.count("phase.blend") == 1);
    CHECK(uniforms["phase.blend"].at("max") == nlohmann::json({1.0}));  // blend is in [0, 1]
    CHECK(uniforms.count("emission.density_hi") == 1);

    // The grid as the GLES path uploads an exact grid: 16^3 R32F, little-endian; the table RGBA32F.
    REQUIRE(m.at("samplers").size() == 2);
    const auto& grid = m.at("samplers").at(0);
    CHECK(grid.at("name") == "brume_density");
    CHECK(grid.at("target") == "TEXTURE_3D");
    CHECK(grid.at("internal_format") == "R32F");
    CHECK(grid.at("filter") == "NEAREST");
    CHECK(grid.at("width") == 16);
    CHECK(slurp(dir / "density.bin").size() == 16u * 16 * 16 * 4);
    CHECK(grid.at("bytes") == 16 * 16 * 16 * 4);
    const auto& table = m.at("samplers").at(1);
    CHECK(table.at("name") == "brume_emission");
    CHECK(table.at("internal_format") == "RGBA32F");
    CHECK(table.at("width") == 128);
    CHECK(slurp(dir / "emission.bin").size() == 128u * 4 * 4);
    // The voxel at the centre of blob16 holds floor(255 (1 - r/0.9)^2 + 1/2) / 255 (docs/scenes.md).
    const std::string bytes = slurp(dir / "density.bin");
    float centre = 0;
    std::memcpy(&centre, bytes.data() + 4 * (8 + 16 * (8 + 16 * 8)), 4);
    const double d = std::sqrt(3.0) / 16.0;  // voxel (8, 8, 8)'s centre from the box's
    CHECK(centre ==
          doctest::Approx(std::floor(255.0 * (1.0 - d / 0.9) * (1.0 - d / 0.9) + 0.5) / 255.0)
              .epsilon(1e-6));
}

TEST_CASE("brume web uploads a filtered grid in its format: R16F halves, R8 bytes") {
    const std::string cloud = slurp(examples / "cloud.json");
    for (const auto& [filter, format, texel] :
         {std::tuple{"r16f", "R16F", 2u}, std::tuple{"r8", "R8", 1u}}) {
        CAPTURE(filter);
        std::string json = cloud;
        json.replace(json.find("\"sigma_a\""), 0, std::string("\"filter\": \"") + filter + "\", ");
        // The grid file is found from the scene's folder: the variant names it absolutely,
        // outside its own folder, which needs --allow-any-grid-path.
        const fs::path variant = scratch() / (std::string("cloud-") + filter + ".json");
        std::string with_path = json;
        with_path.replace(with_path.find("\"cloud.nrrd\""), 12,
                          "\"" + (examples / "cloud.nrrd").string() + "\"");
        write_file(variant, with_path);
        const fs::path dir = scratch() / (std::string("cloud-") + filter);
        const Run refused = run_cli("web " + q(variant) + " -o " + q(dir));
        CHECK(refused.status == 2);
        CHECK(refused.err.find("outside the scene's folder") != std::string::npos);
        CHECK_FALSE(fs::exists(dir / "density.bin"));
        const Run r = run_cli("web " + q(variant) + " -o " + q(dir) + " --allow-any-grid-path");
        INFO(r.err);
        REQUIRE(r.status == 0);
        const auto m = nlohmann::json::parse(slurp(dir / "manifest.json"));
        const auto& grid = m.at("samplers").at(0);
        CHECK(grid.at("internal_format") == format);
        CHECK(grid.at("filter") == "LINEAR");
        CHECK(slurp(dir / "density.bin").size() == 40u * 40 * 40 * texel);
    }
}

TEST_CASE("brume web refuses a scene a WebGL2 page cannot serve, with exit 2 and no folder") {
    struct bad {
        fs::path scene;
        std::string args, expect;
    };
    const fs::path wide = grid_scene("wide", 257, 2, 2);
    const fs::path big_table = write_file(scratch() / "big_table.json", R"({"brume_scene": 1,
        "medium": {"type": "homogeneous"}, "emission": {"type": "blackbody", "lut_size": 4096}})");
    const fs::path big_image = write_file(scratch() / "big_image.json", R"({"brume_scene": 1,
        "medium": {"type": "homogeneous"}, "image": {"width": 4096, "height": 64}})");
    const bad cases[] = {
        {wide, "",
         "medium.dimensions: the grid is 257 x 2 x 2 voxels; a WebGL2 page can rely on "
         "3D textures of at most 256 on a side"},
        {big_table, "", "emission.lut_size: 4096 entries"},
        {big_image, "", "image.width: 4096 pixels"},
        {examples / "fog.json", " --width 4096", "--width"},
        {examples / "fog.json", " --tweakable medium.octaves", "it offers: "},
        {scratch() / "absent.json", "", "absent.json"},
    };
    const fs::path dir = scratch() / "never-page";
    for (const bad& c : cases) {
        CAPTURE(c.scene);
        CAPTURE(c.args);
        const Run r = run_cli("web " + q(c.scene) + " -o " + q(dir) + c.args);
        CHECK(r.status == 2);
        CHECK(contains(r.err, c.expect));
        CHECK_FALSE(fs::exists(dir));
    }
    // The grid's own limit is the file's name and the spec's minimum; 256 itself is served.
    const Run ok = run_cli("web " + q(grid_scene("edge", 256, 1, 1)) + " -o " + q(dir));
    INFO(ok.err);
    CHECK(ok.status == 0);
    CHECK(contains(run_cli("web " + q(wide) + " -o " + q(dir / "x")).err, "wide.json"));
}

TEST_CASE("brume web refuses a non-empty folder without --force, and replaces only its own page") {
    const fs::path dir = scratch() / "existing-page";
    fs::create_directories(dir);
    // An empty folder is used as it is.
    const std::string box = q(examples / "homogeneous_box.json");
    REQUIRE(run_cli("web " + box + " -o " + q(dir)).status == 0);
    const std::string before = slurp(dir / "manifest.json");
    // A page is there: refused without --force, nothing changed.
    const Run again = run_cli("web " + q(examples / "fog.json") + " -o " + q(dir) + "/");
    CHECK(again.status == 2);
    CHECK(contains(again.err, "exists and is not empty; pass --force"));
    CHECK(slurp(dir / "manifest.json") == before);
    // --force replaces the page whole: the fog has no density.bin, and no stale one is left.
    const Run forced = run_cli("web " + q(examples / "cloud.json") + " -o " + q(dir) + " --force");
    REQUIRE(forced.status == 0);
    CHECK(fs::exists(dir / "density.bin"));
    REQUIRE(run_cli("web " + q(examples / "fog.json") + " -o " + q(dir) + " --force").status == 0);
    CHECK_FALSE(fs::exists(dir / "density.bin"));
    CHECK(contains(slurp(dir / "manifest.json"), "\"fog\""));
    // A folder of other files is not replaced, even with --force.
    const fs::path other = scratch() / "not-a-page";
    fs::create_directories(other);
    write_file(other / "notes.txt", "keep me");
    const Run refused = run_cli("web " + box + " -o " + q(other) + " --force");
    CHECK(refused.status == 2);
    CHECK(contains(refused.err, "not a page that brume web wrote"));
    CHECK(listing(other) == std::vector<std::string>{"notes.txt"});
    // A file is not a folder.
    const Run file = run_cli("web " + box + " -o " + q(other / "notes.txt"));
    CHECK(file.status == 2);
    CHECK(contains(file.err, "exists and is not a folder"));
    // No temporary sibling is left behind by any of these.
    for (const auto& e : fs::directory_iterator(scratch()))
        CHECK_FALSE(contains(e.path().filename().string(), ".tmp-"));
}

TEST_CASE("brume web refuses a folder it cannot write, with exit 2 and nothing written") {
    const std::string box = q(examples / "homogeneous_box.json");
    const fs::path locked = scratch() / "locked";
    fs::create_directories(locked);
    REQUIRE(::chmod(locked.c_str(), 0555) == 0);
    const Run r = run_cli("web " + box + " -o " + q(locked / "page"));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "is read-only (mode 0555)"));
    CHECK(listing(locked).empty());  // no page, no temporary folder
    REQUIRE(::chmod(locked.c_str(), 0755) == 0);
    // A parent that does not exist, and one that is a file.
    const Run missing = run_cli("web " + box + " -o " + q(scratch() / "no-such-dir" / "page"));
    CHECK(missing.status == 2);
    CHECK(contains(missing.err, "no-such-dir"));
    CHECK_FALSE(fs::exists(scratch() / "no-such-dir"));
    const fs::path file = write_file(scratch() / "plain-file", "x");
    const Run under_file = run_cli("web " + box + " -o " + q(file / "page"));
    CHECK(under_file.status == 2);
    CHECK(contains(under_file.err, "is not a folder"));
    // A place where even root cannot create a folder.
    const Run proc = run_cli("web " + box + " -o /proc/brume-web-page");
    CHECK(proc.status == 2);
    CHECK(contains(proc.err, "cannot"));
}

#endif

TEST_CASE(
    "brume web takes a scene file whose name is not UTF-8: the page shows U+FFFD for the byte") {
    // The manifest is JSON, which holds UTF-8 only: the name's byte \xff gave nlohmann's raw
    // exception ("invalid UTF-8 byte") instead of a page.
    const fs::path scene =
        write_file(scratch() / "box\xff.json", slurp(examples / "homogeneous_box.json"));
    const fs::path dir = scratch() / "non_utf8_page";
    const Run r = run_cli("web " + q(scene) + " -o " + q(dir));
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string manifest = slurp(dir / "manifest.json");
    CHECK(manifest.find("box\xef\xbf\xbd.json") != std::string::npos);  // U+FFFD in UTF-8
    CHECK(nlohmann::json::parse(manifest).is_object());
}
