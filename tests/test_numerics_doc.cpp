// docs/numerics.md against a fresh measurement: the doc quotes the Markdown table of
// brume-numerics (examples/numerics.cpp) between <!-- numerics-table:begin --> and
// <!-- numerics-table:end -->. This test runs the same measurement (brume/conformance/numerics.hpp)
// and checks that
//   - the tool measures exactly brume::all_kernels, in its order, and every kernel of
//     all_kernels has a row in the quoted table and a section in the doc, and the table has no
//     other rows; every per-kernel entry of the measurement names a kernel of all_kernels;
//   - the descriptive cells (domain, stable form, reference, error measure, samples) are the
//     tool's, verbatim;
//   - every quoted error (float and double, relative and ulp) is at least the measured one
//     (the doc never understates) and at most twice it (so it stays informative);
//   - no kernel produced a bad sample (non-finite, negative, cosθ outside [−1, 1], hit-flag
//     mismatch).
// If a kernel changes, regenerate with `brume-numerics --update-doc docs/numerics.md`.
#include <doctest/doctest.h>

#include <brume/conformance/numerics.hpp>

#include <brume/kernels.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace nm = brume_numerics;

// BRUME_LEAN_TESTS (set by the asan test preset): every 8th extra sample only, so the figures
// are at most the full measurement's; the quoted ones must still bound them, and the twofold
// and sample-count checks are left to the full run (the release preset).
const bool lean = std::getenv("BRUME_LEAN_TESTS") != nullptr;

const std::vector<nm::kernel_report>& measured() {
    static const std::vector<nm::kernel_report> rows = nm::measure_all(true, lean ? 8 : 1);
    return rows;
}

std::string read_doc() {
    std::ifstream in(BRUME_SOURCE_DIR "/docs/numerics.md");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

/// The cells of a Markdown table row; `\|` is an escaped bar inside a cell (kept as written).
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
            cur += "\\|";
            ++i;
        } else if (line[i] == '|') {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += line[i];
        }
    }
    out.push_back(trim(cur));
    // A row "| a | b |" splits into "", "a", "b", "": drop the outer empties.
    if (!out.empty() && out.front().empty()) out.erase(out.begin());
    if (!out.empty() && out.back().empty()) out.pop_back();
    return out;
}

struct quoted_table {
    bool found = false;
    std::vector<std::string> header;
    std::map<std::string, std::vector<std::string>> rows;  // kernel name (no backticks) → cells
    std::vector<std::string> order;
};

quoted_table parse(const std::string& doc) {
    quoted_table t;
    const std::string begin = "<!-- numerics-table:begin -->", end = "<!-- numerics-table:end -->";
    const auto b = doc.find(begin), e = doc.find(end);
    if (b == std::string::npos || e == std::string::npos || e < b) return t;
    t.found = true;
    std::istringstream lines(doc.substr(b + begin.size(), e - b - begin.size()));
    std::string line;
    int row = 0;
    while (std::getline(lines, line)) {
        line = trim(line);
        if (line.empty() || line[0] != '|') continue;
        const auto c = cells(line);
        if (row++ == 0) {
            t.header = c;
            continue;
        }
        if (!c.empty() && c[0].rfind("---", 0) == 0) continue;  // the alignment row
        std::string name = c.empty() ? "" : c[0];
        if (name.size() >= 2 && name.front() == '`' && name.back() == '`')
            name = name.substr(1, name.size() - 2);
        t.order.push_back(name);
        t.rows[name] = c;
    }
    return t;
}

int column(const quoted_table& t, const std::string& name) {
    for (std::size_t i = 0; i < t.header.size(); ++i)
        if (t.header[i] == name) return int(i);
    return -1;
}

const quoted_table& doc_table() {
    static const quoted_table t = parse(read_doc());
    return t;
}

/// The quoted figure bounds the measured one from above, and by at most a factor of two.
void check_figure(const std::string& kernel, const std::string& what, const std::string& text,
                  long double measured) {
    INFO(kernel, " ", what, ": quoted \"", text, "\", measured ", double(measured));
    char* end = nullptr;
    const double quoted = std::strtod(text.c_str(), &end);
    REQUIRE(end != text.c_str());
    CHECK(*end == '\0');
    CHECK(measured <= quoted * (1 + 1e-12L));
    if (lean) return;
    if (measured == 0)
        CHECK(quoted == 0);
    else
        CHECK(quoted <= 2 * measured);
}

/// The comment blocks of the kernel headers, each with the kernel it documents: a run of
/// comment lines documents the function defined right after it (the name before the first
/// `(` of the first line that is not a comment or a template head); inside a run, a line
/// `//   name(...` starts a section documenting `name` (emission.hpp's file comment).
std::multimap<std::string, std::string> header_comments() {
    std::multimap<std::string, std::string> out;
    for (const auto& entry :
         std::filesystem::directory_iterator(BRUME_SOURCE_DIR "/include/brume")) {
        if (entry.path().extension() != ".hpp") continue;
        std::ifstream in(entry.path());
        std::string line, block, section, section_name;
        auto flush_section = [&] {
            if (!section_name.empty()) out.emplace(section_name, section);
            section.clear();
            section_name.clear();
        };
        bool pending = false;  // a block waits for its definition line
        while (std::getline(in, line)) {
            const std::string t = trim(line);
            if (t.rfind("//", 0) == 0) {
                if (!pending) block.clear();
                pending = true;
                block += t + "\n";
                const auto open = t.find('(');
                if (t.rfind("//   ", 0) == 0 && t.size() > 5 && t[5] != ' ' &&
                    open != std::string::npos) {
                    const std::string name = t.substr(5, open - 5);
                    if (!name.empty() &&
                        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_0123456789") ==
                            std::string::npos) {
                        flush_section();
                        section_name = name;
                    }
                }
                if (!section_name.empty()) section += t + "\n";
                continue;
            }
            flush_section();
            if (!pending || t.empty() || t.rfind("template", 0) == 0 || t.rfind("requires", 0) == 0)
                continue;
            pending = false;
            const auto open = t.find('(');
            if (open == std::string::npos) continue;
            auto b = t.find_last_of(" *&>", open);
            const std::string name = t.substr(b == std::string::npos ? 0 : b + 1,
                                              open - (b == std::string::npos ? 0 : b + 1));
            out.emplace(name, block);
        }
    }
    return out;
}

}  // namespace

// One test case, so that CTest runs the measurement (about 2 s of CPU in Release) once; each
// check is a subcase of it, reported under its own name.
TEST_CASE("docs/numerics.md agrees with a fresh brume-numerics measurement") {
    SUBCASE("docs/numerics.md quotes the brume-numerics table with the command that produced it") {
        const std::string doc = read_doc();
        REQUIRE(!doc.empty());
        CHECK(doc.find("brume-numerics --update-doc docs/numerics.md") != std::string::npos);
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        // The header is the tool's, verbatim.
        CHECK(cells(std::string(nm::table_header())
                        .substr(0, std::string(nm::table_header()).find('\n'))) == t.header);
    }
    SUBCASE(
        "docs/numerics.md's table and measured lines are what brume-numerics --update-doc writes") {
        // The full measurement (release preset) is deterministic: the doc's generated parts
        // are its output byte for byte, the prose around them untouched. The lean run samples
        // less, so it is held to the bounds below instead.
        const std::string doc = read_doc();
        if (!lean) {
            const std::string fresh = nm::updated_doc(doc, measured());
            CHECK_MESSAGE(
                fresh == doc,
                "regenerate: build/release/examples/brume-numerics --update-doc docs/numerics.md");
        }
        // The generator finds what it rewrites, and refuses a doc without it.
        CHECK_THROWS_WITH_AS(nm::updated_doc("no markers", measured()),
                             doctest::Contains("table markers"), std::runtime_error);
        std::string no_line = doc;
        const std::size_t at = no_line.find(std::string("\n") + nm::measured_prefix);
        REQUIRE(at != std::string::npos);
        no_line.replace(at + 1, std::string(nm::measured_prefix).size(), "Quoted: ");
        CHECK_THROWS_WITH_AS(nm::updated_doc(no_line, measured()),
                             doctest::Contains("has no line starting"), std::runtime_error);
    }

    SUBCASE("brume-numerics measures every kernel of brume::all_kernels, in its order") {
        std::vector<std::string> tool;
        for (const auto& r : measured()) tool.push_back(r.kernel);
        CHECK(tool == brume::kernel::names());
        // A per-kernel entry (extra samples, reference) for a kernel that no longer exists
        // would silently measure nothing.
        for (const auto& [name, spec] : nm::kernel_specs()) {
            INFO("numerics entry ", name);
            CHECK(std::find(tool.begin(), tool.end(), name) != tool.end());
        }
    }
    SUBCASE("every kernel of brume::all_kernels has a row and a section in docs/numerics.md") {
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        const std::string doc = read_doc();
        const std::vector<std::string> names = brume::kernel::names();
        for (const std::string& name : names) {
            INFO("kernel ", name);
            CHECK(t.rows.count(name) == 1);
            CHECK(doc.find("### `" + name + "`") != std::string::npos);
        }
        CHECK(t.order == names);  // and no other rows, in all_kernels' order
    }
    SUBCASE("the descriptive cells of the quoted table are the tool's verbatim") {
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        const std::string tool = nm::markdown_table(measured());
        std::istringstream lines(tool);
        std::string line;
        std::getline(lines, line);  // header
        std::getline(lines, line);  // alignment
        while (std::getline(lines, line)) {
            const auto c = cells(line);
            const std::string name = c[0].substr(1, c[0].size() - 2);
            INFO("kernel ", name);
            const auto it = t.rows.find(name);
            if (it == t.rows.end()) continue;  // reported by the subcase above
            REQUIRE(it->second.size() == c.size());
            const int samples = column(t, "samples");
            for (int k = 0; k < samples; ++k)
                CHECK(it->second[std::size_t(k)] == c[std::size_t(k)]);
            if (lean)  // a subset of the quoted samples
                CHECK(std::stol(c[std::size_t(samples)]) <=
                      std::stol(it->second[std::size_t(samples)]));
            else
                CHECK(it->second[std::size_t(samples)] == c[std::size_t(samples)]);
        }
    }
    SUBCASE(
        "the quoted float and double errors bound the measured ones and overstate them at most "
        "twofold") {
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        const int frel = column(t, "float max rel"), fulp = column(t, "float max ulp");
        const int drel = column(t, "double max rel"), dulp = column(t, "double max ulp");
        REQUIRE(frel >= 0);
        REQUIRE(fulp >= 0);
        REQUIRE(drel >= 0);
        REQUIRE(dulp >= 0);
        for (const auto& r : measured()) {
            const auto it = t.rows.find(r.kernel);
            if (it == t.rows.end()) continue;
            const auto& c = it->second;
            REQUIRE(c.size() == t.header.size());
            check_figure(r.kernel, "float max rel", c[std::size_t(frel)], r.as_float.max_rel);
            check_figure(r.kernel, "float max ulp", c[std::size_t(fulp)], r.as_float.max_ulp);
            check_figure(r.kernel, "double max rel", c[std::size_t(drel)], r.as_double.max_rel);
            check_figure(r.kernel, "double max ulp", c[std::size_t(dulp)], r.as_double.max_ulp);
        }
    }
    SUBCASE(
        "no kernel gives a non-finite or negative or out-of-range result on the sampled domains") {
        for (const auto& r : measured()) {
            INFO("kernel ", r.kernel, ": float ", r.as_float.first_bad, "; double ",
                 r.as_double.first_bad);
            CHECK(r.as_float.bad == 0);
            CHECK(r.as_double.bad == 0);
            CHECK(r.as_float.samples == r.as_double.samples);
            CHECK(r.as_float.samples > 0);
            // Every kernel gets its description's cases, extremes and draws.
            const auto d = [&] {
                brume::kernel::description out;
                brume::all_kernels::for_each([&]<class K>() {
                    if (r.kernel == K::name) out = K::describe();
                });
                return out;
            }();
            if (brume::kernel::record_floats(d) > 0)
                CHECK(r.as_float.samples >=
                      long(d.cases.size()) + long(nm::description_draws / std::max(d.cost, 1.0)));
        }
    }
    SUBCASE("each kernel's section quotes the same figures as the table") {
        // Every section ends with "Measured (from the table): float max rel A, max ulp B; double max
        // rel C, max ulp D." — the prose must not drift from the table it summarises.
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        const std::string doc = read_doc();
        for (const auto& r : measured()) {
            INFO("kernel ", r.kernel);
            const auto it = t.rows.find(r.kernel);
            if (it == t.rows.end()) continue;
            const auto& c = it->second;
            const auto at = [&](const char* col) { return c[std::size_t(column(t, col))]; };
            const std::string expected = "Measured (from the table): float max rel " +
                                         at("float max rel") + ", max ulp " + at("float max ulp") +
                                         "; double max rel " + at("double max rel") + ", max ulp " +
                                         at("double max ulp") + ".";
            const auto start = doc.find("### `" + std::string(r.kernel) + "`");
            REQUIRE(start != std::string::npos);
            const auto next = doc.find("\n#", start + 1);
            const std::string section =
                doc.substr(start, next == std::string::npos ? std::string::npos : next - start);
            INFO("expected the line: ", expected);
            CHECK(section.find(expected) != std::string::npos);
        }
    }
    SUBCASE("each kernel's header comment that quotes a float error quotes the table's") {
        // A comment documenting a kernel that says "Float error: X" has X the table's float max
        // rel: the header never drifts from the measurement. The kernels that quote one:
        const std::vector<std::string> quoting = {"one_minus_exp",
                                                  "one_minus_exp_over_x",
                                                  "transmittance",
                                                  "hg_phase",
                                                  "dual_lobe_hg_phase",
                                                  "sample_hg",
                                                  "direction_from_cos_theta",
                                                  "single_scatter_albedo",
                                                  "planck",
                                                  "blackbody_xyz",
                                                  "blackbody_rgb",
                                                  "blackbody_luminance",
                                                  "density_to_temperature",
                                                  "lut_lookup",
                                                  "intersect_box",
                                                  "shadow_transmittance",
                                                  "shadow_transmittance_graded",
                                                  "march",
                                                  "value_noise",
                                                  "cloud_density",
                                                  "camera_ray",
                                                  "project_to_pixel",
                                                  "exponential_fog_optical_depth",
                                                  "fbm_noise",
                                                  "homogeneous_box_sun_integral",
                                                  "grid_trilinear",
                                                  "transmittance_exp2",
                                                  "hg_phase_schlick"};
        const quoted_table& t = doc_table();
        REQUIRE(t.found);
        const auto comments = header_comments();
        for (const auto& r : measured()) {
            const auto it = t.rows.find(r.kernel);
            if (it == t.rows.end()) continue;
            const std::string figure =
                "Float error: " + it->second[std::size_t(column(t, "float max rel"))];
            const std::string name = r.kernel;
            INFO("kernel ", name, ": expected \"", figure, "\" in its header comment");
            bool any = false, quoted = false;
            const auto range = comments.equal_range(name);
            for (auto c = range.first; c != range.second; ++c) {
                any = any || c->second.find("Float error: ") != std::string::npos;
                quoted = quoted || c->second.find(figure) != std::string::npos;
            }
            const bool listed = std::find(quoting.begin(), quoting.end(), name) != quoting.end();
            CHECK(any == listed);
            if (any) CHECK(quoted);
        }
    }
}
