// web_command.hpp - `brume web SCENE.json -o DIR`: a static WebGL2 page of a scene (docs/web.md).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace brume::tools {

struct web_command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
/// Adds `brume web` to `app`; the returned function runs it once parsed.
web_command add_web(CLI::App& app);

}  // namespace brume::tools
