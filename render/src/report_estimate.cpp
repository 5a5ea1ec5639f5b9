// report_estimate.cpp - the a-priori error of a setting from probe pixels (report.hpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include <brume/scene_render.hpp>

#include "brume/render/report.hpp"
#include "brume/render/scene_renderer.hpp"

namespace brume::report {

namespace sc = brume::scenes;

namespace {

/// The pixels of `s` at `pixels`, rendered in double by its pixel template (form `f`): the
/// medium's radiance r, g, b per pixel (less T·background, as compare), over `threads` threads.
std::vector<double> probe(const sc::scene& s, const std::vector<std::pair<int, int>>& pixels,
                          sc::form f, unsigned threads) {
    const render::double_pixels pixel(s);
    std::vector<double> out(pixels.size() * 3);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t k = next++; k < pixels.size(); k = next++) {
            const glm::dvec4 c = pixel(pixels[k].first, pixels[k].second, f);
            for (int j = 0; j < 3; ++j) out[k * 3 + std::size_t(j)] = c[j] - c[3] * s.background[j];
        }
    };
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    return out;
}

}  // namespace

estimator::estimator(const sc::scene& s, unsigned threads) : scene_(s), threads_(threads) {
    // A lattice of one pixel in 4x4, at least 8x8 pixels, at the centres of its cells.
    const int nx = std::max(8, s.image.width / 4), ny = std::max(8, s.image.height / 4);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            pixels_.emplace_back(
                std::min(s.image.width - 1, int((i + 0.5) * s.image.width / nx)),
                std::min(s.image.height - 1, int((j + 0.5) * s.image.height / ny)));
    sc::scene ref = s;
    ref.tweakable.clear();
    ref.march.integrator = sc::integrator::brume;
    ref.march.span = sc::march_span::box;
    ref.march.steps = 2048;
    ref.march.offset = 0.5;
    ref.march.exit_transmittance = 0.0;
    if (ref.light.sun_light) ref.light.sun_light->shadow_steps = 256;
    if (auto* e = std::get_if<sc::blackbody>(&ref.emission)) e->lut_size = sc::max_lut_size;
    reference_ = probe(ref, pixels_, sc::form::closed, threads_);
}

double estimator::operator()(const setting& k) const {
    const std::vector<double> got = probe(
        apply(scene_, k), pixels_, k.closed_form ? sc::form::closed : sc::form::marched, threads_);
    double sq = 0.0, sum = 0.0;
    for (std::size_t j = 0; j < got.size(); ++j) {
        const double d = got[j] - reference_[j];
        sq += d * d;
        sum += reference_[j];
    }
    const double n = double(got.size());
    const double mean = sum / n, rmse = std::sqrt(sq / n);
    return mean > 0.0 ? rmse / mean : (rmse > 0.0 ? INFINITY : 0.0);
}

}  // namespace brume::report
