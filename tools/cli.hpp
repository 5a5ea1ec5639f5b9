// cli.hpp - what the commands in tools/ share: path options, parse-error messages.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

namespace brume::tools {

/// Exit status of a usage or I/O error (every command).
inline constexpr int exit_usage = 2;

/// The flag of every command that reads scene files: grid files outside the scene's folder
/// are refused unless it is given (scene_io::load_options, docs/security.md).
inline CLI::Option* add_any_grid_path_flag(CLI::App* c, bool& allow) {
    return c->add_flag("--allow-any-grid-path", allow,
                       "read grid files outside the scene file's folder too (by default a grid "
                       "file must lie in that folder or below it)");
}

/// `text` for a message: at most 40 characters of it, control characters escaped.
inline std::string quoted_input(const std::string& text) {
    std::string out = "'";
    std::size_t n = 0;
    for (char c : text) {
        if (n++ == 40) {
            out += "...' (" + std::to_string(text.size()) + " bytes)";
            return out;
        }
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", unsigned(static_cast<unsigned char>(c)));
            out += b;
        } else {
            out += c;
        }
    }
    return out + "'";
}

/// A number as the messages print it: the shortest text that reads back to it.
inline std::string number_text(double v) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}

/// An option's value: an integer in [lo, hi], written in decimal digits and nothing else
/// ("1e3" and "12px" are not integers; CLI11's own Range said "not in range" for them).
inline CLI::Validator integer_in(long long lo, long long hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return CLI::Validator(
        [lo, hi, range](std::string& s) {
            long long v = 0;
            const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
            if (s.empty() || r.ec == std::errc::invalid_argument || r.ptr != s.data() + s.size())
                return quoted_input(s) + " is not an integer; expected an integer in " + range;
            if (r.ec == std::errc::result_out_of_range || v < lo || v > hi)
                return quoted_input(s) + " is outside " + range;
            return std::string();
        },
        "INT in " + range);
}

/// An option's value: a finite number in [lo, hi], or in (lo, hi] when lo_open (NaN and
/// infinities are refused: a comparison with NaN is always false, so a plain range check let
/// "nan" through).
inline CLI::Validator number_in(double lo, double hi, bool lo_open = false) {
    const std::string range =
        (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + "]";
    return CLI::Validator(
        [lo, hi, lo_open, range](std::string& s) {
            double v = 0;
            const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
            if (s.empty() || r.ec == std::errc::invalid_argument || r.ptr != s.data() + s.size() ||
                !std::isfinite(v))
                return quoted_input(s) + " is not a finite number; expected a number in " + range;
            if (r.ec == std::errc::result_out_of_range || v > hi ||
                (lo_open ? !(v > lo) : !(v >= lo)))
                return quoted_input(s) + " is outside " + range;
            return std::string();
        },
        "NUMBER in " + range);
}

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
            message = "unknown option " + quoted_input(word) + " for '" + where +
                      "'; valid options: " + option_list(at);
            if (!subcommands.empty()) message += "; subcommands: " + joined(subcommands);
        } else if (!subcommands.empty())
            message = "unknown subcommand " + quoted_input(word) + " for '" + where +
                      "'; valid subcommands: " + joined(subcommands);
        else
            message = "unexpected argument " + quoted_input(word) + ": '" + where +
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
