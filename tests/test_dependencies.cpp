// Every file the build took from the system comes from a package scripts/install-deps installs.
//
// A fresh Debian 12 has only what install-deps installs (each listed package and its Depends,
// never its Recommends) on top of debootstrap's minimal base (the packages of priority
// "required"). A machine that has built brume before may have more, so a build that passes here
// can still fail there (OpenVDB's CMake module asked for zlib1g-dev, which nothing installed).
// This test closes that class on the build tree it belongs to:
//   - the evidence: every absolute path of a regular file in CMakeCache.txt (the results of
//     find_package, find_path, find_library, find_program, pkg_check_modules), the package
//     config file behind each <Package>_DIR, every header in the compilers' dependency files
//     (*.o.d, system headers included) and every library on a link line (link.txt, with -lNAME
//     looked up as the linker does);
//   - the owner of each file, from dpkg's file lists (/var/lib/dpkg/info/*.list);
//   - the packages a fresh machine would have: the closure over Depends and Pre-Depends of
//     install-deps' list and the required base, each alternative group taken by its first
//     alternative that is installed here.
// A file whose owners are all outside that closure fails the test, naming the file, its
// package and where the build used it. Config packages that a find_package(... QUIET) did not
// find (<Package>_DIR-NOTFOUND) fail it too: on a fresh machine a feature would silently go.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = BRUME_SOURCE_DIR;
const fs::path binary_dir = BRUME_BINARY_DIR;
const fs::path dpkg_dir = "/var/lib/dpkg";

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string trim(std::string s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == sep) {
            out.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(cur);
    return out;
}

/// The package names of scripts/install-deps' `packages=( ... )` array, one per line, with
/// comments after '#'.
std::vector<std::string> install_deps_packages() {
    std::istringstream in(read_text(source_dir / "scripts" / "install-deps"));
    std::vector<std::string> out;
    bool inside = false;
    for (std::string line; std::getline(in, line);) {
        const std::string t = trim(line.substr(0, line.find('#')));
        if (!inside) {
            inside = t == "packages=(";
            continue;
        }
        if (t == ")") break;
        if (!t.empty()) out.push_back(t.substr(0, t.find_first_of(" \t")));
    }
    return out;
}

struct installed_package {
    std::vector<std::vector<std::string>> depends;  // groups of alternatives
    bool base = false;                              // Priority required or Essential
};

/// "libc6 (>= 2.34) | libc6.1, foo:any" -> {{libc6, libc6.1}, {foo}}
std::vector<std::vector<std::string>> parse_depends(const std::string& field) {
    std::vector<std::vector<std::string>> groups;
    if (trim(field).empty()) return groups;
    for (const std::string& group : split(field, ',')) {
        std::vector<std::string> alternatives;
        for (const std::string& alt : split(group, '|')) {
            std::string name = trim(alt);
            name = name.substr(0, name.find_first_of(" (:["));
            if (!name.empty()) alternatives.push_back(name);
        }
        if (!alternatives.empty()) groups.push_back(alternatives);
    }
    return groups;
}

struct dpkg_database {
    std::map<std::string, installed_package> installed;
    std::map<std::string, std::vector<std::string>> providers;  // virtual name -> packages
    std::map<std::string, std::vector<std::string>> owners;     // path -> packages
};

dpkg_database read_dpkg() {
    dpkg_database db;
    std::istringstream in(read_text(dpkg_dir / "status"));
    std::map<std::string, std::string> fields;
    std::string last_key;
    auto finish = [&] {
        if (fields.count("Package") && fields["Status"].find(" installed") != std::string::npos) {
            installed_package p;
            p.depends = parse_depends(fields["Depends"]);
            for (auto& g : parse_depends(fields["Pre-Depends"])) p.depends.push_back(g);
            p.base = trim(fields["Priority"]) == "required" || trim(fields["Essential"]) == "yes";
            const std::string name = trim(fields["Package"]);
            for (const auto& g : parse_depends(fields["Provides"]))
                for (const auto& v : g) db.providers[v].push_back(name);
            db.installed[name] = std::move(p);
        }
        fields.clear();
    };
    for (std::string line; std::getline(in, line);) {
        if (line.empty()) {
            finish();
        } else if (line[0] == ' ' || line[0] == '\t') {
            fields[last_key] += "\n" + line;
        } else if (const auto colon = line.find(':'); colon != std::string::npos) {
            last_key = line.substr(0, colon);
            fields[last_key] = line.substr(colon + 1);
        }
    }
    finish();
    for (const auto& e : fs::directory_iterator(dpkg_dir / "info")) {
        if (e.path().extension() != ".list") continue;
        std::string pkg = e.path().stem().string();
        pkg = pkg.substr(0, pkg.find(':'));
        std::istringstream list(read_text(e.path()));
        for (std::string path; std::getline(list, path);)
            if (!path.empty()) db.owners[path].push_back(pkg);
    }
    return db;
}

/// The packages a fresh machine has after install-deps installs `listed`.
std::set<std::string> fresh_closure(const dpkg_database& db,
                                    const std::vector<std::string>& listed) {
    std::set<std::string> have;
    std::vector<std::string> todo;
    auto add = [&](const std::string& p) {
        if (db.installed.count(p) && have.insert(p).second) todo.push_back(p);
    };
    for (const auto& [name, p] : db.installed)
        if (p.base) add(name);
    for (const auto& p : listed) add(p);
    while (!todo.empty()) {
        const std::string p = todo.back();
        todo.pop_back();
        for (const auto& group : db.installed.at(p).depends) {
            bool taken = false;
            for (const auto& alt : group) {
                if (db.installed.count(alt)) {
                    add(alt);
                    taken = true;
                } else if (auto it = db.providers.find(alt); it != db.providers.end()) {
                    for (const auto& provider : it->second) add(provider);
                    taken = true;
                }
                if (taken) break;
            }
        }
    }
    return have;
}

bool inside(const fs::path& p, const fs::path& dir) {
    const std::string a = p.lexically_normal().string(), b = dir.lexically_normal().string();
    return a.compare(0, b.size(), b) == 0;
}

/// path -> where the build used it (the first place seen).
using evidence = std::map<std::string, std::string>;

void note(evidence& ev, const std::string& path, const std::string& where) {
    if (path.empty() || path[0] != '/') return;
    const fs::path p(path);
    if (inside(p, source_dir) || inside(p, binary_dir)) return;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) return;
    ev.emplace(p.lexically_normal().string(), where);
}

void from_cache(evidence& ev, std::vector<std::string>& not_found) {
    std::istringstream in(read_text(binary_dir / "CMakeCache.txt"));
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#' || line[0] == '/') continue;
        const auto colon = line.find(':'), eq = line.find('=');
        if (colon == std::string::npos || eq == std::string::npos || eq < colon) continue;
        const std::string key = line.substr(0, colon), value = line.substr(eq + 1);
        const std::string where = "CMakeCache.txt " + key;
        // <Package>_DIR: where find_package(<Package> CONFIG) found its config file.
        const bool is_dir_key = key.size() > 4 && key.compare(key.size() - 4, 4, "_DIR") == 0 &&
                                key.find("INCLUDE_DIR") == std::string::npos;
        if (is_dir_key && value.size() > 9 &&
            value.compare(value.size() - 9, 9, "-NOTFOUND") == 0) {
            not_found.push_back(key);
            continue;
        }
        for (const std::string& item : split(value, ';')) note(ev, item, where);
        // <Package>_DIR: the package's config file is the evidence (the folder has many owners).
        std::error_code ec;
        if (is_dir_key && !value.empty() && value[0] == '/' && fs::is_directory(value, ec) &&
            !inside(value, binary_dir) && !inside(value, source_dir)) {
            const std::string pkg = key.substr(0, key.size() - 4);
            std::string lower = pkg;
            std::transform(lower.begin(), lower.end(), lower.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            for (const std::string& name : {pkg + "Config.cmake", lower + "-config.cmake"})
                note(ev, (fs::path(value) / name).string(), where);
        }
    }
}

void from_depfiles_and_link_lines(evidence& ev, std::size_t& depfiles, std::size_t& link_lines) {
    const std::vector<fs::path> library_dirs{"/usr/lib/x86_64-linux-gnu", "/usr/lib",
                                             "/lib/x86_64-linux-gnu", "/lib"};
    for (auto it = fs::recursive_directory_iterator(binary_dir);
         it != fs::recursive_directory_iterator(); ++it) {
        const fs::path& p = it->path();
        const std::string name = p.filename().string();
        if (it->is_directory() && it.depth() == 0 && name == "Testing")
            it.disable_recursion_pending();
        if (!it->is_regular_file()) continue;
        const bool depfile = name.size() > 4 && name.compare(name.size() - 4, 4, ".o.d") == 0;
        const bool link_txt = name == "link.txt";
        if (!depfile && !link_txt) continue;
        (depfile ? depfiles : link_lines) += 1;
        std::string text = read_text(p);
        std::replace(text.begin(), text.end(), '\\', ' ');
        std::istringstream words(text);
        const std::string where = fs::relative(p, binary_dir).string();
        for (std::string w; words >> w;) {
            if (depfile) {
                note(ev, w, where);
            } else if (w.rfind("-l", 0) == 0 && w.size() > 2) {
                for (const auto& d : library_dirs) {
                    const fs::path so = d / ("lib" + w.substr(2) + ".so"),
                                   a = d / ("lib" + w.substr(2) + ".a");
                    std::error_code ec;
                    if (fs::exists(so, ec)) {
                        note(ev, so.string(), where);
                        break;
                    }
                    if (fs::exists(a, ec)) {
                        note(ev, a.string(), where);
                        break;
                    }
                }
            } else if (w.find(".so") != std::string::npos ||
                       (w.size() > 2 && w.compare(w.size() - 2, 2, ".a") == 0)) {
                note(ev, w, where);
            }
        }
    }
}

/// The packages owning `path`: as written, in its /usr-merged or unmerged form, and after
/// resolving links (/usr/bin/c++ is an alternatives link to g++-12's binary).
std::vector<std::string> owners_of(const dpkg_database& db, const std::string& path) {
    std::vector<std::string> tries{path};
    auto swap_usr = [](const std::string& p) -> std::string {
        for (const char* d : {"/lib", "/bin", "/sbin"}) {
            const std::string dir = std::string(d) + "/";
            if (p.rfind("/usr" + dir, 0) == 0) return p.substr(4);
            if (p.rfind(dir, 0) == 0) return "/usr" + p;
        }
        return "";
    };
    tries.push_back(swap_usr(path));
    std::error_code ec;
    const std::string real = fs::canonical(path, ec).string();
    if (!ec) {
        tries.push_back(real);
        tries.push_back(swap_usr(real));
    }
    for (const auto& t : tries)
        if (auto it = db.owners.find(t); !t.empty() && it != db.owners.end()) return it->second;
    return {};
}

struct finding {
    std::string path, where;
    std::vector<std::string> owners;  // empty: no package owns it
};

std::vector<finding> unlisted(const dpkg_database& db, const evidence& ev,
                              const std::set<std::string>& fresh) {
    std::vector<finding> out;
    for (const auto& [path, where] : ev) {
        const auto owners = owners_of(db, path);
        const bool ok = std::any_of(owners.begin(), owners.end(),
                                    [&](const std::string& o) { return fresh.count(o) > 0; });
        if (!ok) out.push_back({path, where, owners});
    }
    return out;
}

std::string describe(const std::vector<finding>& fs_) {
    std::string s;
    for (const auto& f : fs_) {
        s += "  " + f.path + " (used by " + f.where + ") comes from ";
        if (f.owners.empty()) {
            s += "no Debian package";
        } else {
            for (std::size_t i = 0; i < f.owners.size(); ++i) s += (i ? ", " : "") + f.owners[i];
        }
        s += ", which scripts/install-deps does not install\n";
    }
    return s;
}

struct build_evidence {
    evidence ev;
    std::vector<std::string> not_found;
    std::size_t depfiles = 0, link_lines = 0;
};

const build_evidence& the_build() {
    static const build_evidence b = [] {
        build_evidence e;
        from_cache(e.ev, e.not_found);
        from_depfiles_and_link_lines(e.ev, e.depfiles, e.link_lines);
        return e;
    }();
    return b;
}

const dpkg_database& the_dpkg() {
    static const dpkg_database db = read_dpkg();
    return db;
}

}  // namespace

TEST_CASE("every file the build took from the system comes from a package install-deps installs") {
    REQUIRE_MESSAGE(fs::exists(dpkg_dir / "status"),
                    "this test reads dpkg's database: brume is built on Debian 12");
    const auto listed = install_deps_packages();
    REQUIRE(listed.size() > 10);
    const dpkg_database& db = the_dpkg();
    for (const auto& p : listed)
        CHECK_MESSAGE(db.installed.count(p),
                      "install-deps lists '" << p << "', which is not installed");
    const build_evidence& b = the_build();
    // The build tree must be complete: dependency files from every compiled source, link lines.
    CHECK(b.depfiles > 50);
    CHECK(b.link_lines > 10);
    CHECK(b.ev.size() > 300);
    const auto bad = unlisted(db, b.ev, fresh_closure(db, listed));
    MESSAGE(b.ev.size() << " system files used by the build, from " << b.depfiles
                        << " dependency files and " << b.link_lines << " link lines");
    CHECK_MESSAGE(bad.empty(), "files a fresh Debian 12 would lack after scripts/install-deps:\n"
                                   << describe(bad));
    std::string missing;
    for (const auto& k : b.not_found) missing += " " + k;
    CHECK_MESSAGE(b.not_found.empty(), "find_package found no config package for:" << missing);
}

TEST_CASE("the dependency check catches a package left out of install-deps") {
    // Each listed package that owns a file the build used, and that no other listed package
    // pulls in, is missed when it is taken out of the list. zlib1g-dev (asked for by OpenVDB's
    // CMake module, a dependency of none of the others) is one of them: the case that stopped
    // a fresh machine.
    const auto listed = install_deps_packages();
    const dpkg_database& db = the_dpkg();
    const build_evidence& b = the_build();
    std::set<std::string> used_owners;
    for (const auto& [path, where] : b.ev)
        for (const auto& o : owners_of(db, path)) used_owners.insert(o);
    int tried = 0;
    bool zlib_tried = false;
    for (const auto& p : listed) {
        if (!used_owners.count(p)) continue;
        std::vector<std::string> without;
        for (const auto& q : listed)
            if (q != p) without.push_back(q);
        const auto fresh = fresh_closure(db, without);
        if (fresh.count(p)) continue;  // another listed package depends on it
        ++tried;
        zlib_tried = zlib_tried || p == "zlib1g-dev";
        const auto bad = unlisted(db, b.ev, fresh);
        const bool names_it = std::any_of(bad.begin(), bad.end(), [&](const finding& f) {
            return std::find(f.owners.begin(), f.owners.end(), p) != f.owners.end();
        });
        CHECK_MESSAGE(names_it, "without " << p << " the check found nothing missing");
    }
    CHECK(tried >= 5);
    CHECK(zlib_tried);
}

TEST_CASE("the shipped brume command compiles nothing from examples/") {
    // examples/ is sample code, not part of what `brume` is built from: every header its
    // objects were compiled with (the compilers' dependency files) lies outside it.
    const fs::path objects = binary_dir / "tools" / "CMakeFiles" / "brume_cli.dir";
    REQUIRE_MESSAGE(fs::is_directory(objects), objects.string() << ": build brume_cli first");
    const std::string examples =
        (fs::path(BRUME_SOURCE_DIR) / "examples").lexically_normal().string() + "/";
    std::size_t depfiles = 0;
    for (const auto& e : fs::recursive_directory_iterator(objects)) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.size() < 4 ||
            name.compare(name.size() - 4, 4, ".o.d") != 0)
            continue;
        ++depfiles;
        std::string text = read_text(e.path());
        std::replace(text.begin(), text.end(), '\\', ' ');
        std::istringstream words(text);
        for (std::string w; words >> w;) {
            CAPTURE(e.path().string());
            CHECK_MESSAGE(fs::path(w).lexically_normal().string().rfind(examples, 0) != 0, w);
        }
    }
    CHECK(depfiles > 0);
}
