// Scenes (brume/scene_render.hpp) rendered natively and on both GPU paths from the example
// files; the homogeneous box against its exact closed form; what a traced scene holds.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <brume/codegen/scene_shader.hpp>
#include <brume/kernels.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "scene_test.hpp"

namespace cg = brume::codegen;
namespace gpu = brume::gpu;
namespace sc = brume::scenes;
using namespace brume::render;
using namespace scene_test;

namespace {

/// The scene's pixels in double, closed forms (the exact answer of a homogeneous box).
image render_double(const sc::scene& s, sc::form f = sc::form::closed) {
    return render_scene_double(s, 0, f);
}

/// The scene at a quarter of its pixels under BRUME_LEAN_TESTS (the asan test preset).
sc::scene lean_size(sc::scene s) {
    if (std::getenv("BRUME_LEAN_TESTS")) {
        s.image.width /= 2;
        s.image.height /= 2;
    }
    return s;
}

const char* const gpu_examples[] = {"fog", "homogeneous_box", "noise", "cloud", "fire", "smoke"};

void report(const char* what, const comparison& c) {
    std::printf("%s: RMSE %.3g, PSNR %.2f dB (peak %.4g), max |diff| %.3g, non-finite %zu\n", what,
                c.rmse, c.psnr, c.peak, c.max_abs, c.non_finite);
}

}  // namespace

TEST_CASE("every example renders natively to finite pixels with transmittance in [0, 1]") {
    for (const char* name : {"fog", "homogeneous_box", "noise", "cloud", "fire", "smoke"}) {
        CAPTURE(name);
        const sc::scene s = example(name);
        const image img = render_scene_native(s);
        std::size_t bad = 0;
        double sum = 0;
        for (std::size_t k = 0; k < img.rgba.size(); ++k) {
            bad += std::isfinite(img.rgba[k]) ? 0 : 1;
            if (k % 4 == 3)
                bad += (img.rgba[k] >= 0.0f && img.rgba[k] <= 1.0f) ? 0 : 1;
            else
                sum += img.rgba[k];
        }
        CHECK(bad == 0);
        CHECK(sum > 0.0);  // the medium scatters or the background shows
    }
}

TEST_CASE("the native float render agrees with the double instantiation") {
    for (const char* name : {"fog", "homogeneous_box", "noise", "fire"}) {
        CAPTURE(name);
        const sc::scene s = lean_size(example(name));
        const comparison c = compare(render_double(s), render_scene_native(s));
        report((std::string(name) + " float vs double").c_str(), c);
        CHECK(c.psnr >= 90.0);
    }
}

TEST_CASE("homogeneous box: the closed form matches a fine march, natively") {
    sc::scene s = example("homogeneous_box");
    s.image = {48, 32};
    const image exact = render_double(s);
    // The marched form converges to the closed form as the steps grow (midpoint rule, O(dt²)).
    double previous = 0;
    for (int steps : {16, 64, 256}) {
        sc::scene fine = s;
        fine.march.steps = steps;
        fine.march.exit_transmittance = 0.0;
        fine.light.sun_light->shadow_steps = 64;
        const comparison c = compare(exact, render_double(fine, sc::form::marched));
        report(("marched, " + std::to_string(steps) + " steps, vs closed form").c_str(), c);
        if (steps > 16) CHECK(c.rmse < previous / 4.0);
        previous = c.rmse;
    }
    CHECK(previous < 1e-4);
}

TEST_CASE("a grid marched over its content converges to the box march, more accurate per step") {
    for (const char* name : {"cloud", "smoke"}) {
        CAPTURE(name);
        sc::scene s = example(name);
        s.image = {24, 16};
        s.march.exit_transmittance = 0.0;
        sc::scene reference = s;  // the box, finely
        reference.march.span = sc::march_span::box;
        reference.march.steps = 512;
        reference.light.sun_light->shadow_steps = 64;
        const image ref = render_double(reference);
        auto error = [&](sc::march_span span, int steps, int shadow_steps) {
            sc::scene t = s;
            t.march.span = span;
            t.march.steps = steps;
            t.light.sun_light->shadow_steps = shadow_steps;
            return compare(ref, render_double(t)).rmse;
        };
        // The same limit: content and box at the reference's steps agree far below the
        // coarse errors (a cut of real content would show here as a floor).
        const double fine = error(sc::march_span::content, 512, 64);
        const double coarse_box = error(sc::march_span::box, 32, 16);
        const double coarse_content = error(sc::march_span::content, 32, 16);
        std::printf(
            "%s: RMSE against the box at 512/64: content 512/64 %.3g; 32/16 box %.3g, content "
            "%.3g\n",
            name, fine, coarse_box, coarse_content);
        CHECK(fine < coarse_content / 10.0);
        CHECK(coarse_content < coarse_box);
    }
}

TEST_CASE_TEMPLATE("examples on the GPU path match the native render", B, vulkan, gles) {
    for (const char* name : gpu_examples) {
        CAPTURE(name);
        const sc::scene s = lean_size(example(name));
        const scene_program p = scene_shaders(s);
        const image native = render_scene_native(s);
        const image gpu_img = B::run(p, s);
        const comparison c = compare(native, gpu_img);
        report((std::string(name) + " " + B::name + " vs native").c_str(), c);
        CHECK(c.non_finite == 0);
        CHECK(c.psnr >= 90.0);
        if (std::string(name) == "homogeneous_box") {
            const comparison e = compare(render_double(s), gpu_img);
            report((std::string("homogeneous ") + B::name + " vs exact closed form").c_str(), e);
            CHECK(e.psnr >= 90.0);
        }
    }
}

TEST_CASE_TEMPLATE("the GPU render of a perturbed scene fails the comparison", B, vulkan, gles) {
    // The comparison can fail: the noise cloud with g = 0.21 instead of 0.2 on the GPU against
    // the native g = 0.2, while it matches the native render of the same perturbed scene.
    const sc::scene s = example("noise");
    sc::scene perturbed = s;
    std::get<sc::henyey_greenstein>(perturbed.phase).g = 0.21;
    const image img = B::run(scene_shaders(perturbed), perturbed);
    const comparison c = compare(render_scene_native(s), img);
    report((std::string("noise, g = 0.21 against native g = 0.2, ") + B::name).c_str(), c);
    CHECK_FALSE(passes(c));
    CHECK(passes(compare(render_scene_native(perturbed), img)));
}

TEST_CASE_TEMPLATE("a tweaked uniform changes the GPU render as the native one", B, vulkan, gles) {
    sc::scene s = example("fog");  // tweakable: medium.scale_height, light.sun.intensity
    scene_program p = scene_shaders(s);
    REQUIRE(p.uniforms.size() == 2);
    // The same program with the intensity doubled through its uniform, not a new shader.
    for (auto& u : p.uniforms)
        if (u.path == "light.sun.intensity") u.floats[0] *= 2.0f;
    sc::scene brighter = s;
    brighter.light.sun_light->intensity *= 2.0;
    const image gpu_img = B::run(p, s);
    const comparison same = compare(render_scene_native(brighter), gpu_img);
    report("fog, intensity x2 by uniform vs native x2", same);
    CHECK(same.psnr >= 90.0);
    CHECK(compare(render_scene_native(s), gpu_img).psnr < 60.0);
}

TEST_CASE("a traced scene holds only the code its choices need (IR, not text)") {
    auto summary = [](const sc::scene& s, sc::form f = sc::form::closed) {
        cg::Module m;
        const cg::Function& e = cg::trace_scene(m, s, f);
        return cg::summarize(m, e);
    };
    sc::scene cloud = example("noise");  // noise, HG, sun, no ambient, no emission
    const cg::ir_summary base = summary(cloud);
    CHECK(base.functions.count("hg_phase") == 1);
    CHECK(base.functions.count("isotropic_phase") == 0);
    CHECK(base.functions.count("density_to_temperature") == 0);
    CHECK(base.tables == 0);
    CHECK(base.samplers.empty());
    CHECK(base.uniforms.empty());

    sc::scene iso = cloud;
    iso.phase = sc::isotropic{};
    const cg::ir_summary i = summary(iso);
    CHECK(i.functions.count("hg_phase") == 0);
    CHECK(i.functions.count("dual_lobe_hg_phase") == 0);

    // Without a sun: no phase function and two loops fewer: the shadow march and the fbm
    // octave loop of the density it samples (fbm_noise is inlined, value_noise is a call).
    sc::scene dark = cloud;
    dark.light.sun_light.reset();
    dark.light.ambient = sc::vec3(0.1, 0.1, 0.1);
    const cg::ir_summary d = summary(dark);
    CHECK(d.functions.count("hg_phase") == 0);
    CHECK(d.loops == base.loops - 2);

    // Ambient light adds code; its absence leaves none.
    sc::scene sky = cloud;
    sky.light.ambient = sc::vec3(0.1, 0.2, 0.3);
    CHECK(summary(sky).nodes > base.nodes);

    // Emission: the table (a texture) and the temperature remap, only then.
    sc::scene fire = cloud;
    fire.emission = sc::blackbody{};
    const cg::ir_summary fi = summary(fire);
    CHECK(fi.samplers == std::set<std::string>{"brume_emission"});
    CHECK(fi.functions.count("density_to_temperature") == 1);

    // The homogeneous box in closed form: no loop at all; marched: the march and the shadow.
    const sc::scene box = example("homogeneous_box");
    CHECK(summary(box).loops == 0);
    CHECK(summary(box, sc::form::marched).loops == 2);
    // The fog: the primary march only (transmittance and shadow in closed form).
    CHECK(summary(example("fog")).loops == 1);
    CHECK(summary(example("fog"), sc::form::marched).loops == 2);

    // A grid: its 3D texture, read by texelFetch (exact) or filtered.
    CHECK(summary(example("cloud")).samplers == std::set<std::string>{"brume_density"});
    CHECK(summary(example("fire")).samplers ==
          std::set<std::string>{"brume_density", "brume_emission"});

    // Tweakables are uniforms, named from their paths.
    const cg::ir_summary fog = summary(example("fog"));
    CHECK(fog.uniforms ==
          std::set<std::string>{"brume_light_sun_intensity", "brume_medium_scale_height"});
}

TEST_CASE("every tweakable a scene offers becomes a uniform its shader reads") {
    // Values a closed form does not need are the exceptions, by medium: a homogeneous box is
    // not marched (no steps, exit threshold, offset or shadow steps) and a fog's shadow is in
    // closed form (no shadow steps). docs/scenes.md lists them.
    const std::map<std::string, std::set<std::string>> unused = {
        {"homogeneous_box",
         {"march.steps", "march.exit_transmittance", "march.offset", "light.sun.shadow_steps"}},
        {"fog", {"light.sun.shadow_steps"}},
        {"noise", {}}};
    for (const auto& [name, skip] : unused) {
        const sc::scene base = example(name);
        for (const std::string& path : sc::tweakable_paths(base)) {
            CAPTURE(name);
            CAPTURE(path);
            sc::scene s = base;
            s.tweakable = {path};
            cg::Module m;
            const cg::ir_summary r = cg::summarize(m, cg::trace_scene(m, s));
            CHECK(r.uniforms.count(cg::scene_uniform_name(path)) == (skip.count(path) ? 0u : 1u));
        }
    }
}

TEST_CASE("the WebGL2 fragment shader draws the image the right way up on a canvas") {
    const sc::scene s = example("noise");
    const webgl2_program web = scene_webgl2(s);
    gpu::fragment_job job;
    job.source = web.fragment;
    job.width = s.image.width;
    job.height = s.image.height;
    job.uniforms = {{"brume_width", s.image.width}, {"brume_height", s.image.height}};
    // Read back bottom row first (glReadPixels): with the flip, the last image row comes first.
    const std::vector<float> rgba = gpu::test::gles().run(job);
    const image native = render_scene_native(s);
    image flipped(s.image.width, s.image.height);
    for (int y = 0; y < s.image.height; ++y)
        for (int x = 0; x < s.image.width; ++x)
            for (int c = 0; c < 4; ++c)
                flipped.pixel(x, s.image.height - 1 - y)[c] =
                    rgba[(std::size_t(y) * s.image.width + x) * 4 + c];
    const comparison c = compare(native, flipped);
    report("noise, WebGL2 fragment shader (flipped read-back) vs native", c);
    CHECK(c.psnr >= 90.0);
}

TEST_CASE_TEMPLATE("a grid read through the hardware filter stays within its quantisation", B,
                   vulkan, gles) {
    // exact: R32F + texelFetch + grid_trilinear, the native arithmetic (the 90 dB of the other
    // comparisons). R16F keeps 11 significant bits of each voxel and R8 8 bits of the range,
    // and the filter a few bits of sub-texel position, so their renders sit below (the test
    // prints them; brume-bench-scenes measures them at 320 × 180, docs/scenes.md); the floors
    // leave a few dB under the lowest seen. A wrong format, an unnormalised R8 or an
    // off-by-half-texel address costs far more.
    for (const char* name : {"cloud", "fire", "smoke"}) {
        CAPTURE(name);
        sc::scene s = example(name);
        const image native = render_scene_native(s);
        auto& g = std::get<sc::density_grid>(s.medium);
        for (auto [filter, floor] : {std::pair{sc::grid_filter::linear_r16f, 85.0},
                                     std::pair{sc::grid_filter::linear_r8, 57.0}}) {
            g.filter = filter;
            const scene_program p = scene_shaders(s);
            for (const auto& smp : p.shaders.compute.interface.samplers)
                CHECK(smp.filtered == (smp.name == cg::scene_grid_sampler));
            const comparison c = compare(native, B::run(p, s));
            report((std::string(name) + (filter == sc::grid_filter::linear_r8 ? " R8 " : " R16F ") +
                    B::name + " vs native exact")
                       .c_str(),
                   c);
            CHECK(c.psnr >= floor);
            CHECK(c.psnr < 130.0);  // really filtered: not the exact path's agreement
        }
    }
}

TEST_CASE_TEMPLATE("an unbounded height fog renders on the GPU path as natively", B, vulkan, gles) {
    sc::scene s = example("fog");
    std::get<sc::height_fog>(s.medium).bounds.reset();  // everywhere: marched to where T ≈ 0
    s.image = {64, 36};
    const image native = render_scene_native(s);
    const comparison c = compare(native, B::run(scene_shaders(s), s));
    report((std::string("unbounded fog ") + B::name + " vs native").c_str(), c);
    CHECK(c.non_finite == 0);
    CHECK(c.psnr >= 90.0);
    // The fog covers the sky: nowhere is the background seen unattenuated.
    double transmittance = 0;
    for (std::size_t k = 3; k < native.rgba.size(); k += 4)
        transmittance = std::max(transmittance, double(native.rgba[k]));
    CHECK(transmittance < 0.999);
}

TEST_CASE_TEMPLATE("an opaque homogeneous box renders its lit faces on the GPU path as natively", B,
                   vulkan, gles) {
    // σa = σs = 1e25 (the largest coefficient a scene may have): the closed form's lit faces
    // once lost isolated pixels to the rounding of the entry point's light distance
    // (e^(−σt·ε) = 0), differently natively and on the GPU: 25 dB apart at σ = 1e30.
    sc::scene s = example("homogeneous_box");
    auto& box = std::get<sc::homogeneous_box>(s.medium);
    box.sigma_a = box.sigma_s = sc::max_coefficient;
    s.image = {64, 48};
    const image native = render_scene_native(s);
    const comparison c = compare(native, B::run(scene_shaders(s), s));
    report((std::string("opaque box ") + B::name + " vs native").c_str(), c);
    CHECK(c.non_finite == 0);
    CHECK(c.psnr >= 90.0);
    // The lit faces are lit: an opaque medium scatters like a surface, radiance ω·p·E/(1 + b)
    // of order the sun's, and no pixel on the box is black where a neighbour is lit.
    double brightest = 0;
    int dark_in_lit = 0;
    for (int y = 1; y + 1 < native.height; ++y)
        for (int x = 1; x + 1 < native.width; ++x) {
            const float* p = native.pixel(x, y);
            brightest = std::max(brightest, double(p[0]));
            const bool on_box = p[3] < 0.5f;
            const bool neighbours_lit =
                native.pixel(x - 1, y)[0] > 0.01f && native.pixel(x + 1, y)[0] > 0.01f &&
                native.pixel(x, y - 1)[0] > 0.01f && native.pixel(x, y + 1)[0] > 0.01f;
            dark_in_lit += on_box && neighbours_lit && p[0] < 0.25f * native.pixel(x - 1, y)[0];
        }
    CHECK(brightest > 0.01);
    CHECK(dark_in_lit == 0);
}

TEST_CASE("uniform names from scene paths never clash with generated names") {
    // Every path any scene can offer (each medium, phase, light and emission variant) against
    // the names a scene shader generates: kernel functions, the image size, the output and the
    // samplers.
    std::set<std::string> generated = {"brume_width", "brume_height", "brume_pixel",
                                       cg::scene_grid_sampler, cg::scene_emission_sampler};
    for (const std::string& k : brume::kernel::names()) generated.insert("brume_" + k);
    sc::scene s;
    s.light.sun_light = sc::sun{};
    s.light.ambient = sc::vec3(0.1);
    s.emission = sc::blackbody{};
    std::set<std::string> uniforms;
    const sc::medium media[] = {sc::homogeneous_box{},
                                [] {
                                    sc::height_fog f;
                                    f.bounds = sc::box{};
                                    return f;
                                }(),
                                sc::density_grid{}, sc::noise_cloud{}};
    const sc::phase phases[] = {sc::isotropic{}, sc::henyey_greenstein{}, sc::dual_lobe{}};
    for (const sc::medium& m : media)
        for (const sc::phase& p : phases) {
            s.medium = m;
            s.phase = p;
            for (const std::string& path : sc::tweakable_paths(s))
                uniforms.insert(cg::scene_uniform_name(path));
        }
    CHECK(uniforms.size() >= 30);  // the numeric paths of all variants together
    for (const std::string& u : uniforms) {
        CAPTURE(u);
        CHECK(generated.count(u) == 0);
    }
}

// ---- The general shader: the same pixel template, every choice a uniform switch ----------

namespace {

/// The native render the general shader computes: marched, with brume's integrator.
image native_marched(sc::scene s) {
    s.march.integrator = sc::integrator::brume;
    return render_scene_native(s, 0, {}, sc::form::marched);
}

}  // namespace

TEST_CASE_TEMPLATE("the general shader renders every example as the native marched render", B,
                   vulkan, gles) {
    std::vector<std::pair<std::string, sc::scene>> cases;
    for (const char* name : gpu_examples) cases.emplace_back(name, lean_size(example(name)));
    sc::scene unbounded = example("fog");
    std::get<sc::height_fog>(unbounded.medium).bounds.reset();
    unbounded.image = {64, 36};
    cases.emplace_back("unbounded fog", unbounded);
    // A recipe scene: the general shader holds no recipe, it renders brume's integrator.
    sc::scene recipe = lean_size(example("noise"));
    recipe.march.integrator = sc::integrator::recipe;
    cases.emplace_back("noise as a recipe", recipe);
    sc::scene box_span = lean_size(example("cloud"));
    box_span.march.span = sc::march_span::box;
    cases.emplace_back("cloud over its box", box_span);
    for (const auto& [name, s] : cases) {
        CAPTURE(name);
        const image gpu_img = B::run(general_scene_shaders(s), s);
        const comparison c = compare(native_marched(s), gpu_img);
        report((name + ", general shader, " + B::name + " vs native marched").c_str(), c);
        CHECK(c.non_finite == 0);
        CHECK(c.psnr >= 90.0);
    }
}

TEST_CASE_TEMPLATE("one general shader renders other choices through its switch uniforms", B,
                   vulkan, gles) {
    // The program traced for the fog, run with the uniforms of other scenes that need no
    // texture: another medium, phase function and light, chosen at run time.
    const sc::scene fog = lean_size(example("fog"));
    const scene_program fog_program = general_scene_shaders(fog);
    sc::scene box = lean_size(example("homogeneous_box"));
    box.image = fog.image;
    sc::scene noise = lean_size(example("noise"));
    noise.image = fog.image;
    sc::scene dual_dark = noise;
    dual_dark.phase = sc::dual_lobe{0.7, -0.3, 0.25};
    dual_dark.light.sun_light->intensity *= 0.5;
    dual_dark.light.ambient = sc::vec3(0.1, 0.15, 0.2);
    for (const sc::scene* other : {&box, &noise, &dual_dark}) {
        scene_program p = fog_program;
        p.uniforms = cg::general_uniform_values(*other);
        const image gpu_img = B::run(p, *other);
        const image native = native_marched(*other);
        const comparison c = compare(native, gpu_img);
        report(
            (std::string("fog's general shader with another scene's switches, ") + B::name).c_str(),
            c);
        CHECK(c.non_finite == 0);
        CHECK(c.psnr >= 90.0);
        CHECK(compare(native_marched(fog), gpu_img).psnr < 60.0);  // not the fog's image
    }
}
