// library.cpp - brume's public kernels as shader functions (see library.hpp).
//
// Nothing here is per kernel: the list is brume::all_kernels (include/brume/kernels.hpp), each
// kernel's parameters, outputs and boundary flag come from its description (brume/kernel.hpp),
// its doc text from its own `///` comment in the header, the one that ends in the marker line
// `/// GLSL: brume_<name>` (headers embedded at build time by cmake/embed_files.cmake), its
// external functions from tracing it.
#include "brume/codegen/library.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <deque>
#include <set>
#include <utility>

#include <brume/brume.hpp>

#include "brume/codegen/describe_trace.hpp"
#include "brume/codegen/symbolic.hpp"

namespace brume::codegen {

namespace {

// ---- Doc text: the kernels' own comments ---------------------------------------------------

struct embedded_header {
    const char* file;
    const char* text;
};

const embedded_header embedded_headers[] = {
#include "brume_kernel_headers.inc"
};

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t at = 0;
    while (at <= text.size()) {
        const std::size_t end = text.find('\n', at);
        if (end == std::string::npos) {
            lines.push_back(text.substr(at));
            break;
        }
        lines.push_back(text.substr(at, end - at));
        at = end + 1;
    }
    return lines;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

struct kernel_doc {
    std::string header;
    std::vector<std::string> lines;
};

/// The `///` comment that ends in the marker line `/// GLSL: <marker>` (at the start of a line
/// of a header in include/brume), without the marker: the doc text of a kernel (marker
/// brume_<name>) or of a described struct (struct brume_<name>). False when no header has the
/// marker; Error when two have it.
bool find_comment(const std::string& marker, kernel_doc& out) {
    const std::string line = "/// GLSL: " + marker;
    bool found = false;
    for (const embedded_header& h : embedded_headers) {
        const std::vector<std::string> lines = split_lines(h.text);
        for (std::size_t i = 0; i < lines.size(); ++i) {
            if (lines[i] != line) continue;
            if (found) throw Error("two doc comments are marked '" + line + "' in include/brume");
            found = true;
            std::size_t k = i;
            while (k > 0 && starts_with(lines[k - 1], "///")) --k;
            out = kernel_doc{h.file, {}};
            for (; k < i; ++k) {
                std::string t = lines[k].substr(3);
                if (!t.empty() && t[0] == ' ') t.erase(0, 1);
                out.lines.push_back(std::move(t));
            }
        }
    }
    return found;
}

/// A kernel's comment: the one marked `/// GLSL: brume_<name>`.
kernel_doc find_doc(const std::string& name) {
    kernel_doc d;
    if (!find_comment("brume_" + name, d) || d.lines.empty())
        throw Error("kernel '" + name +
                    "' has no /// doc comment ending in the line '/// GLSL: brume_" + name +
                    "' in include/brume/*.hpp");
    return d;
}

using described::registered_kernel;
using registered = registered_kernel;

/// brume::all_kernels, then the kernels registered by register_kernel (a user's), with the
/// doc text those were registered with, and the registered external definitions. Complete
/// before its first use: the first reader seals it (sealed_registry), and a registration after
/// that is an error, so what a reader saw is what every later reader sees. Deques: an entry
/// never moves, so a pointer to one (find_kernel, registered_extern_definition) stays valid.
struct kernel_registry {
    std::deque<registered> kernels;
    std::size_t builtin = 0;
    std::deque<std::vector<std::string>> user_docs;
    std::deque<extern_definition_entry> definitions;
    bool sealed = false;
};

kernel_registry& registry_storage() {
    static kernel_registry r = [] {
        kernel_registry k;
        all_kernels::for_each(
            [&]<class K>() { k.kernels.push_back(described::registration<K>()); });
        k.builtin = k.kernels.size();
        return k;
    }();
    return r;
}

/// The registry for reading: sealed from now on.
const kernel_registry& sealed_registry() {
    kernel_registry& r = registry_storage();
    r.sealed = true;
    return r;
}

/// Throws when the registry was read already: `what` is the registration refused.
void check_open(const std::string& what) {
    if (registry_storage().sealed)
        throw Error(what +
                    ": the kernel registry is complete once it is used (kernels listed, traced "
                    "or generated); register every kernel and external definition before that "
                    "(brume_add_shaders' generator registers all of them before it generates)");
}

const std::deque<registered>& registry() { return sealed_registry().kernels; }

TracedKernel trace_registered(Module& m, const registered& k, int calls = 1) {
    const std::string& name = k.name;
    Entry e(m, name);
    k.trace(m, e, calls);
    Function& entry = e.finish();
    TracedKernel t;
    t.entry = &entry;
    for (auto it = m.order.rbegin(); it != m.order.rend(); ++it)
        if (m.functions[*it]->name == name && !m.functions[*it]->defines_extern) {
            t.function = m.functions[*it].get();
            break;
        }
    if (t.function == nullptr)
        throw Error("kernel '" + name + "' is described as a function boundary but did not trace " +
                    "brume_" + name + ": its body must call call_function<F, describe::" + name +
                    ">");
    // The traced function has the described parameters (structs whole) and outputs.
    const Function& f = *t.function;
    const std::vector<std::string> names = k.signature();
    if (f.params.size() + f.outputs.size() != names.size() + 1)
        throw Error("kernel '" + name + "': brume_" + name + " has " +
                    std::to_string(f.params.size()) + " parameters and " +
                    std::to_string(f.outputs.size()) + " outputs, the description names " +
                    std::to_string(names.size()) + " parameters and out parameters");
    const std::vector<Port> described = k.ports(m);
    for (std::size_t p = 0; p < f.params.size(); ++p) {
        const bool same = p < described.size() && f.params[p].name == described[p].name &&
                          f.params[p].shape == described[p].shape &&
                          f.params[p].structure == described[p].structure;
        if (!same)
            throw Error("kernel '" + name + "': parameter " + std::to_string(p) + " of brume_" +
                        name + " is " + glsl_type(m, f.params[p]) + " " + f.params[p].name +
                        (p < described.size()
                             ? ", the description says " + glsl_type(m, described[p]) + " " +
                                   described[p].name
                             : ", the description has no such parameter"));
    }
    return t;
}

}  // namespace

StructDoc struct_doc(const std::string& name) {
    kernel_doc d;
    if (!find_comment("struct brume_" + name, d) || d.lines.empty())
        throw Error("struct '" + name +
                    "' has no /// doc comment ending in the line '/// GLSL: struct brume_" + name +
                    "' in include/brume/*.hpp");
    return {d.header, d.lines};
}

const std::vector<KernelInfo>& kernels() {
    // Made once, from the sealed (complete) registry: it never grows afterwards.
    static const std::vector<KernelInfo> infos = [] {
        const kernel_registry& reg = sealed_registry();
        std::vector<KernelInfo> v;
        for (std::size_t at = 0; at < reg.kernels.size(); ++at) {
            const registered& k = reg.kernels[at];
            kernel_doc doc;
            if (at < reg.builtin)
                doc = find_doc(k.name);
            else
                doc = kernel_doc{"", reg.user_docs[at - reg.builtin]};
            KernelInfo info;
            info.name = k.name;
            info.header = doc.header;
            info.doc = std::move(doc.lines);
            info.boundary = k.boundary;
            // The external functions it calls, in the order of its first calls.
            Module m;
            TracedKernel t = trace_registered(m, k);
            for (const ExternDecl& x : m.externs) info.externs.push_back(x.name);
            for (const Port& p : t.function->params) info.params.push_back(p.name);
            for (std::size_t o = 1; o < t.function->outputs.size(); ++o)
                info.outputs.push_back(t.function->outputs[o].name);
            v.push_back(std::move(info));
        }
        return v;
    }();
    return infos;
}

const std::vector<ExternInfo>& extern_functions() {
    static const std::vector<ExternInfo> e = [] {
        std::vector<ExternInfo> v;
        ext::all::for_each([&]<class Tag>() { v.push_back({Tag::name, split_lines(Tag::doc)}); });
        return v;
    }();
    return e;
}

const KernelInfo* find_kernel(const std::string& name) {
    for (const KernelInfo& k : kernels())
        if (k.name == name) return &k;
    return nullptr;
}

std::string kernel_list() {
    std::string s;
    for (const registered& k : registry()) s += (s.empty() ? "" : ", ") + k.name;
    return s;
}

TracedKernel trace_kernel(Module& m, const std::string& name, int calls) {
    for (const registered& k : registry())
        if (k.name == name) return trace_registered(m, k, calls);
    throw Error("unknown kernel '" + name + "'; valid kernels: " + kernel_list());
}

std::vector<std::uint32_t> call_library_kernel(const std::string& name,
                                               const std::vector<std::uint32_t>& args) {
    for (const registered& k : registry())
        if (k.name == name) {
            if (k.wrapped == nullptr)
                throw Error("kernel '" + name + "' is a function boundary: call brume::" + name +
                            " itself");
            return builder::call(k.wrapped(*builder::current().module), args);
        }
    throw Error("unknown kernel '" + name + "'; valid kernels: " + kernel_list());
}

void register_kernel(described::registered_kernel k, std::vector<std::string> doc) {
    check_open("register_kernel('" + k.name + "')");
    kernel_registry& reg = registry_storage();
    for (std::size_t at = 0; at < reg.kernels.size(); ++at)
        if (reg.kernels[at].name == k.name)
            throw Error(
                "kernel '" + k.name + "' is registered twice" +
                (at < reg.builtin ? " (brume has a kernel of that name; rename yours)" : ""));
    if (k.name.empty() ||
        !(std::isalpha(static_cast<unsigned char>(k.name[0])) || k.name[0] == '_'))
        throw Error("kernel name '" + k.name + "' is not a GLSL identifier");
    for (char c : k.name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
            throw Error("kernel name '" + k.name + "' is not a GLSL identifier");
    reg.kernels.push_back(std::move(k));
    reg.user_docs.push_back(std::move(doc));
}

void register_extern_definition(extern_definition_entry d) {
    check_open("register_extern_definition('" + d.name + "')");
    bool known = false;
    for (const ExternInfo& e : extern_functions()) known = known || e.name == d.name;
    if (!known) {
        std::string names;
        for (const ExternInfo& e : extern_functions())
            names += (names.empty() ? "" : ", ") + e.name;
        throw Error("no external function '" + d.name + "' to define; the externals are: " + names);
    }
    for (const extern_definition_entry& e : registry_storage().definitions)
        if (e.name == d.name)
            throw Error("external function '" + d.name + "' has two registered definitions");
    registry_storage().definitions.push_back(std::move(d));
}

const extern_definition_entry* registered_extern_definition(const std::string& name) {
    for (const extern_definition_entry& d : sealed_registry().definitions)
        if (d.name == name) return &d;
    return nullptr;
}

std::vector<std::string> define_registered_externs(Module& m) {
    // A definition may call other externals: repeat until no declaration gains one.
    std::set<std::string> defined;
    for (bool added = true; added;) {
        added = false;
        for (std::size_t e = 0; e < m.externs.size(); ++e) {
            const std::string name = m.externs[e].name;
            const extern_definition_entry* d = registered_extern_definition(name);
            if (d == nullptr || !defined.insert(name).second) continue;
            d->define(m);
            added = true;
        }
    }
    std::vector<std::string> missing;
    for (const ExternDecl& x : m.externs)
        if (defined.count(x.name) == 0) missing.push_back(x.name);
    return missing;
}

void define_reference_externs(Module& m, const std::vector<std::string>& names) {
    for (const std::string& n : names) {
        bool defined = false;
        ext::all::for_each([&]<class Tag>() {
            if (n != Tag::name) return;
            symbolic_extern(Tag{}).define(
                m, [](const auto&... a) { return Tag::template reference<Float>(a...); });
            defined = true;
        });
        if (!defined) throw Error("no reference definition for external function '" + n + "'");
    }
}

}  // namespace brume::codegen
