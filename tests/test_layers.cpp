// Modules point one way: include/ <- codegen/ <- (conformance/, render/) <- tools/, with io/
// and runtime/ depending on nothing of ours. The layers and what each may use are read from
// cmake/BrumeLayers.cmake (which also checks the targets' link libraries at configure time);
// this test checks the same rule on every #include of every module's sources and on every
// target_link_libraries() of the modules' CMakeLists.txt, and that no relative include leaves
// its module (or tests/, examples/) folder.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = BRUME_SOURCE_DIR;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string x; in >> x;) w.push_back(x);
    return w;
}

/// The layer table of cmake/BrumeLayers.cmake.
struct Layers {
    std::vector<std::string> order;                          // BRUME_LAYERS
    std::map<std::string, std::set<std::string>> uses;       // layer -> layers it may use
    std::map<std::string, std::string> target_layer;         // CMake target -> layer
    std::map<std::string, std::string> header_folder_layer;  // brume/<folder>/ -> layer

    bool may_use(const std::string& user, const std::string& used) const {
        return user == used || uses.at(user).count(used) != 0;
    }
};

Layers parse_layers(const std::string& cmake_text) {
    Layers l;
    const std::regex set_re(R"(set\((BRUME_(LAYERS|LAYER_(\w+)|USES_(\w+)))\b([^)]*)\))");
    for (auto it = std::sregex_iterator(cmake_text.begin(), cmake_text.end(), set_re);
         it != std::sregex_iterator(); ++it) {
        const std::smatch& m = *it;
        std::vector<std::string> values = words(m[5]);
        values.erase(std::remove(values.begin(), values.end(), "\"\""), values.end());
        if (m[2] == "LAYERS")
            l.order = values;
        else if (m[3].matched)
            for (const std::string& t : values) l.target_layer[t] = m[3];
        else
            l.uses[m[4]] = std::set<std::string>(values.begin(), values.end());
    }
    return l;
}

/// The layer an include names ("" for a header that is not ours), e.g. brume/gpu/vulkan.hpp is
/// runtime's; brume/<topic>.hpp and brume/detail/ are the kernels' (include/).
std::string layer_of_header(const Layers& l, const std::string& header) {
    if (header.rfind("brume/", 0) != 0) return "";
    const std::string rest = header.substr(6);
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return "include";
    const auto it = l.header_folder_layer.find(rest.substr(0, slash));
    return it == l.header_folder_layer.end() ? "unknown folder brume/" + rest.substr(0, slash)
                                             : it->second;
}

/// What is wrong with the includes of one file of `layer` whose folder is `root`.
std::vector<std::string> include_violations(const Layers& l, const std::string& layer,
                                            const fs::path& root, const fs::path& file,
                                            const std::string& text) {
    std::vector<std::string> bad;
    const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
    std::istringstream in(text);
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        std::smatch m;
        if (line.find("include") == std::string::npos) continue;  // std::regex is slow
        if (!std::regex_search(line, m, include_re)) continue;
        const std::string header = m[2];
        const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
        if (m[1] == "\"" && header.find("..") != std::string::npos) {
            const fs::path target = (file.parent_path() / header).lexically_normal();
            const fs::path rel = target.lexically_relative(root);
            if (rel.empty() || *rel.begin() == "..")
                bad.push_back(where + "relative include \"" + header + "\" leaves " +
                              root.filename().string() + "/");
            continue;
        }
        const std::string used = layer_of_header(l, header);
        if (used.empty()) continue;  // not ours, or "x.hpp" next to the file
        if (l.uses.count(used) == 0)
            bad.push_back(where + header + ": " + used);
        else if (!l.may_use(layer, used))
            bad.push_back(where + layer + "/ includes " + header + " of " + used + "/");
    }
    return bad;
}

/// What is wrong with the target_link_libraries() calls of one CMakeLists.txt.
std::vector<std::string> link_violations(const Layers& l, const std::string& file,
                                         const std::string& text) {
    std::vector<std::string> bad;
    const std::regex call_re(R"(target_link_libraries\s*\(([^)]*)\))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), call_re);
         it != std::sregex_iterator(); ++it) {
        std::vector<std::string> w = words((*it)[1]);
        if (w.empty()) continue;
        const auto user = l.target_layer.find(w[0]);
        if (user == l.target_layer.end()) continue;  // a test or helper target: no rule
        for (std::size_t k = 1; k < w.size(); ++k) {
            std::string name = w[k];
            static const std::regex alias_re(R"(^brume::(\w+)$)");
            std::smatch a;
            if (std::regex_match(name, a, alias_re))
                name = a[1] == "brume" ? "brume" : "brume_" + a[1].str();
            const auto used = l.target_layer.find(name);
            if (used == l.target_layer.end()) continue;
            if (!l.may_use(user->second, used->second))
                bad.push_back(file + ": " + w[0] + " (" + user->second + "/) links " + w[k] + " (" +
                              used->second + "/)");
        }
    }
    return bad;
}

const Layers& layers() {
    static const Layers l = [] {
        Layers r = parse_layers(slurp(source_dir / "cmake" / "BrumeLayers.cmake"));
        r.header_folder_layer["detail"] = "include";
        for (const std::string& layer : r.order) {
            const fs::path headers = source_dir / layer / "include" / "brume";
            if (layer == "include" || !fs::is_directory(headers)) continue;
            for (const auto& e : fs::directory_iterator(headers))
                if (e.is_directory()) r.header_folder_layer[e.path().filename().string()] = layer;
        }
        return r;
    }();
    return l;
}

bool is_source(const fs::path& p) {
    const std::string e = p.extension().string();
    return e == ".hpp" || e == ".cpp" || e == ".h";
}

}  // namespace

TEST_CASE("the layer table is read from cmake/BrumeLayers.cmake") {
    const Layers& l = layers();
    CHECK(l.order == std::vector<std::string>{"include", "io", "runtime", "codegen", "conformance",
                                              "render", "scene", "tools"});
    CHECK(l.uses.at("runtime").empty());
    CHECK(l.uses.at("io").empty());
    CHECK(l.uses.at("codegen") == std::set<std::string>{"include"});
    CHECK(l.target_layer.at("brume_cli") == "tools");
    CHECK(l.header_folder_layer.at("gpu") == "runtime");
    CHECK(l.header_folder_layer.at("codegen") == "codegen");
    CHECK(l.header_folder_layer.at("io") == "io");
    CHECK(l.header_folder_layer.at("scene_io") == "scene");
    CHECK(l.uses.at("scene") == std::set<std::string>{"include", "io"});
}

TEST_CASE("the layer checks catch includes and links that point the wrong way") {
    const Layers& l = layers();
    const fs::path root = source_dir / "codegen";
    const fs::path file = root / "src" / "x.cpp";
    CHECK(include_violations(l, "codegen", root, file,
                             "#include <brume/phase.hpp>\n#include \"brume/codegen/ir.hpp\"\n"
                             "#include <vector>\n#include \"../include/brume/codegen/ir.hpp\"\n")
              .empty());
    CHECK(include_violations(l, "codegen", root, file, "#include <brume/render/image.hpp>\n")
              .size() == 1);
    CHECK(include_violations(l, "codegen", root, file, "#include \"brume/conformance/check.hpp\"\n")
              .size() == 1);
    CHECK(include_violations(l, "codegen", root, file,
                             "#include \"../../render/include/brume/render/traced.hpp\"\n")
              .size() == 1);
    CHECK(include_violations(l, "runtime", source_dir / "runtime", source_dir / "runtime/src/a.cpp",
                             "#include <brume/math.hpp>\n")
              .size() == 1);
    CHECK(include_violations(l, "tools", source_dir / "tools", source_dir / "tools/a.cpp",
                             "#include <brume/render/image.hpp>\n#include <brume/gpu/gles.hpp>\n")
              .empty());
    CHECK(link_violations(l, "x", "target_link_libraries(brume_codegen PUBLIC brume::brume)")
              .empty());
    CHECK(link_violations(l, "x", "target_link_libraries(brume_codegen PRIVATE brume_render)")
              .size() == 1);
    CHECK(
        link_violations(l, "x", "target_link_libraries(brume_runtime PRIVATE brume::io)").size() ==
        1);
    CHECK(link_violations(l, "x", "target_link_libraries(brume_render PRIVATE brume_cli)").size() ==
          1);
    CHECK(link_violations(l, "x", "target_link_libraries(brume_render PRIVATE brume::scene)")
              .size() == 1);
    CHECK(include_violations(l, "codegen", root, file, "#include <brume/scene_io/load.hpp>\n")
              .size() == 1);
    CHECK(include_violations(l, "scene", source_dir / "scene", source_dir / "scene/src/a.cpp",
                             "#include <brume/scene.hpp>\n#include <brume/io/file.hpp>\n")
              .empty());
}

TEST_CASE("every module includes only the modules below it") {
    const Layers& l = layers();
    int files = 0;
    for (const std::string& layer : l.order) {
        const fs::path root = source_dir / layer;
        REQUIRE_MESSAGE(fs::is_directory(root), root);
        for (const auto& e : fs::recursive_directory_iterator(root)) {
            if (!e.is_regular_file() || !is_source(e.path())) continue;
            ++files;
            for (const std::string& v :
                 include_violations(l, layer, root, e.path(), slurp(e.path())))
                FAIL_CHECK(v);
        }
    }
    CHECK(files > 50);
}

TEST_CASE("no relative include leaves tests/, examples/ or benchmarks/") {
    const Layers& l = layers();
    for (const char* dir : {"tests", "examples", "benchmarks"}) {
        const fs::path root = source_dir / dir;
        if (!fs::is_directory(root)) continue;
        for (const auto& e : fs::recursive_directory_iterator(root)) {
            if (!e.is_regular_file() || !is_source(e.path())) continue;
            // Tests and examples may include every module; only relative includes are checked.
            for (const std::string& v :
                 include_violations(l, "tools", root, e.path(), slurp(e.path())))
                FAIL_CHECK(v);
        }
    }
}

TEST_CASE("every module's CMake targets link only the modules below it") {
    const Layers& l = layers();
    int calls = 0;
    for (const std::string& layer : l.order) {
        const fs::path cml = source_dir / (layer == "include" ? "" : layer) / "CMakeLists.txt";
        if (!fs::exists(cml)) continue;
        const std::string text = slurp(cml);
        for (std::size_t at = 0; (at = text.find("target_link_libraries", at)) != std::string::npos;
             ++at)
            ++calls;
        for (const std::string& v : link_violations(l, cml.string(), text)) FAIL_CHECK(v);
    }
    CHECK(calls > 5);
}
