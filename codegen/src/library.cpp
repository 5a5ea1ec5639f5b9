// library.cpp - brume's public kernels as shader functions (see library.hpp).
//
// Nothing here is per kernel: the list is brume::all_kernels (include/brume/kernels.hpp), each
// kernel's parameters, outputs and boundary flag come from its description (brume/kernel.hpp),
// its doc text from its own `///` comment in the header (embedded at build time by
// cmake/embed_headers.cmake), its external functions from tracing it.
#include "brume/codegen/library.hpp"

#include <algorithm>
#include <utility>

#include <brume/brume.hpp>

#include "brume/codegen/reference_media.hpp"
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

/// The `///` comment right above the first namespace-scope template declaration whose first
/// line (without indentation, after its `template` / `requires` lines) contains `needle`.
bool find_comment(const std::string& needle, kernel_doc& out) {
    for (const embedded_header& h : embedded_headers) {
        const std::vector<std::string> lines = split_lines(h.text);
        for (std::size_t i = 1; i < lines.size(); ++i) {
            const std::string& l = lines[i];
            if (l.empty() || l[0] == ' ' || starts_with(l, "//") || l.find(needle) == std::string::npos)
                continue;
            std::size_t j = i;
            while (j > 0 && (starts_with(lines[j - 1], "template") || starts_with(lines[j - 1], "requires")))
                --j;
            if (j == i) continue;  // not a template declaration
            std::size_t k = j;
            while (k > 0 && starts_with(lines[k - 1], "///")) --k;
            if (k == j) continue;
            out = kernel_doc{h.file, {}};
            for (; k < j; ++k) {
                std::string t = lines[k].substr(3);
                if (!t.empty() && t[0] == ' ') t.erase(0, 1);
                out.lines.push_back(std::move(t));
            }
            return true;
        }
    }
    return false;
}

/// A kernel's comment: above its declaration (a line containing " name(").
kernel_doc find_doc(const std::string& name) {
    kernel_doc d;
    if (!find_comment(" " + name + "(", d))
        throw Error("kernel '" + name +
                    "' has no /// doc comment above its declaration in include/brume/*.hpp");
    return d;
}

// ---- External functions ---------------------------------------------------------------------

extern_function<Float(Vec3)> symbolic_extern(ext::density) { return {"density", {"p"}}; }
extern_function<Float(Vec3)> symbolic_extern(ext::sigma_t) { return {"sigma_t", {"p"}}; }
extern_function<Vec2(Vec3)> symbolic_extern(ext::medium_coefficients) {
    return {"medium_coefficients", {"p"}};
}
extern_function<Vec3(Vec3)> symbolic_extern(ext::medium_emission) {
    return {"medium_emission", {"p"}};
}
extern_function<Vec3(Vec3)> symbolic_extern(ext::in_scattering) {
    return {"in_scattering", {"p"}};
}
extern_function<Vec3(Int)> symbolic_extern(ext::lut_entry) { return {"lut_entry", {"k"}}; }
extern_function<Float(Int, Int, Int)> symbolic_extern(ext::grid_voxel) {
    return {"grid_voxel", {"i", "j", "k"}};
}

// ---- Tracing a description -----------------------------------------------------------------

Shape shape_of(kernel::value_type t) {
    switch (t) {
        case kernel::value_type::integer:
            return Shape{Type::Int, 1};
        case kernel::value_type::unsigned_integer:
            return Shape{Type::UInt, 1};
        default:
            return Shape{Type::Float, static_cast<std::uint8_t>(kernel::width(t))};
    }
}

/// The interface port of a described parameter; a structure<S> registers its struct in `m`
/// exactly as tracing S<Float> does (the fields were checked against BRUME_STRUCT).
Port param_port(Module& m, const kernel::param& p) {
    if (p.type != kernel::value_type::structure) return Port{p.name, shape_of(p.type)};
    StructDecl d;
    d.name = p.struct_name;
    for (const kernel::param& f : p.fields) {
        const Port q = param_port(m, f);
        d.fields.push_back(StructField{f.name, q.shape, q.structure});
    }
    Port port{p.name, Shape{Type::Float, 0}};
    port.structure = m.struct_decl(std::move(d));
    port.components = static_cast<std::uint32_t>(p.width());
    return port;
}

/// The `a` of a description's evaluate for F = Float: parameters read from IR nodes (entry
/// inputs or function parameters; a struct parameter's nodes are its components in field
/// order), outputs collected as ports and nodes.
class traced_args {
public:
    using scalar = Float;

    traced_args(std::string kernel, const kernel::description& d,
                std::vector<std::vector<std::uint32_t>> nodes)
        : kernel_(std::move(kernel)), desc_(d), nodes_(std::move(nodes)) {}

    Float f() { return Float::from_node(take(kernel::value_type::real)[0]); }
    Int i() { return Int::from_node(take(kernel::value_type::integer)[0]); }
    UInt u() { return UInt::from_node(take(kernel::value_type::unsigned_integer)[0]); }
    Vec2 v2() { return make<Vec2>(kernel::value_type::vec2); }
    Vec3 v3() { return make<Vec3>(kernel::value_type::vec3); }
    Vec4 v4() { return make<Vec4>(kernel::value_type::vec4); }
    /// A structure<S> parameter, whole (kernel::read_value).
    template <class T>
    T read_struct() {
        const kernel::param& p = peek(kernel::value_type::structure);
        if (p.struct_name != brume::struct_name<T>())
            throw Error("kernel '" + kernel_ + "': evaluate reads parameter '" + p.name +
                        "' as struct " + brume::struct_name<T>() + ", the description says " +
                        p.struct_name);
        return make<T>(kernel::value_type::structure);
    }
    template <class Tag>
    auto external(Tag tag) const {
        return symbolic_extern(tag);
    }
    template <class T>
    void out(const T& v) {
        ports.push_back(port_of<T>());
        traced<T>::flatten(v, flat);
    }

    void check_all_read() const {
        if (at_ != nodes_.size())
            throw Error("kernel '" + kernel_ + "': evaluate reads " + std::to_string(at_) +
                        " of its " + std::to_string(nodes_.size()) + " described parameters");
        if (ports.size() != desc_.outputs.size() + 1)
            throw Error("kernel '" + kernel_ + "': evaluate writes " + std::to_string(ports.size()) +
                        " outputs, the description names " + std::to_string(desc_.outputs.size()) +
                        " out parameters after the return value");
    }

    std::vector<Port> ports;
    std::vector<std::uint32_t> flat;

private:
    const kernel::param& peek(kernel::value_type t) const {
        if (at_ >= nodes_.size())
            throw Error("kernel '" + kernel_ + "': evaluate reads more than the " +
                        std::to_string(nodes_.size()) + " described parameters");
        const kernel::param& p = desc_.params[at_];
        if (p.type != t)
            throw Error("kernel '" + kernel_ + "': evaluate reads parameter '" + p.name + "' as " +
                        kernel::type_name(t) + ", the description says " +
                        kernel::type_name(p.type) +
                        (p.type == kernel::value_type::structure
                             ? " (read it with kernel::read<" + p.struct_name + ">(a))"
                             : std::string()));
        return p;
    }
    const std::vector<std::uint32_t>& take(kernel::value_type t) {
        peek(t);
        return nodes_[at_++];
    }
    template <class V>
    V make(kernel::value_type t) {
        const std::uint32_t* it = take(t).data();
        return traced<V>::make(it);
    }

    std::string kernel_;
    const kernel::description& desc_;
    std::vector<std::vector<std::uint32_t>> nodes_;
    std::size_t at_ = 0;
};

/// brume_<name> of a kernel that is not a boundary itself: a function with the described
/// parameters (structs as GLSL structs) whose body is evaluate (traced once per module).
template <class K>
Function& wrapped_function(Module& m, const kernel::description& d) {
    std::vector<Port> ports;
    std::string key = std::string(K::name) + "(";
    for (const kernel::param& p : d.params) {
        ports.push_back(param_port(m, p));
        key += detail::port_key(m, ports.back()) + ",";
    }
    key += ")#description";
    if (Function* existing = m.find(key)) return *existing;
    detail::FunctionScope scope(m, K::name, key, kernel::signature_names<K>());
    std::vector<std::vector<std::uint32_t>> params;
    for (Port& p : ports) {
        p.name.clear();
        params.push_back(scope.param(p));
    }
    traced_args a(K::name, d, std::move(params));
    K::evaluate(a);
    a.check_all_read();
    return scope.finish(std::move(a.ports), a.flat);
}

/// Traces kernel K behind the entry `e`: inputs named and typed by the description (a struct
/// parameter flattened into one input per leaf field, kernel::leaf_params), the kernel as
/// brume_<name> (from its own call_function when it is a boundary, else wrapped here with the
/// described names and struct parameters), its outputs as the entry's outputs (a struct
/// result flattened the same way: result_<field>...).
template <class K>
void trace_described(Module& m, Entry& e) {
    const kernel::description d = K::describe();
    Function& entry = e.function();
    std::vector<std::vector<std::uint32_t>> inputs;
    std::vector<std::uint32_t> flat_inputs;
    for (const kernel::param& p : d.params) {
        std::vector<Port> leaves;
        leaf_ports(m, param_port(m, p), p.name, leaves);
        std::vector<std::uint32_t> comps;
        for (const Port& leaf : leaves) {
            const auto idx = static_cast<std::uint32_t>(entry.params.size());
            entry.params.push_back(leaf);
            for (std::uint32_t c = 0; c < leaf.shape.width; ++c)
                comps.push_back(builder::make(Op::Input, leaf.shape.type, {}, idx, c));
        }
        flat_inputs.insert(flat_inputs.end(), comps.begin(), comps.end());
        inputs.push_back(std::move(comps));
    }

    std::vector<Port> ports;
    std::vector<std::uint32_t> results;
    if constexpr (K::boundary) {
        traced_args a(K::name, d, std::move(inputs));
        K::evaluate(a);
        a.check_all_read();
        ports = a.ports;
        results = a.flat;
    } else {
        Function& callee = wrapped_function<K>(m, d);
        ports = callee.outputs;
        results = builder::call(callee, flat_inputs);
    }
    for (std::size_t k = 0; k < ports.size(); ++k)
        leaf_ports(m, ports[k], k == 0 ? std::string("result") : d.outputs[k - 1],
                          entry.outputs);
    entry.results = std::move(results);
}

struct registered {
    std::string name;
    bool boundary = false;
    void (*trace)(Module&, Entry&) = nullptr;
    Function& (*wrapped)(Module&) = nullptr;  ///< non-boundary kernels only
    std::vector<std::string> (*signature)() = nullptr;  ///< parameter and out parameter names
    std::vector<Port> (*ports)(Module&) = nullptr;       ///< the described parameters' ports
};

template <class K>
Function& wrapped_in(Module& m) {
    return wrapped_function<K>(m, K::describe());
}

template <class K>
std::vector<Port> described_ports(Module& m) {
    std::vector<Port> ports;
    for (const kernel::param& p : K::describe().params) ports.push_back(param_port(m, p));
    return ports;
}

const std::vector<registered>& registry() {
    static const std::vector<registered> r = [] {
        std::vector<registered> v;
        all_kernels::for_each(
            [&]<class K>() {
                registered r{K::name, K::boundary, &trace_described<K>, nullptr,
                             &kernel::signature_names<K>, &described_ports<K>};
                if constexpr (!K::boundary) r.wrapped = &wrapped_in<K>;
                v.push_back(r);
            });
        return v;
    }();
    return r;
}

TracedKernel trace_registered(Module& m, const registered& k) {
    const std::string& name = k.name;
    Entry e(m, name);
    k.trace(m, e);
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
                        (p < described.size() ? ", the description says " +
                                                    glsl_type(m, described[p]) + " " +
                                                    described[p].name
                                              : ", the description has no such parameter"));
    }
    return t;
}

}  // namespace

StructDoc struct_doc(const std::string& name) {
    kernel_doc d;
    if (!find_comment("struct " + name + " {", d))
        throw Error("struct '" + name +
                    "' has no /// doc comment above its definition in include/brume/*.hpp");
    return {d.header, d.lines};
}

const std::vector<KernelInfo>& kernels() {
    static const std::vector<KernelInfo> infos = [] {
        std::vector<KernelInfo> v;
        for (const registered& k : registry()) {
            kernel_doc doc = find_doc(k.name);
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
    static const std::vector<ExternInfo> e = {
        {"density",
         {"Density field for march_density_box at scene position p (unit-less multiplier of",
          "sigma_a and sigma_s), >= 0."}},
        {"sigma_t",
         {"Extinction coefficient [1/scene unit] at scene position p, >= 0, for "
          "shadow_transmittance."}},
        {"medium_coefficients",
         {"Medium for march at scene position p: vec2(sigma_a, sigma_s) [1/scene unit], >= 0."}},
        {"medium_emission",
         {"Emitted radiance Le at scene position p for march (the source term is sigma_a * Le)."}},
        {"in_scattering",
         {"In-scattered radiance per unit sigma_s at scene position p for march",
          "(phase function times incident radiance)."}},
        {"lut_entry", {"Entry k (0 <= k < entries) of the colour table read by lut_lookup."}},
        {"grid_voxel",
         {"Voxel (i, j, k) of the grid read by grid_trilinear (0 <= i < nx, ...; x fastest in a",
          "buffer, or texelFetch(s, ivec3(i, j, k), 0).r of a 3D texture)."}},
    };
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

TracedKernel trace_kernel(Module& m, const std::string& name) {
    for (const registered& k : registry())
        if (k.name == name) return trace_registered(m, k);
    throw Error("unknown kernel '" + name + "'; valid kernels: " + kernel_list());
}

std::vector<std::uint32_t> call_library_kernel(const std::string& name,
                                               const std::vector<std::uint32_t>& args) {
    for (const registered& k : registry())
        if (k.name == name) {
            if (k.wrapped == nullptr)
                throw Error("kernel '" + name +
                            "' is a function boundary: call brume::" + name + " itself");
            return builder::call(k.wrapped(*builder::current().module), args);
        }
    throw Error("unknown kernel '" + name + "'; valid kernels: " + kernel_list());
}

void define_reference_externs(Module& m, const std::vector<std::string>& names) {
    namespace ref = brume::reference_media;
    for (const std::string& n : names) {
        if (n == "density")
            symbolic_extern(ext::density{}).define(m, [](const Vec3& p) {
                return ref::density<Float>(p);
            });
        else if (n == "sigma_t")
            symbolic_extern(ext::sigma_t{}).define(m, [](const Vec3& p) {
                return ref::sigma_t<Float>(p);
            });
        else if (n == "medium_coefficients")
            symbolic_extern(ext::medium_coefficients{}).define(m, [](const Vec3& p) {
                return ref::medium_coefficients<Float>(p);
            });
        else if (n == "medium_emission")
            symbolic_extern(ext::medium_emission{}).define(m, [](const Vec3& p) {
                return ref::medium_emission<Float>(p);
            });
        else if (n == "in_scattering")
            symbolic_extern(ext::in_scattering{}).define(m, [](const Vec3& p) {
                return ref::in_scattering<Float>(p);
            });
        else if (n == "lut_entry")
            symbolic_extern(ext::lut_entry{}).define(m, [](const Int& k) {
                return ref::lut_entry<Float>(k);
            });
        else if (n == "grid_voxel")
            symbolic_extern(ext::grid_voxel{}).define(m, [](const Int& i, const Int& j, const Int& k) {
                return ref::grid_voxel<Float>(i, j, k);
            });
        else
            throw Error("no reference definition for external function '" + n + "'");
    }
}

}  // namespace brume::codegen
