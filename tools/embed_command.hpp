// embed_command.hpp - `brume embed` (embed_command.cpp).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace brume::tools {

struct embed_command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
embed_command add_embed(CLI::App& app);

}  // namespace brume::tools
