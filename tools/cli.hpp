// cli.hpp - what the commands in tools/ share: path options, parse-error messages.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace brume::tools {

/// Exit status of a usage or I/O error (every command).
inline constexpr int exit_usage = 2;

/// For path options: an empty path is an error, not "the default".
inline const CLI::Validator non_empty_path(
    [](std::string& s) { return s.empty() ? std::string("the path is empty") : std::string(); },
    "PATH");

inline std::string joined(const std::vector<std::string>& words) {
    std::string s;
    for (const std::string& w : words) s += (s.empty() ? "" : ", ") + w;
    return s;
}

/// "brume glsl" for the glsl subcommand of brume.
inline std::string full_name(const CLI::App* app) {
    std::string name = app->get_name();
    for (const CLI::App* p = app->get_parent(); p != nullptr; p = p->get_parent())
        name = p->get_name() + " " + name;
    return name;
}

inline std::string option_list(const CLI::App* app) {
    std::vector<std::string> names;
    for (const CLI::Option* o : app->get_options()) {
        std::string n = o->get_name(false, true);  // "-k,--kernel"
        for (char& c : n)
            if (c == ',') c = '/';
        names.push_back(n);
    }
    return joined(names);
}

/// Prints a parse error as "<program>: error: ..." naming the word that was not understood and
/// what is valid in its place, and returns the exit status (0 for --help and --version, which
/// CLI11 reports as "errors" too).
inline int report_parse_error(CLI::App& app, const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // The subcommand being parsed when the error came: the deepest one parsed.
    CLI::App* at = &app;
    for (std::vector<CLI::App*> subs = at->get_subcommands(); !subs.empty();
         subs = at->get_subcommands())
        at = subs.back();
    std::vector<std::string> subcommands;
    for (const CLI::App* s : at->get_subcommands([](CLI::App*) { return true; }))
        subcommands.push_back(s->get_name());

    const std::string prog = app.get_name(), where = full_name(at);
    std::string message;
    const std::vector<std::string> extra = at->remaining();
    if (!extra.empty()) {
        const std::string& word = extra.front();
        if (word.size() > 1 && word[0] == '-') {
            message = "unknown option '" + word + "' for '" + where +
                      "'; valid options: " + option_list(at);
            if (!subcommands.empty()) message += "; subcommands: " + joined(subcommands);
        } else if (!subcommands.empty())
            message = "unknown subcommand '" + word + "' for '" + where +
                      "'; valid subcommands: " + joined(subcommands);
        else
            message = "unexpected argument '" + word + "': '" + where +
                      "' takes no positional arguments; valid options: " + option_list(at);
    } else if (!subcommands.empty() && at->get_subcommands().empty() &&
               dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
        message = "'" + where + "' needs a subcommand: " + joined(subcommands);
    } else {
        message = e.what();
    }
    std::cerr << prog << ": error: " << message << "\n"
              << "Run '" << where << " --help' for more information.\n";
    return exit_usage;
}

}  // namespace brume::tools
