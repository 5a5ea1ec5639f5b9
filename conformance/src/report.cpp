// report.cpp - the printed table and the CSV (check.hpp).
#include "brume/conformance/check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/library.hpp"
#include "brume/conformance/tolerances.hpp"
#include "check_detail.hpp"

namespace brume::conformance {

using namespace check_detail;

// ---- Report --------------------------------------------------------------------------------

void print_report(const check_result& r, std::ostream& out,
                  const std::vector<std::string>& before_summary) {
    if (r.usage_error) {
        out << "brume check: " << r.usage_message << "\n";
        return;
    }
    const std::vector<std::string> head = {"kernel",  "backend", "device",   "max abs", "max rel",
                                           "max ulp", "tol ulp", "tol used", "result"};
    std::vector<std::vector<std::string>> cells;
    for (const check_row& row : r.rows) {
        const bool stats = row.status == row_status::pass || row.status == row_status::fail;
        const judgement& j = row.stats;
        cells.push_back(
            {row.kernel, row.backend, row.device, stats ? short_num(j.max_abs) : "-",
             stats ? short_num(j.max_rel) : "-", stats ? short_num(j.max_ulp) : "-",
             stats ? short_num(j.tol_ulp_at_worst) : "-",
             stats ? (j.worst_ratio < 99.99 ? fmt("%.0f%%", j.worst_ratio * 100) : ">9999%") : "-",
             to_string(row.status)});
    }
    std::vector<std::size_t> w(head.size());
    for (std::size_t c = 0; c < head.size(); ++c) {
        w[c] = head[c].size();
        for (const auto& line : cells) w[c] = std::max(w[c], line[c].size());
    }
    auto print_line = [&](const std::vector<std::string>& line) {
        std::string s;
        for (std::size_t c = 0; c < line.size(); ++c) {
            const bool right = c >= 3 && c + 1 < line.size();
            const std::string pad(w[c] - line[c].size(), ' ');
            s += (c ? " | " : "") +
                 (right ? pad + line[c] : line[c] + (c + 1 < line.size() ? pad : ""));
        }
        out << s << "\n";
    };
    print_line(head);
    std::string rule;
    for (std::size_t c = 0; c < head.size(); ++c) rule += (c ? "-|-" : "") + std::string(w[c], '-');
    out << rule << "\n";
    for (const auto& line : cells) print_line(line);

    bool any_note = false;
    std::vector<std::string> not_checked;  // one note per kernel, not per backend
    for (const check_row& row : r.rows) {
        if (row.note.empty()) continue;
        if (row.status == row_status::not_checked) {
            if (std::find(not_checked.begin(), not_checked.end(), row.kernel) != not_checked.end())
                continue;
            not_checked.push_back(row.kernel);
            if (!any_note) out << "\nNotes:\n";
            any_note = true;
            out << "  " << row.kernel << ": NOT CHECKED: " << row.note << "\n";
            continue;
        }
        if (row.status == row_status::skipped)
            continue;  // the device section gives the reason once
        if (!any_note) out << "\nNotes:\n";
        any_note = true;
        out << "  " << row.kernel << " / " << row.backend << ": " << row.note << "\n";
    }
    for (const auto& [kernel, note] : r.kernel_notes) {
        if (!any_note) out << "\nNotes:\n";
        any_note = true;
        std::istringstream lines(note);
        std::string line;
        bool first = true;
        while (std::getline(lines, line)) {
            out << (first ? "  " + kernel + ": " : "  ") << line << "\n";
            first = false;
        }
    }
    out << "\nDevices:\n";
    for (const auto& [backend, device] : r.devices)
        out << "  " << backend << ": " << device << "\n";
    out << "  reference: native double (" << native_device() << ")\n";
    out << "\n";
    if (r.skipped() > 0) out << r.skipped() << " skipped (backend unavailable, see Devices)\n";
    for (const std::string& line : before_summary) out << line << "\n";
    out << r.passed() << " passed, " << r.failed() << " failed\n";
}

std::string to_csv(const check_result& r) {
    auto q = [](const std::string& s) {
        if (s.find_first_of(",\"\n") == std::string::npos) return s;
        std::string t = "\"";
        for (char c : s) t += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
        return t + "\"";
    };
    std::string s =
        "kernel,backend,device,status,outputs,judged,failures,max_abs,max_rel,max_ulp,"
        "tolerance_ulp_at_worst,tolerance_used,tolerance,note\n";
    for (const check_row& row : r.rows) {
        const judgement& j = row.stats;
        const bool stats = row.status == row_status::pass || row.status == row_status::fail;
        s += q(row.kernel) + "," + q(row.backend) + "," + q(row.device) + "," +
             q(to_string(row.status)) + ",";
        s += std::to_string(j.samples) + "," + std::to_string(j.judged) + "," +
             std::to_string(j.failures) + ",";
        s += (stats ? num(j.max_abs) : "") + "," + (stats ? num(j.max_rel) : "") + "," +
             (stats ? num(j.max_ulp) : "") + "," + (stats ? num(j.tol_ulp_at_worst) : "") + "," +
             (stats ? num(j.worst_ratio) : "") + ",";
        s += q(row.tolerance) + "," + q(row.note) + "\n";
    }
    return s;
}

}  // namespace brume::conformance
