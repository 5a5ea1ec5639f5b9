// report_svg.cpp - the report's log–log plot of error against run time (report.hpp).
//
// Plain SVG 1.1 (no script, no external resources), so any browser shows it: one series per
// integrator and backend (colour: integrator; marker: backend; hollow: jittered offset), the
// Pareto front of the ranked backend as a dashed line, decade grid lines, axes in ms and %.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "brume/render/report.hpp"

namespace brume::report {

namespace {

const char* colour_of(scenes::integrator m) {
    switch (m) {
        case scenes::integrator::recipe:
            return "#d62728";
        case scenes::integrator::recipe_marched_shadow:
            return "#ff7f0e";
        default:
            return "#1f77b4";
    }
}

std::string decade_label(int e) {
    char buf[32];
    if (e >= 0 && e <= 4)
        std::snprintf(buf, sizeof buf, "%.0f", std::pow(10.0, e));
    else if (e < 0 && e >= -4)
        std::snprintf(buf, sizeof buf, "%.*f", -e, std::pow(10.0, e));
    else
        std::snprintf(buf, sizeof buf, "1e%d", e);
    return buf;
}

std::string escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else
            o += c;
    }
    return o;
}

std::string marker(backend b, double x, double y, const char* colour, bool hollow) {
    char buf[256];
    const std::string fill = hollow ? "none" : colour;
    if (b == backend::native)
        std::snprintf(buf, sizeof buf,
                      "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"%s\" stroke=\"%s\"/>", x, y,
                      fill.c_str(), colour);
    else if (b == backend::vulkan)
        std::snprintf(
            buf, sizeof buf,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"%s\" stroke=\"%s\"/>",
            x - 3.5, y - 3.5, fill.c_str(), colour);
    else
        std::snprintf(
            buf, sizeof buf,
            "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\" stroke=\"%s\"/>", x,
            y - 4.5, x - 4, y + 3.5, x + 4, y + 3.5, fill.c_str(), colour);
    return buf;
}

}  // namespace

std::string svg(const result& r) {
    const double W = 820, H = 520, left = 80, right = 250, top = 50, bottom = 70;
    const double pw = W - left - right, ph = H - top - bottom;
    double tmin = INFINITY, tmax = -INFINITY, emin = INFINITY, emax = -INFINITY;
    for (const row& w : r.rows)
        for (backend b : r.backends) {
            const double t = w.ms[int(b)], e = w.per[int(b)].relative_rmse * 100.0;
            if (!(t > 0.0) || !std::isfinite(t) || !(e > 0.0) || !std::isfinite(e)) continue;
            tmin = std::min(tmin, t), tmax = std::max(tmax, t);
            emin = std::min(emin, e), emax = std::max(emax, e);
        }
    if (!std::isfinite(tmin)) tmin = 1, tmax = 10, emin = 1, emax = 10;
    const int x0 = int(std::floor(std::log10(tmin))),
              x1 = std::max(x0 + 1, int(std::ceil(std::log10(tmax))));
    const int y0 = int(std::floor(std::log10(emin))),
              y1 = std::max(y0 + 1, int(std::ceil(std::log10(emax))));
    auto X = [&](double t) { return left + (std::log10(t) - x0) / double(x1 - x0) * pw; };
    auto Y = [&](double e) { return top + ph - (std::log10(e) - y0) / double(y1 - y0) * ph; };

    std::ostringstream o;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\" "
                  "font-family=\"sans-serif\" font-size=\"12\">\n",
                  W, H, W, H);
    o << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o << "<text x=\"" << left
      << "\" y=\"24\" font-size=\"15\">brume report: " << escape(r.scene_name) << ", " << r.width
      << "x" << r.height << ": error against run time (log-log)</text>\n";
    // Grid and ticks.
    for (int e = x0; e <= x1; ++e) {
        std::snprintf(buf, sizeof buf,
                      "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%s</text>\n",
                      X(std::pow(10.0, e)), top, X(std::pow(10.0, e)), top + ph,
                      X(std::pow(10.0, e)), top + ph + 16, decade_label(e).c_str());
        o << buf;
    }
    for (int e = y0; e <= y1; ++e) {
        std::snprintf(buf, sizeof buf,
                      "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n",
                      left, Y(std::pow(10.0, e)), left + pw, Y(std::pow(10.0, e)), left - 6,
                      Y(std::pow(10.0, e)) + 4, decade_label(e).c_str());
        o << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
                  "stroke=\"black\"/>\n",
                  left, top, pw, ph);
    o << buf;
    std::string backends;
    for (backend b : r.backends)  // each with its timing method
        backends +=
            (backends.empty() ? "" : ", ") + std::string(backend_name(b)) + " " + r.timing[int(b)];
    o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 22
      << "\" text-anchor=\"middle\">run time per frame [ms] (median; " << escape(backends)
      << ")</text>\n";
    o << "<text transform=\"translate(22," << top + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">relative RMSE [%] (RMSE / mean reference "
         "radiance)</text>\n";

    // Points: one series per integrator and backend.
    for (backend b : r.backends)
        for (const row& w : r.rows) {
            const double t = w.ms[int(b)], e = w.per[int(b)].relative_rmse * 100.0;
            if (!(t > 0.0) || !std::isfinite(t) || !(e > 0.0) || !std::isfinite(e)) continue;
            o << "<g><title>" << escape(label(w.s)) << " on " << backend_name(b) << ": "
              << scenes::format_number(e) << " %, " << scenes::format_number(t) << " ms</title>"
              << marker(b, X(t), Y(e), colour_of(w.s.method), w.s.jitter) << "</g>\n";
        }
    // The Pareto front of the ranked backend.
    std::vector<const row*> front;
    for (const row& w : r.rows)
        if (w.pareto && w.e.relative_rmse > 0.0 && std::isfinite(w.e.relative_rmse))
            front.push_back(&w);
    std::sort(front.begin(), front.end(), [&](const row* a, const row* b) {
        return a->ms[int(r.ranked)] < b->ms[int(r.ranked)];
    });
    if (!front.empty()) {
        o << "<polyline fill=\"none\" stroke=\"black\" stroke-dasharray=\"5,3\" points=\"";
        for (const row* w : front) {
            std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(w->ms[int(r.ranked)]),
                          Y(w->e.relative_rmse * 100.0));
            o << buf;
        }
        o << "\"/>\n";
    }
    // Legend.
    double ly = top + 6;
    const double lx = left + pw + 20;
    auto legend_text = [&](const std::string& text) {
        o << "<text x=\"" << lx + 16 << "\" y=\"" << ly + 4 << "\">" << escape(text) << "</text>\n";
        ly += 18;
    };
    for (scenes::integrator m :
         {scenes::integrator::recipe, scenes::integrator::recipe_marched_shadow,
          scenes::integrator::brume}) {
        o << marker(backend::native, lx + 4, ly, colour_of(m), false) << "\n";
        legend_text(scenes::integrator_name(m));
    }
    for (backend b : r.backends) {
        o << marker(b, lx + 4, ly, "#555", false) << "\n";
        legend_text(backend_name(b));
    }
    o << marker(backend::native, lx + 4, ly, "#555", true) << "\n";
    legend_text("hollow: jittered offset");
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" "
                  "stroke-dasharray=\"5,3\"/>\n",
                  lx - 4, ly, lx + 12, ly);
    o << buf;
    legend_text(std::string("Pareto front (") + backend_name(r.ranked) + ")");
    o << "</svg>\n";
    return o.str();
}

}  // namespace brume::report
