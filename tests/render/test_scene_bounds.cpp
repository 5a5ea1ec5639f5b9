// Scene renders on the GPU judged pixel by pixel as `brume check` judges a kernel
// (docs/conformance.md): the template evaluated on conformance::bounded gives, per pixel and
// channel, the value v of its float formulation in real arithmetic and the error bound E_spec a
// conforming float32 GPU may reach; a GPU pixel passes when
//     |gpu − ref| ≤ E_spec + |v − ref| + FLT_MIN,   ref = the double instantiation.
// An early exit within rounding is covered by the bounded loop (both outcomes merged), and a
// floor() or int() that rounding can move to another integer by conformance::explore_paths
// (every outcome run, the runs merged). The few pixels left open (more open decisions than
// explored before a table read, a divisor that may be near 0) are not judged, as in brume
// check; their share is printed and bounded.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <brume/conformance/bounded.hpp>
#include <brume/render/scene_renderer.hpp>
#include <brume/scene_io/load.hpp>

#include "scene_test.hpp"

namespace bc = brume::conformance;
namespace gpu = brume::gpu;
namespace sc = brume::scenes;
using namespace brume::render;
using namespace scene_test;
using B = bc::bounded;

namespace {

/// Per pixel and channel: the bound (E_spec + |v − ref| + FLT_MIN) and the reference; a
/// negative bound marks a pixel left unjudged.
struct pixel_bounds {
    image ref;
    std::vector<double> allowed;
    std::size_t open = 0;
    std::string reason;    ///< why the first open pixel is open
    std::size_t runs = 0;  ///< bounded evaluations, every outcome of the open decisions
};

pixel_bounds bounds_of(const sc::scene& s, sc::form f = sc::form::closed) {
    const int w = s.image.width, h = s.image.height;
    const double_pixels ref_d(s);
    const auto vb = sc::bind_values<B>(s, sc::literal_source<B>{});
    const std::vector<glm::vec3> table = sc::emission_table(s);
    const auto* g = std::get_if<sc::density_grid>(&s.medium);
    // The texel reads on bounded: the stored float exactly (texelFetch returns it), an index
    // that may land on two texels left open.
    struct fetcher {
        const std::vector<float>* data;
        int nx, ny;
        B fetch(const bc::bounded_int& i, const bc::bounded_int& j,
                const bc::bounded_int& k) const {
            if (!i.certain() || !j.certain() || !k.certain())
                bc::diagnostics().flag("grid texel index");
            return B((*data)[std::size_t(i.v) +
                             std::size_t(nx) * (std::size_t(j.v) + std::size_t(ny) * k.v)]);
        }
    };
    const fetcher texels{g ? &g->densities : nullptr, g ? g->dimensions[0] : 1,
                         g ? g->dimensions[1] : 1};
    auto grid_b = [&](const brume::vec3<B>& p, const brume::vec3<B>& lo, const brume::vec3<B>& hi) {
        return brume::sample_grid_exact<B>(texels, p, lo, hi, bc::bounded_int(g->dimensions[0]),
                                           bc::bounded_int(g->dimensions[1]),
                                           bc::bounded_int(g->dimensions[2]));
    };
    auto lut_b = [&](const bc::bounded_int& k) {
        if (!k.certain()) bc::diagnostics().flag("emission table index");
        const glm::vec3 c = table[std::size_t(k.v)];
        return brume::vec3<B>(B(c.x), B(c.y), B(c.z));
    };
    pixel_bounds r;
    r.ref = image(w, h);
    r.allowed.assign(std::size_t(w) * h * 4, 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec4 ref = ref_d(x, y, f);
            bc::path_count runs;
            const brume::vec4<B> b = bc::explore_paths(
                [&] {
                    return sc::render_scene_pixel<B>(s, vb, bc::bounded_int(x), bc::bounded_int(y),
                                                     bc::bounded_int(w), bc::bounded_int(h), grid_b,
                                                     lut_b, f);
                },
                &runs);
            r.runs += std::size_t(runs.runs);
            const B comps[4] = {b.x, b.y, b.z, b.w};
            bool open = bc::diagnostics().ambiguous > 0;
            for (const B& c : comps) open = open || !std::isfinite(c.e);
            r.open += open ? 1 : 0;
            if (open && r.reason.empty())
                r.reason = bc::diagnostics().ambiguous > 0
                               ? bc::diagnostics().ambiguity
                               : "an unbounded result (" + bc::diagnostics().unbounded + ")";
            for (int c = 0; c < 4; ++c) {
                r.ref.pixel(x, y)[c] = float(ref[c]);
                r.allowed[(std::size_t(y) * w + x) * 4 + c] =
                    open ? -1.0
                         : comps[c].e + std::fabs(comps[c].v - ref[c]) + 1.1754943508222875e-38;
            }
        }
    return r;
}

/// Judges `got` against `pb` and prints the tally; `what` names the shader.
void judge(const sc::scene& s, const pixel_bounds& pb, const image& got, const std::string& what) {
    std::size_t judged = 0, failed = 0;
    double worst = 0;              // largest |gpu − ref| / allowed
    std::vector<double> relative;  // allowed / |ref| of the judged colour values
    for (std::size_t k = 0; k < got.rgba.size(); ++k) {
        if (pb.allowed[k] < 0) continue;
        ++judged;
        if (k % 4 != 3 && pb.ref.rgba[k] > 0) relative.push_back(pb.allowed[k] / pb.ref.rgba[k]);
        const double err = std::fabs(double(got.rgba[k]) - double(pb.ref.rgba[k]));
        failed += err <= pb.allowed[k] ? 0 : 1;
        worst = std::max(worst, err / pb.allowed[k]);
    }
    const std::size_t pixels = std::size_t(s.image.width) * s.image.height;
    std::sort(relative.begin(), relative.end());
    const double median = relative.empty() ? 0 : relative[relative.size() / 2];
    const double top = relative.empty() ? 0 : relative.back();
    std::printf(
        "%s: %zu of %zu pixels judged (%zu left open by the rules%s%s; %.2f "
        "evaluations per pixel), %zu channel values outside their bound, worst %.1f %% "
        "of the bound used; bound/value median %.2g, largest %.2g\n",
        what.c_str(), judged / 4, pixels, pb.open, pb.open ? ", e.g. " : "", pb.reason.c_str(),
        double(pb.runs) / double(pixels), failed, worst * 100, median, top);
    CHECK(failed == 0);
    // The bounded run covers an early exit within rounding and every integer an open
    // floor() may give (explore_paths); what remains open is rare: a read at an index
    // beyond the explored decisions, a bound the rules do not give (a divisor near 0).
    CHECK(judged / 4 >= pixels * 95 / 100);
}

const char* const examples[] = {"homogeneous_box", "fog", "noise", "cloud", "fire", "smoke"};

/// An example at the bounds' size: every pixel of a small image (bounded evaluation is slow),
/// smaller under BRUME_LEAN_TESTS (the asan test preset).
sc::scene bounds_example(const char* name) {
    sc::scene s = example(name);
    s.image = std::getenv("BRUME_LEAN_TESTS") ? sc::image_size{16, 12} : sc::image_size{32, 24};
    return s;
}

}  // namespace

TEST_CASE_TEMPLATE("every judged pixel of every example is within its derived GPU bound", Bk,
                   vulkan, gles) {
    for (const char* name : examples) {
        CAPTURE(name);
        const sc::scene s = bounds_example(name);
        // The bounds depend on the scene alone: derived once for both backends.
        static std::map<std::string, pixel_bounds> derived;
        if (!derived.count(name)) derived.emplace(name, bounds_of(s));
        judge(s, derived.at(name), Bk::run(scene_shaders(s), s),
              std::string(name) + " on " + Bk::name);
    }
}

TEST_CASE_TEMPLATE("the general shader: every judged pixel of every example within its bound", Bk,
                   vulkan, gles) {
    // The general shader marches every medium with brume's integrator and takes every choice
    // from a uniform switch: judged against the bounds of the marched pixel of the same
    // template with literal switches.
    for (const char* name : examples) {
        CAPTURE(name);
        const sc::scene s = bounds_example(name);
        static std::map<std::string, pixel_bounds> derived;
        if (!derived.count(name)) derived.emplace(name, bounds_of(s, sc::form::marched));
        judge(s, derived.at(name), Bk::run(general_scene_shaders(s), s),
              std::string(name) + ", general shader, on " + Bk::name);
    }
}
