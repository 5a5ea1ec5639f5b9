// `brume glsl/spirv/render SCENE.json` as a user runs them: outputs, exit codes, errors that
// name the file, the JSON path and what is allowed, and no partial output file.
#include "run_tool.hpp"

#if defined(BRUME_HAVE_SCENES)

namespace {

const fs::path examples = fs::path(BRUME_SOURCE_DIR) / "examples" / "scenes";

fs::path write_scene(const std::string& name, const std::string& json) {
    const fs::path p = scratch() / name;
    std::ofstream(p) << json;
    return p;
}

}  // namespace

TEST_CASE("brume glsl SCENE prints a WebGL2 program: vertex and fragment shader, uniforms listed") {
    const Run r = run_shell("\"$cli\" glsl " + q(examples / "fog.json"));
    REQUIRE(r.status == 0);
    CHECK(contains(r.out, "// ---- vertex shader ----\n#version 300 es\n"));
    CHECK(contains(r.out, "gl_VertexID"));
    CHECK(contains(r.out, "// ---- fragment shader ----\n"));
    CHECK(contains(r.out, "//   brume_light_sun_intensity = 8   (light.sun.intensity)\n"));
    CHECK(contains(r.out, "uniform float brume_medium_scale_height;"));
    // A canvas shows row 0 at the top.
    CHECK(contains(r.out,
                   "int height = brume_height;\n    int y = height - 1 - int(gl_FragCoord.y);"));
    const Run f = run_shell("\"$cli\" glsl --fragment-only " + q(examples / "fog.json"));
    REQUIRE(f.status == 0);
    CHECK(f.out.rfind("#version 300 es\n", 0) == 0);
    CHECK_FALSE(contains(f.out, "gl_VertexID"));
}

TEST_CASE("brume spirv SCENE writes the validated compute module") {
    const fs::path out = scratch() / "box.spv";
    const Run r =
        run_shell("\"$cli\" spirv " + q(examples / "homogeneous_box.json") + " -o " + q(out));
    REQUIRE(r.status == 0);
    const std::string words = slurp(out);
    REQUIRE(words.size() > 20);
    CHECK(static_cast<unsigned char>(words[0]) == 0x03);  // SPIR-V magic 0x07230203, little-endian
    CHECK(static_cast<unsigned char>(words[3]) == 0x07);
}

TEST_CASE("brume render SCENE writes PNG and PFM natively and on the GPU path") {
    for (const char* backend : {"native", "vulkan", "gles"}) {
        CAPTURE(backend);
        const fs::path png = scratch() / (std::string("noise-") + backend + ".png");
        const Run r = run_shell("\"$cli\" render " + q(examples / "noise.json") + " --backend " +
                                backend + " -o " + q(png) + " --width 40 --height 30");
        if (r.status == 2 && contains(r.err, "[unavailable]")) continue;  // no device here
        REQUIRE(r.status == 0);
        CHECK(slurp(png).rfind("\x89PNG", 0) == 0);
        CHECK(contains(r.err, "40x30 on " + std::string(backend)));
    }
    const fs::path pfm = scratch() / "box.pfm";
    const Run p =
        run_shell("\"$cli\" render " + q(examples / "homogeneous_box.json") + " -o " + q(pfm));
    REQUIRE(p.status == 0);
    CHECK(slurp(pfm).rfind("PF\n96 64\n", 0) == 0);
}

TEST_CASE("brume render refuses bad input with exit 2, naming the problem, and writes nothing") {
    const fs::path out = scratch() / "never.png";
    struct bad {
        std::string args, expect;
    };
    const fs::path unknown_key = write_scene("unknown_key.json", R"({"brume_scene": 1,
        "medium": {"type": "homogeneous", "sigma_z": 1}})");
    const fs::path bad_g = write_scene("bad_g.json", R"({"brume_scene": 1,
        "medium": {"type": "homogeneous"}, "phase": {"type": "henyey_greenstein", "g": 1.5}})");
    const fs::path no_grid = write_scene("no_grid.json", R"({"brume_scene": 1,
        "medium": {"type": "grid", "file": "missing.nrrd"}})");
    const fs::path bad_steps = write_scene("bad_steps.json", R"({"brume_scene": 1,
        "medium": {"type": "homogeneous"}, "march": {"steps": 0}})");
    const bad cases[] = {
        {q(unknown_key) + " -o " + q(out), "medium.sigma_z: unknown key"},
        {q(unknown_key) + " -o " + q(out), "did you mean 'sigma_a'?"},
        {q(bad_g) + " -o " + q(out), "phase.g: must be in (-1, 1), got 1.5"},
        {q(no_grid) + " -o " + q(out), "medium.file"},
        {q(bad_steps) + " -o " + q(out), "march.steps"},
        {q(examples / "noise.json") + " -o " + q(scratch() / "out.jpg"), "must end in .png"},
        {q(examples / "noise.json") + " -o " + q(out) + " --width 0", "--width"},
        {q(examples / "noise.json") + " -o " + q(out) + " --backend metal", "--backend"},
        {q(scratch() / "absent.json") + " -o " + q(out), "absent.json"},
    };
    for (const bad& c : cases) {
        CAPTURE(c.args);
        const Run r = run_shell("\"$cli\" render " + c.args);
        CHECK(r.status == 2);
        CHECK(contains(r.err, c.expect));
        CHECK_FALSE(fs::exists(out));
        CHECK_FALSE(fs::exists(scratch() / "out.jpg"));
    }
    // The file's name is in a scene error.
    CHECK(contains(run_shell("\"$cli\" render " + q(bad_g) + " -o " + q(out)).err, "bad_g.json"));
}

TEST_CASE("command-line numbers: a non-integer, a value out of range and NaN are named as such") {
    const fs::path out = scratch() / "never.png";
    const std::string scene = q(examples / "homogeneous_box.json");
    struct bad {
        std::string args, expect;
    };
    const bad cases[] = {
        // CLI11's own range check said "not in range 1 to 8192" for 1e3.
        {"render " + scene + " -o " + q(out) + " --width 1e3",
         "'1e3' is not an integer; expected an integer in [1, 8192]"},
        {"render " + scene + " -o " + q(out) + " --width 9000", "'9000' is outside [1, 8192]"},
        {"render " + scene + " -o " + q(out) + " --width 12px", "'12px' is not an integer"},
        // It said "not in range 0.000000 to 0.500000" for 0, and let NaN through.
        {"report " + scene + " --tolerance 0", "'0' is outside [1e-07, 0.5]"},
        {"report " + scene + " --tolerance nan", "'nan' is not a finite number"},
        {"report " + scene + " --budget-ms ''", "--budget-ms: the value is empty"},
        {"report " + scene + " --target-error ''", "--target-error: the value is empty"},
        {"render " + scene + " -o " + q(out) + " --" + std::string(5000, 'x'), "(5002 bytes)"},
    };
    for (const bad& c : cases) {
        CAPTURE(c.args.substr(0, 200));
        const Run r = run_shell("\"$cli\" " + c.args);
        CHECK(r.status == 2);
        CHECK(contains(r.err, c.expect));
        CHECK(r.err.size() < 2000);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("a grid file outside the scene's folder is refused unless --allow-any-grid-path") {
    const fs::path dir = scratch() / "confined";
    fs::create_directories(dir);
    const fs::path s = write_scene("confined/outside.json",
                                   R"({"brume_scene": 1, "medium": {"type": "grid", "file": ")" +
                                       (examples / "cloud.nrrd").string() + R"("}})");
    const fs::path out = scratch() / "confined.pfm";
    const Run refused = run_shell("\"$cli\" render " + q(s) + " -o " + q(out));
    CHECK(refused.status == 2);
    CHECK(contains(refused.err, "medium.file: grid file"));
    CHECK(contains(refused.err, "outside the scene's folder"));
    CHECK_FALSE(fs::exists(out));
    const Run allowed = run_shell("\"$cli\" render " + q(s) + " -o " + q(out) +
                                  " --allow-any-grid-path --width 8 --height 8");
    INFO(allowed.err);
    CHECK(allowed.status == 0);
    CHECK(fs::exists(out));
    for (const char* command : {"glsl", "web", "report"}) {
        CAPTURE(command);
        const Run r =
            run_shell("\"$cli\" " + std::string(command) + " " + q(s) +
                      (std::string(command) == "web" ? " -o " + q(scratch() / "confined-web")
                                                     : std::string()));
        CHECK(r.status == 2);
        CHECK(contains(r.err, "outside the scene's folder"));
    }
}

TEST_CASE("a scene's glsl takes no kernel options") {
    const Run r = run_shell("\"$cli\" glsl " + q(examples / "fog.json") + " --kernel hg_phase");
    CHECK(r.status == 2);
    CHECK(contains(r.err, "a scene file takes no --kernel"));
    CHECK(run_shell("\"$cli\" glsl --fragment-only").status == 2);
}

#endif

#if defined(BRUME_HAVE_SCENES)
TEST_CASE("brume render shows its progress bar on request only when stderr is not a terminal") {
    const fs::path out = scratch() / "progress.png";
    const std::string args = "\"$cli\" render " + q(examples / "noise.json") + " -o " + q(out);
    const Run quiet = run_shell(args);
    REQUIRE(quiet.status == 0);
    CHECK_FALSE(contains(quiet.err, "%"));
    const Run shown = run_shell(args + " --progress");
    REQUIRE(shown.status == 0);
    CHECK(contains(shown.err, "] 100%"));
}

TEST_CASE(
    "brume docs --check holds docs/scenes.md's key tables to the schema, and brume docs mends "
    "them") {
    const fs::path doc = scratch() / "scenes.md";
    fs::copy_file(fs::path(BRUME_SOURCE_DIR) / "docs" / "scenes.md", doc,
                  fs::copy_options::overwrite_existing);
    Run current = run_cli("docs --check --file '" + doc.string() + "'");
    CHECK(current.status == 0);
    CHECK(current.out.find("is current") != std::string::npos);
    std::string text;
    {
        std::ifstream in(doc);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t row = text.find("| `march.steps` |");
    REQUIRE(row != std::string::npos);
    text.replace(row, 16, "| `march.stepz` |");
    { std::ofstream(doc) << text; }
    Run stale = run_cli("docs --check --file '" + doc.string() + "'");
    CHECK(stale.status == 1);
    CHECK(stale.err.find("regenerate with: brume docs") != std::string::npos);
    CHECK(run_cli("docs --file '" + doc.string() + "'").status == 0);
    CHECK(run_cli("docs --check --file '" + doc.string() + "'").status == 0);
    CHECK(run_cli("docs --check --file '" + (scratch() / "absent.md").string() + "'").status == 2);
}

#endif
