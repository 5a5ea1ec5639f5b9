// brume/codegen/describe_trace.hpp - a kernel description (brume/kernel.hpp) traced as the
// GLSL function brume_<name>: how the registry traces brume's own kernels (library.cpp) and,
// registered the same way, a user's kernels (register_kernel below, docs/codegen.md).
//
// The external functions of brume::ext as symbolic declarations (symbolic_extern) and the
// machinery that runs a description's `evaluate` on traced values live here so that both
// brume's registry and a user's generator program instantiate the same templates.
#pragma once

#include <string>
#include <vector>

#include <brume/kernel.hpp>

#include "ir.hpp"
#include "symbolic.hpp"

namespace brume::codegen {

// ---- External functions ---------------------------------------------------------------------

/// The external function of a brume::ext tag as traced: a call records brume_<name>(...), its
/// signature and parameter names those of the tag (brume/kernel.hpp).
template <class Tag>
extern_function<typename Tag::template signature<Float>> symbolic_extern(Tag) {
    return {Tag::name, std::vector<std::string>(Tag::params.begin(), Tag::params.end())};
}

namespace described {

inline Shape shape_of(kernel::value_type t) {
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
inline Port param_port(Module& m, const kernel::param& p) {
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
            throw Error("kernel '" + kernel_ + "': evaluate writes " +
                        std::to_string(ports.size()) + " outputs, the description names " +
                        std::to_string(desc_.outputs.size()) +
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
///
/// `calls` > 1 (cost modules, build_cost_module): the kernel is called `calls` times, the
/// first calls − 1 in a loop; before each call the first input component gets the previous
/// call's outputs, summed and clamped to [−1, 1], times 2^−100 added (an int or uint input:
/// that sum clamped to [0, 1], as an integer), so every call depends on the one before and
/// none can be hoisted or dropped; a normal float input above ~1e-23 is left unchanged by the
/// sum. The entry's outputs are the last call's.
template <class K>
void trace_described(Module& m, Entry& e, int calls = 1) {
    const kernel::description d = K::describe();
    Function& entry = e.function();
    std::vector<std::vector<std::uint32_t>> inputs;
    std::vector<std::uint32_t> flat_inputs;
    Type first_type = Type::Float;
    for (const kernel::param& p : d.params) {
        std::vector<Port> leaves;
        leaf_ports(m, param_port(m, p), p.name, leaves);
        std::vector<std::uint32_t> comps;
        for (const Port& leaf : leaves) {
            const auto idx = static_cast<std::uint32_t>(entry.params.size());
            entry.params.push_back(leaf);
            if (idx == 0) first_type = leaf.shape.type;
            for (std::uint32_t c = 0; c < leaf.shape.width; ++c)
                comps.push_back(builder::make(Op::Input, leaf.shape.type, {}, idx, c));
        }
        flat_inputs.insert(flat_inputs.end(), comps.begin(), comps.end());
        inputs.push_back(std::move(comps));
    }

    auto call_once = [&](std::vector<std::vector<std::uint32_t>> in,
                         const std::vector<std::uint32_t>& flat_in, std::vector<Port>& ports_out) {
        if constexpr (K::boundary) {
            traced_args a(K::name, d, std::move(in));
            K::evaluate(a);
            a.check_all_read();
            ports_out = a.ports;
            return a.flat;
        } else {
            Function& callee = wrapped_function<K>(m, d);
            ports_out = callee.outputs;
            return builder::call(callee, flat_in);
        }
    };
    std::vector<Port> ports;
    std::vector<std::uint32_t> results;
    if (calls <= 1) {
        results = call_once(inputs, flat_inputs, ports);
    } else {
        // The inputs with the first component moved by the running sum s (see above).
        auto perturbed = [&](const Float& s, std::vector<std::vector<std::uint32_t>>& in,
                             std::vector<std::uint32_t>& flat) {
            in = inputs;
            flat = flat_inputs;
            if (flat.empty()) return;
            const std::uint32_t x = flat[0];
            std::uint32_t y = 0;
            if (first_type == Type::Float)
                y = (Float::from_node(x) + clamp(s, Float(-1), Float(1)) * Float(0x1p-100)).node();
            else if (first_type == Type::Int)
                y = (Int::from_node(x) + Int(clamp(s, Float(0), Float(1)))).node();
            else
                y = (UInt::from_node(x) + UInt(clamp(s, Float(0), Float(1)))).node();
            flat[0] = y;
            in[0][0] = y;
        };
        // The outputs summed as floats (ints converted, bools as 0 or 1).
        auto summed = [&](const std::vector<Port>& out_ports, const std::vector<std::uint32_t>& r) {
            std::vector<Port> leaves;
            for (const Port& p : out_ports) leaf_ports(m, p, "r", leaves);
            Float sum(0.0f);
            std::size_t at = 0;
            for (const Port& leaf : leaves)
                for (std::uint32_t c = 0; c < leaf.shape.width && at < r.size(); ++c, ++at) {
                    if (leaf.shape.type == Type::Float)
                        sum = sum + Float::from_node(r[at]);
                    else if (leaf.shape.type == Type::Int)
                        sum = sum + Float(Int::from_node(r[at]));
                    else if (leaf.shape.type == Type::UInt)
                        sum = sum + Float(UInt::from_node(r[at]));
                    else
                        sum = sum + select(Bool::from_node(r[at]), Float(1), Float(0));
                }
            return sum;
        };
        const Float acc = bounded_loop<Float>(Int(calls - 1), Float(0.0f), [&](Int, Float& s) {
            std::vector<std::vector<std::uint32_t>> in;
            std::vector<std::uint32_t> flat;
            perturbed(s, in, flat);
            std::vector<Port> p;
            const std::vector<std::uint32_t> r = call_once(std::move(in), flat, p);
            s = summed(p, r);
            return Bool(true);
        });
        std::vector<std::vector<std::uint32_t>> in;
        std::vector<std::uint32_t> flat;
        perturbed(acc, in, flat);
        results = call_once(std::move(in), flat, ports);
    }
    for (std::size_t k = 0; k < ports.size(); ++k)
        leaf_ports(m, ports[k], k == 0 ? std::string("result") : d.outputs[k - 1], entry.outputs);
    entry.results = std::move(results);
}

/// One kernel of the registry (library.cpp): how to trace it as an entry and as a function.
struct registered_kernel {
    std::string name;
    bool boundary = false;
    void (*trace)(Module&, Entry&, int calls) = nullptr;  ///< trace_described<K>
    Function& (*wrapped)(Module&) = nullptr;              ///< non-boundary kernels only
    std::vector<std::string> (*signature)() = nullptr;    ///< parameter and out parameter names
    std::vector<Port> (*ports)(Module&) = nullptr;        ///< the described parameters' ports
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

/// The registry entry of described kernel K.
template <class K>
registered_kernel registration() {
    registered_kernel r{K::name,
                        K::boundary,
                        &trace_described<K>,
                        nullptr,
                        &kernel::signature_names<K>,
                        &described_ports<K>};
    if constexpr (!K::boundary) r.wrapped = &wrapped_in<K>;
    return r;
}

}  // namespace described

// ---- A user's kernels and external definitions (docs/codegen.md) ------------------------------

/// Adds a described kernel to the registry after brume's own (kernels(), trace_kernel,
/// build_library see it; its doc text is `doc`). Throws Error when the name is taken, and when
/// the registry was used already: it is complete before its first use (kernels listed, traced
/// or generated), so register every kernel and definition first. Not thread-safe.
void register_kernel(described::registered_kernel k, std::vector<std::string> doc = {});

/// A definition of an external function: traced into a module that calls the external.
struct extern_definition_entry {
    std::string name;  ///< the external's name without brume_ ("density")
    void (*define)(Module&) = nullptr;
};
/// Registers the definition every module emitted uses for external `name` (a user's density
/// replaces the declaration of brume_density). Throws Error for a second definition, and, as
/// register_kernel, once the registry was used.
void register_extern_definition(extern_definition_entry d);
/// The registered definition of external `name`, or null.
const extern_definition_entry* registered_extern_definition(const std::string& name);
/// Traces the registered definitions of the externals `m` declares (and of those they call).
/// Returns the names of the externals still without a definition.
std::vector<std::string> define_registered_externs(Module& m);

/// Registers described kernel K (brume/kernel.hpp's kernel_description).
template <class K>
requires kernel::kernel_description<K>
void register_kernel() { register_kernel(described::registration<K>()); }

/// A definition of an external function: `D::external` is its brume::ext tag, and
/// `D::evaluate<F>(args...)` computes it for F (float natively, Float when traced).
template <class D>
concept extern_definition_type = requires {
    typename D::external;
    D::external::name;
};

/// Registers D as the definition of the external D::external.
template <class D>
requires extern_definition_type<D>
void register_extern_definition() {
    register_extern_definition(extern_definition_entry{
        D::external::name, [](Module& m) {
            symbolic_extern(typename D::external{}).define(m, [](const auto&... a) {
                return D::template evaluate<Float>(a...);
            });
        }});
}

/// Registers every element of a kernel::list: described kernels and external definitions.
template <class List>
void register_list() {
    List::for_each([]<class T>() {
        if constexpr (extern_definition_type<T>)
            register_extern_definition<T>();
        else
            register_kernel<T>();
    });
}

}  // namespace brume::codegen
