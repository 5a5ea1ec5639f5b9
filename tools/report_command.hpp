// report_command.hpp - `brume report`: error against run time (docs/report.md).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace brume::tools {

/// Adds `brume report` to `app`; the returned function runs it once parsed.
struct report_command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
report_command add_report(CLI::App& app);

}  // namespace brume::tools
