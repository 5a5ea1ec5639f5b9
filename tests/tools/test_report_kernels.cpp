// brume report --kernels as a user runs it (tools/kernel_report.cpp, docs/report.md): every
// kernel of `brume list` has a row, the variants show their error against the kernel they
// stand in for, the error columns are reproducible and are docs/numerics.md's, bad input exits
// 2 without a file. The CLI runs use --quick and the native cost column only (cheap under the
// sanitizers), except one kernel's GPU columns: timed dispatches, the method stated.
#include "run_tool.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <brume/kernels.hpp>

#include "kernel_report_measure.hpp"

namespace {

using cells = std::vector<std::string>;

/// Fields of one CSV line ("" quoting as kernel_report_csv writes it).
cells csv_fields(const std::string& line) {
    cells out(1);
    bool quoted = false;
    for (char c : line) {
        if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            out.emplace_back();
        else
            out.back() += c;
    }
    return out;
}

struct csv_table {
    std::map<std::string, std::size_t> column;
    std::vector<cells> rows;
    std::string at(const cells& row, const std::string& name) const {
        const auto it = column.find(name);
        REQUIRE_MESSAGE(it != column.end(), "no CSV column ", name);
        return row.at(it->second);
    }
    /// The row of kernel k with variant v.
    const cells* find(const std::string& k, const std::string& v = "") const {
        for (const cells& r : rows)
            if (at(r, "kernel") == k && at(r, "variant") == v) return &r;
        return nullptr;
    }
};

csv_table parse_csv(const std::string& text) {
    csv_table t;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    const cells head = csv_fields(line);
    for (std::size_t k = 0; k < head.size(); ++k) t.column[head[k]] = k;
    while (std::getline(in, line))
        if (!line.empty()) t.rows.push_back(csv_fields(line));
    return t;
}

std::vector<std::string> lines_of(const std::string& s) {
    std::vector<std::string> v;
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);)
        if (!l.empty()) v.push_back(l);
    return v;
}

/// The cells of a table line split at '|' (the stdout table or a Markdown row), trimmed.
cells bar_cells(const std::string& line) {
    cells out(1);
    for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
            out.back() += "\\|";
            ++i;
        } else if (line[i] == '|') {
            out.emplace_back();
        } else {
            out.back() += line[i];
        }
    }
    for (std::string& c : out) {
        c.erase(0, c.find_first_not_of(' '));
        c.erase(c.find_last_not_of(' ') + 1);
    }
    return out;
}

double number(const std::string& s) { return s.empty() ? std::nan("") : std::stod(s); }

csv_table report_of(const std::string& kernels) {
    const fs::path csv = scratch() / "kernels.csv";
    const Run r =
        run_cli("report --kernels --quick --backend native " + kernels + " --csv " + q(csv));
    INFO(r.err);
    REQUIRE(r.status == 0);
    return parse_csv(slurp(csv));
}

/// One quick native report of every kernel, shared by the test cases of a process.
const csv_table& quick_report() {
    static const csv_table t = report_of("");
    return t;
}

// BRUME_LEAN_TESTS (the asan test preset): each test case is a process of its own, so the
// cases that read only the variants' rows measure only the kernels they read; the case that
// needs every kernel still runs the whole report.
const bool lean = std::getenv("BRUME_LEAN_TESTS") != nullptr;

/// The rows of the kernels with variants (and hg_phase): the whole report, or lean just those.
const csv_table& variant_report() {
    if (!lean) return quick_report();
    static const csv_table t = report_of(
        "--kernel "
        "hg_phase,hg_phase_schlick,transmittance_exp2,lut_lookup,shadow_transmittance,fbm_noise");
    return t;
}

}  // namespace

TEST_CASE("brume report --kernels has a row for every kernel of brume list, and the variants") {
    const Run list = run_cli("list");
    REQUIRE(list.status == 0);
    const std::vector<std::string> kernels = lines_of(list.out);
    REQUIRE(kernels.size() > 30);
    const csv_table& t = quick_report();
    std::size_t plain = 0;
    for (const cells& r : t.rows) plain += t.at(r, "variant").empty() ? 1 : 0;
    CHECK(plain == kernels.size());
    for (const std::string& k : kernels) {
        INFO("kernel ", k);
        const cells* r = t.find(k);
        REQUIRE(r != nullptr);
        CHECK(std::stol(t.at(*r, "samples")) > 0);
        CHECK(number(t.at(*r, "float_max_rel")) >= 0);
        CHECK(number(t.at(*r, "native_ns")) >= 0);
        CHECK(t.at(*r, "vulkan_ns").empty());  // not asked for
        CHECK(t.at(*r, "gles_ns").empty());
    }
    for (const char* v : {"blackbody table, entries = 16", "blackbody table, entries = 1024"})
        CHECK(t.find("lut_lookup", v) != nullptr);
    for (const char* v : {"steps = 1", "steps = 32"}) CHECK(t.find("shadow_transmittance", v));
    for (const char* v : {"octaves = 1", "octaves = 8"}) CHECK(t.find("fbm_noise", v));
}

TEST_CASE("brume report --kernels: each variant's error against the kernel it stands in for") {
    const csv_table& t = variant_report();
    auto exact_error = [&](const std::string& k, const std::string& v = "") {
        const cells* r = t.find(k, v);
        REQUIRE_MESSAGE(r != nullptr, k, " ", v);
        return number(t.at(*r, "exact_max_error"));
    };
    // Schlick is an approximation: tens of percent off HG somewhere; exp2 only rounds worse.
    CHECK(exact_error("hg_phase_schlick") > 0.05);
    CHECK(exact_error("transmittance_exp2") < 1e-4);
    CHECK(t.at(*t.find("hg_phase_schlick"), "exact") == "hg_phase");
    // More table entries, shadow steps and octaves: less error, down to small.
    double last = INFINITY;
    for (int n : {16, 64, 256, 1024}) {
        const double e =
            exact_error("lut_lookup", "blackbody table, entries = " + std::to_string(n));
        CHECK(e < last);
        last = e;
    }
    CHECK(last < 1e-3);
    CHECK(exact_error("shadow_transmittance", "steps = 32") <
          0.2 * exact_error("shadow_transmittance", "steps = 1"));
    CHECK(exact_error("fbm_noise", "octaves = 8") < 0.1 * exact_error("fbm_noise", "octaves = 1"));
    // A plain kernel has no such column.
    CHECK(t.at(*t.find("hg_phase"), "exact").empty());
    CHECK(t.at(*t.find("hg_phase"), "exact_max_error").empty());
}

TEST_CASE("brume report --kernels: the error columns are reproducible") {
    const csv_table& t = variant_report();
    const fs::path csv = scratch() / "again.csv";
    const Run r = run_cli(
        "report --kernels --quick --backend native --kernel "
        "hg_phase_schlick,lut_lookup,fbm_noise --csv " +
        q(csv));
    REQUIRE(r.status == 0);
    const csv_table again = parse_csv(slurp(csv));
    REQUIRE(again.rows.size() == 1 + 1 + 4 + 1 + 6);
    for (const cells& row : again.rows) {
        const cells* first = t.find(again.at(row, "kernel"), again.at(row, "variant"));
        REQUIRE(first != nullptr);
        for (const char* c : {"samples", "float_max_rel", "float_max_ulp", "exact",
                              "exact_max_error", "exact_samples"})
            CHECK(again.at(row, c) == t.at(*first, c));
    }
}

TEST_CASE("brume report --kernels quotes docs/numerics.md's float errors") {
    // Without --quick the error columns are the numerics measurement itself: the table's
    // figures (rounded up as the doc rounds them) equal the doc's.
    const Run r =
        run_cli("report --kernels --backend native --kernel optical_depth,transmittance_exp2");
    REQUIRE(r.status == 0);
    const std::string doc = slurp(fs::path(BRUME_SOURCE_DIR) / "docs" / "numerics.md");
    for (const std::string k : {"optical_depth", "transmittance_exp2"}) {
        INFO("kernel ", k);
        cells report_row, doc_row;
        for (const std::string& l : lines_of(r.out))
            if (l.rfind(k + " ", 0) == 0) report_row = bar_cells(l);
        for (const std::string& l : lines_of(doc))
            if (l.rfind("| `" + k + "` |", 0) == 0) doc_row = bar_cells(l);
        REQUIRE(report_row.size() >= 4);
        REQUIRE(doc_row.size() == 12);       // leading and trailing bar: 10 columns
        CHECK(report_row[2] == doc_row[7]);  // float max rel
        CHECK(report_row[3] == doc_row[8]);  // float max ulp
    }
}

namespace {

// exp2 of the optical depth without the factor log2(e): the slip a cheaper variant can hide.
struct exp2_without_log2e {
    static constexpr const char* name = "exp2_without_log2e";
    static constexpr bool boundary = false;
    static brume::kernel::description describe() {
        return brume::describe::transmittance_exp2::describe();
    }
    static void evaluate(auto& a) {
        auto s = a.f();
        auto d = a.f();
        a.out(brume::exp2(-brume::optical_depth(s, d)));
    }
};

}  // namespace

TEST_CASE("a broken variant shows a large error against its exact kernel") {
    namespace kc = brume::tools::kernel_cost;
    namespace d = brume::describe;
    const std::vector<kc::record> rs =
        brume_numerics::description_records(d::transmittance::describe(), "transmittance");
    const kc::approximation good =
        kc::approximation_error<d::transmittance_exp2, d::transmittance>(rs, false);
    const kc::approximation bad =
        kc::approximation_error<exp2_without_log2e, d::transmittance>(rs, false);
    CHECK(good.samples == long(rs.size()));
    CHECK(good.max_error < 1e-4);
    CHECK(bad.max_error > 0.1);
    INFO(bad.worst);
    CHECK(!bad.worst.empty());
}

TEST_CASE("brume report bad input: exit 2, a clear message, no file") {
    const fs::path csv = scratch() / "never.csv";
    Run r = run_cli("report --kernels --backend metal --csv " + q(csv));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "metal"));
    CHECK(contains(r.err, "native"));
    CHECK(!fs::exists(csv));

    r = run_cli("report --kernels --quick --backend native --csv " +
                q(scratch() / "no-such-dir" / "k.csv"));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "--csv"));
    CHECK(r.out.empty());  // nothing measured
    CHECK(!fs::exists(scratch() / "no-such-dir"));

    r = run_cli("report --kernels --quick --kernel no_such_kernel --csv " + q(csv));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "unknown kernel 'no_such_kernel'"));
    CHECK(contains(r.err, "hg_phase_schlick"));
    CHECK(!fs::exists(csv));

    r = run_cli("report --csv " + q(csv));
    CHECK(r.status == 2);
    CHECK(contains(r.err, "--kernels"));
    CHECK(!fs::exists(csv));
}

TEST_CASE("brume report --kernels on the GPU paths: timed dispatches, more work costs more") {
    const fs::path csv = scratch() / "gpu.csv";
    // Other work only adds time, but beside a parallel sanitized test run one run's noise can
    // exceed the difference (seen once: 32 steps at 0.00 ± 112.6 ns against 1 step at 19.1 ±
    // 16.3): the ordering must show in one of up to three runs, the rest in every run.
    bool ordered = false;
    for (int attempt = 0; attempt < 3 && !ordered; ++attempt) {
        CAPTURE(attempt);
        const Run r = run_cli(
            "report --kernels --quick --backend vulkan,gles --kernel shadow_transmittance --csv " +
            q(csv));
        INFO(r.out, r.err);
        REQUIRE(r.status == 0);
        const csv_table t = parse_csv(slurp(csv));
        ordered = true;
        for (const char* backend : {"vulkan", "gles"}) {
            CAPTURE(backend);
            const std::string col = std::string(backend) + "_ns";
            const cells* one = t.find("shadow_transmittance", "steps = 1");
            const cells* many = t.find("shadow_transmittance", "steps = 32");
            REQUIRE(one != nullptr);
            REQUIRE(many != nullptr);
            if (r.out.find("  " + std::string(backend) + ": unavailable") != std::string::npos) {
                CHECK(t.at(*one, col).empty());  // no device: an empty column, said so
                continue;
            }
            // lavapipe and llvmpipe have timestamp and timer queries; the method is stated.
            const bool software = r.out.find("llvmpipe") != std::string::npos;
            if (std::string(backend) == "vulkan" && software)
                CHECK(contains(r.out, "; timed by timestamp"));
            if (std::string(backend) == "gles" && software)
                CHECK(contains(r.out, "; timed by timer_query"));
            CHECK(number(t.at(*many, std::string(backend) + "_noise_ns")) >= 0);
            CHECK(number(t.at(*one, std::string(backend) + "_noise_ns")) >= 0);
            // 32 steps of a shadow ray per call cost more than 1 (about 11 against 2 ns on
            // lavapipe, 23 against 4 on llvmpipe, on an idle machine).
            if (!(number(t.at(*many, col)) > number(t.at(*one, col)))) ordered = false;
        }
    }
    CHECK(ordered);
}
