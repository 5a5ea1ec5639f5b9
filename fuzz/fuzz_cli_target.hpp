// fuzz_cli_target.hpp - the command-line parsing the tools share (tools/cli.hpp: its validators and parse-error
// messages, over CLI11) on any argument list: the input split at NULs into arguments, parsed by
// an app with the option kinds of `brume render` and `brume report` (integers and numbers in a
// range, paths, flags, lists, the grid path flag, subcommands). Every input must parse or be
// refused with a CLI11 error that report_parse_error turns into a message; no crash, no other
// exception. (The real commands need the GPU runtime and the renderer; their options are
// built from these same helpers.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cli.hpp"  // tools/

namespace brume_fuzz {

inline void cli_input(const std::uint8_t* data, std::size_t size) {
    namespace tools = brume::tools;
    std::vector<std::string> words{"brume"};
    std::string cur;
    for (std::size_t k = 0; k < size && words.size() < 64; ++k) {
        if (data[k] == 0) {
            words.push_back(cur);
            cur.clear();
        } else {
            cur += char(data[k]);
        }
    }
    if (!cur.empty()) words.push_back(cur);

    CLI::App app{"fuzz", "brume"};
    app.require_subcommand(1);
    std::string scene, out, backend, budget;
    int width = 0, repeats = 3;
    unsigned threads = 0;
    double tolerance = 1e-3;
    bool any = false, progress = false;
    std::vector<std::string> integrators;
    CLI::App* render = app.add_subcommand("render", "render");
    render->add_option("scene", scene)->required()->check(tools::non_empty_path);
    render->add_option("-o,--output", out)->required()->check(tools::non_empty_path);
    render->add_option("-b,--backend", backend)->check(CLI::IsMember({"native", "vulkan", "gles"}));
    render->add_option("--width", width)->check(tools::integer_in(1, 8192));
    render->add_option("--threads", threads)->check(tools::integer_in(0, 1024));
    render->add_flag("--progress", progress);
    tools::add_any_grid_path_flag(render, any);
    CLI::App* report = app.add_subcommand("report", "report");
    report->add_option("scenes", scene)->check(tools::non_empty_path);
    report->add_option("--tolerance", tolerance)->check(tools::number_in(1e-7, 0.5));
    report->add_option("--repeats", repeats)->check(tools::integer_in(1, 100));
    report->add_option("--budget-ms", budget);
    report->add_option("--integrators", integrators)
        ->delimiter(',')
        ->check(CLI::IsMember({"recipe", "recipe_marched_shadow", "brume"}));
    tools::add_any_grid_path_flag(report, any);

    std::vector<const char*> argv;
    for (const std::string& w : words) argv.push_back(w.c_str());
    try {
        app.parse(int(argv.size()), const_cast<char**>(argv.data()));
    } catch (const CLI::ParseError& e) {
        (void)tools::report_parse_error(app, e);
    }
}

}  // namespace brume_fuzz
