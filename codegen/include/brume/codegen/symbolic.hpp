// brume/codegen/symbolic.hpp - the symbolic scalar types that turn a brume kernel into IR.
//
// Float, Int, UInt and Bool hold a reference to an IR node; every operation on them records
// a node in the function being traced (ir.hpp). Instantiating a brume:: kernel with Float
// therefore yields its IR. They obey the kernel rules of brume/math.hpp:
//   - Float has only explicit constructors (Float(0.5), Float(2), Float(i) from Int);
//   - comparisons return Bool, which has no conversion to bool, so a host `if` on a traced
//     value does not compile;
//   - the math functions are found by argument-dependent lookup in this namespace;
//   - scalar_traits<Float> supplies loops, conditionals, table reads and named function
//     boundaries.
// Vectors are brume::generic::generic_vec2/3/4<Float>.
#pragma once

#include <concepts>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <tuple>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include <brume/detail/describe.hpp>
#include <brume/detail/generic_vec.hpp>
#include <brume/kernel.hpp>
#include <brume/math.hpp>

#include "ir.hpp"

namespace brume::codegen {

class Float;
class Int;
class UInt;
class Bool;

namespace detail {
inline std::uint32_t node_of(const Ref& r) { return builder::resolve(r); }
}  // namespace detail

#define BRUME_CODEGEN_VALUE_COMMON(T, TYPE)                      \
public:                                                          \
    static constexpr Type ir_type = TYPE;                        \
    T() = default;                                               \
    /** The IR node, resolved in the function being traced. */   \
    std::uint32_t node() const { return detail::node_of(ref_); } \
    Ref ref() const { return ref_; }                             \
    static T from_node(std::uint32_t n) {                        \
        T t;                                                     \
        t.ref_ = builder::ref(n);                                \
        return t;                                                \
    }                                                            \
                                                                 \
private:                                                         \
    Ref ref_;

/// A traced bool. No conversion to bool: use select() and && || ! instead of host branches.
class Bool {
    BRUME_CODEGEN_VALUE_COMMON(Bool, Type::Bool)
public:
    explicit Bool(bool b) : ref_(builder::ref(builder::constant_bool(b))) {}

    friend Bool operator!(const Bool& a) {
        return from_node(builder::make(Op::Not, Type::Bool, {a.node()}));
    }
    friend Bool operator&&(const Bool& a, const Bool& b) {
        return from_node(builder::make(Op::And, Type::Bool, {a.node(), b.node()}));
    }
    friend Bool operator||(const Bool& a, const Bool& b) {
        return from_node(builder::make(Op::Or, Type::Bool, {a.node(), b.node()}));
    }
    friend Bool operator==(const Bool& a, const Bool& b) {
        return from_node(builder::make(Op::Eq, Type::Bool, {a.node(), b.node()}));
    }
    friend Bool operator!=(const Bool& a, const Bool& b) {
        return from_node(builder::make(Op::Ne, Type::Bool, {a.node(), b.node()}));
    }
};

#define BRUME_CODEGEN_BINARY(T, op, OP)                                         \
    friend T operator op(const T& a, const T& b) {                              \
        return from_node(builder::make(Op::OP, ir_type, {a.node(), b.node()})); \
    }                                                                           \
    friend T& operator op##=(T& a, const T& b) { return a = a op b; }

#define BRUME_CODEGEN_COMPARE(T, op, OP)                                                 \
    friend Bool operator op(const T& a, const T& b) {                                    \
        return Bool::from_node(builder::make(Op::OP, Type::Bool, {a.node(), b.node()})); \
    }

#define BRUME_CODEGEN_ARITHMETIC(T)                                    \
    BRUME_CODEGEN_BINARY(T, +, Add)                                    \
    BRUME_CODEGEN_BINARY(T, -, Sub)                                    \
    BRUME_CODEGEN_BINARY(T, *, Mul)                                    \
    BRUME_CODEGEN_BINARY(T, /, Div)                                    \
    BRUME_CODEGEN_COMPARE(T, <, Lt)                                    \
    BRUME_CODEGEN_COMPARE(T, <=, Le)                                   \
    BRUME_CODEGEN_COMPARE(T, >, Gt)                                    \
    BRUME_CODEGEN_COMPARE(T, >=, Ge)                                   \
    BRUME_CODEGEN_COMPARE(T, ==, Eq)                                   \
    BRUME_CODEGEN_COMPARE(T, !=, Ne)                                   \
    friend T operator-(const T& a) {                                   \
        return from_node(builder::make(Op::Neg, ir_type, {a.node()})); \
    }                                                                  \
    friend T operator+(const T& a) { return a; }

#define BRUME_CODEGEN_INTEGER(T)                                                 \
    BRUME_CODEGEN_BINARY(T, %, Mod)                                              \
    BRUME_CODEGEN_BINARY(T, &, BitAnd)                                           \
    BRUME_CODEGEN_BINARY(T, |, BitOr)                                            \
    BRUME_CODEGEN_BINARY(T, ^, BitXor)                                           \
    friend T operator~(const T& a) {                                             \
        return from_node(builder::make(Op::BitNot, ir_type, {a.node()}));        \
    }                                                                            \
    friend T operator<<(const T& a, const T& b) {                                \
        return from_node(builder::make(Op::Shl, ir_type, {a.node(), b.node()})); \
    }                                                                            \
    friend T operator>>(const T& a, const T& b) {                                \
        return from_node(builder::make(Op::Shr, ir_type, {a.node(), b.node()})); \
    }

/// A traced int (GLSL highp int). Implicit from a host int, so `i + 1` and loop counts read
/// naturally; explicit from Float (truncation, GLSL int()).
class Int {
    BRUME_CODEGEN_VALUE_COMMON(Int, Type::Int)
public:
    Int(int v) : ref_(builder::ref(builder::constant_int(v))) {}  // NOLINT: implicit by design
    explicit Int(const Float& x);
    explicit Int(const UInt& x);
    BRUME_CODEGEN_ARITHMETIC(Int)
    BRUME_CODEGEN_INTEGER(Int)
    Int& operator++() { return *this = *this + Int(1); }
};

/// A traced uint (GLSL highp uint).
class UInt {
    BRUME_CODEGEN_VALUE_COMMON(UInt, Type::UInt)
public:
    UInt(unsigned v)
        : ref_(builder::ref(builder::constant_uint(v))) {}  // NOLINT: implicit by design
    explicit UInt(const Float& x);
    explicit UInt(const Int& x);
    BRUME_CODEGEN_ARITHMETIC(UInt)
    BRUME_CODEGEN_INTEGER(UInt)
};

/// A traced float (GLSL highp float). Only explicit constructors: Float(0.5) rounds the
/// double to float once, as the native F(0.5) does.
class Float {
    BRUME_CODEGEN_VALUE_COMMON(Float, Type::Float)
public:
    template <class T>
    requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) explicit Float(T v)
        : ref_(builder::ref(builder::constant_float(static_cast<float>(v)))) {}
    explicit Float(const Int& i)
        : ref_(builder::ref(builder::make(Op::Convert, Type::Float, {i.node()}))) {}
    explicit Float(const UInt& u)
        : ref_(builder::ref(builder::make(Op::Convert, Type::Float, {u.node()}))) {}
    BRUME_CODEGEN_ARITHMETIC(Float)
};

inline Int::Int(const Float& x)
    : ref_(builder::ref(builder::make(Op::Convert, Type::Int, {x.node()}))) {}
inline Int::Int(const UInt& x)
    : ref_(builder::ref(builder::make(Op::Convert, Type::Int, {x.node()}))) {}
inline UInt::UInt(const Float& x)
    : ref_(builder::ref(builder::make(Op::Convert, Type::UInt, {x.node()}))) {}
inline UInt::UInt(const Int& x)
    : ref_(builder::ref(builder::make(Op::Convert, Type::UInt, {x.node()}))) {}

#undef BRUME_CODEGEN_VALUE_COMMON
#undef BRUME_CODEGEN_BINARY
#undef BRUME_CODEGEN_COMPARE
#undef BRUME_CODEGEN_ARITHMETIC
#undef BRUME_CODEGEN_INTEGER

using Vec2 = brume::generic::generic_vec2<Float>;
using Vec3 = brume::generic::generic_vec3<Float>;
using Vec4 = brume::generic::generic_vec4<Float>;

// ---- Built-ins (GLSL ES 3.00 §8, brume/math.hpp's set), found by ADL ------------------------

#define BRUME_CODEGEN_UNARY_FN(name, OP)                                         \
    inline Float name(const Float& x) {                                          \
        return Float::from_node(builder::make(Op::OP, Type::Float, {x.node()})); \
    }
#define BRUME_CODEGEN_BINARY_FN(name, OP, T)                                          \
    inline T name(const T& x, const T& y) {                                           \
        return T::from_node(builder::make(Op::OP, T::ir_type, {x.node(), y.node()})); \
    }

BRUME_CODEGEN_UNARY_FN(abs, Abs)
BRUME_CODEGEN_UNARY_FN(sign, Sign)
BRUME_CODEGEN_UNARY_FN(sqrt, Sqrt)
BRUME_CODEGEN_UNARY_FN(inversesqrt, InverseSqrt)
BRUME_CODEGEN_UNARY_FN(exp, Exp)
BRUME_CODEGEN_UNARY_FN(exp2, Exp2)
BRUME_CODEGEN_UNARY_FN(log, Log)
BRUME_CODEGEN_UNARY_FN(log2, Log2)
BRUME_CODEGEN_UNARY_FN(sin, Sin)
BRUME_CODEGEN_UNARY_FN(cos, Cos)
BRUME_CODEGEN_UNARY_FN(tan, Tan)
BRUME_CODEGEN_UNARY_FN(asin, Asin)
BRUME_CODEGEN_UNARY_FN(acos, Acos)
BRUME_CODEGEN_UNARY_FN(atan, Atan)
BRUME_CODEGEN_UNARY_FN(floor, Floor)
BRUME_CODEGEN_UNARY_FN(ceil, Ceil)
BRUME_CODEGEN_UNARY_FN(fract, Fract)
BRUME_CODEGEN_BINARY_FN(pow, Pow, Float)
BRUME_CODEGEN_BINARY_FN(atan, Atan2, Float)
BRUME_CODEGEN_BINARY_FN(min, Min, Float)
BRUME_CODEGEN_BINARY_FN(max, Max, Float)
BRUME_CODEGEN_BINARY_FN(step, Step, Float)
BRUME_CODEGEN_BINARY_FN(min, Min, Int)
BRUME_CODEGEN_BINARY_FN(max, Max, Int)
BRUME_CODEGEN_BINARY_FN(min, Min, UInt)
BRUME_CODEGEN_BINARY_FN(max, Max, UInt)
#undef BRUME_CODEGEN_UNARY_FN
#undef BRUME_CODEGEN_BINARY_FN

inline Int abs(const Int& x) {
    return Int::from_node(builder::make(Op::Abs, Type::Int, {x.node()}));
}
inline Int sign(const Int& x) {
    return Int::from_node(builder::make(Op::Sign, Type::Int, {x.node()}));
}
inline Bool isnan(const Float& x) {
    return Bool::from_node(builder::make(Op::IsNan, Type::Bool, {x.node()}));
}
inline Bool isinf(const Float& x) {
    return Bool::from_node(builder::make(Op::IsInf, Type::Bool, {x.node()}));
}

template <class T>
requires(std::same_as<T, Float> || std::same_as<T, Int> || std::same_as<T, UInt>) T
    clamp(const T& x, const T& lo, const T& hi) {
    return T::from_node(builder::make(Op::Clamp, T::ir_type, {x.node(), lo.node(), hi.node()}));
}
/// mix is recorded as its definition, x·(1 − a) + y·a (GLSL ES 3.00 §8.3, and brume's native
/// mix), not as the built-in: llvmpipe's GLES mix(x, y, 1.0) returns 0 instead of y when
/// |x| ≫ |y| (seen by `brume check` on dual_lobe_hg_phase at g = ±0.9999), so the emitted shader
/// spells out the operations whose precision the spec defines.
inline Float mix(const Float& x, const Float& y, const Float& a) {
    return x * (Float(1) - a) + y * a;
}

/// `c ? a : b` on traced values (both sides are evaluated, as natively).
template <class T>
requires(std::same_as<T, Float> || std::same_as<T, Int> || std::same_as<T, UInt> ||
         std::same_as<T, Bool>) T select(const Bool& c, const T& a, const T& b) {
    return T::from_node(builder::make(Op::Select, T::ir_type, {c.node(), a.node(), b.node()}));
}

// ---- Flattening traced values (scalars, vectors, tuples) into node lists ---------------------

template <class T>
struct traced {};  // primary: not a traced value (no `width`)

template <class T>
requires(std::same_as<T, Float> || std::same_as<T, Int> || std::same_as<T, UInt> ||
         std::same_as<T, Bool>) struct traced<T> {
    static constexpr std::size_t width = 1;
    static Shape shape() { return Shape{T::ir_type, 1}; }
    static void flatten(const T& v, std::vector<std::uint32_t>& out) { out.push_back(v.node()); }
    static T make(const std::uint32_t*& it) { return T::from_node(*it++); }
};
template <>
struct traced<Vec2> {
    static constexpr std::size_t width = 2;
    static Shape shape() { return Shape{Type::Float, 2}; }
    static void flatten(const Vec2& v, std::vector<std::uint32_t>& out) {
        out.push_back(v.x.node());
        out.push_back(v.y.node());
    }
    static Vec2 make(const std::uint32_t*& it) {
        Float x = Float::from_node(it[0]), y = Float::from_node(it[1]);
        it += 2;
        return Vec2(x, y);
    }
};
template <>
struct traced<Vec3> {
    static constexpr std::size_t width = 3;
    static Shape shape() { return Shape{Type::Float, 3}; }
    static void flatten(const Vec3& v, std::vector<std::uint32_t>& out) {
        out.push_back(v.x.node());
        out.push_back(v.y.node());
        out.push_back(v.z.node());
    }
    static Vec3 make(const std::uint32_t*& it) {
        Float x = Float::from_node(it[0]), y = Float::from_node(it[1]), z = Float::from_node(it[2]);
        it += 3;
        return Vec3(x, y, z);
    }
};
template <>
struct traced<Vec4> {
    static constexpr std::size_t width = 4;
    static Shape shape() { return Shape{Type::Float, 4}; }
    static void flatten(const Vec4& v, std::vector<std::uint32_t>& out) {
        out.push_back(v.x.node());
        out.push_back(v.y.node());
        out.push_back(v.z.node());
        out.push_back(v.w.node());
    }
    static Vec4 make(const std::uint32_t*& it) {
        Float x = Float::from_node(it[0]), y = Float::from_node(it[1]), z = Float::from_node(it[2]),
              w = Float::from_node(it[3]);
        it += 4;
        return Vec4(x, y, z, w);
    }
};

template <class T>
concept Traced = requires {
    traced<std::remove_cvref_t<T>>::width;
};

namespace detail {
template <class Fields>
struct fields_width;
template <class S, class... M>
struct fields_width<std::tuple<brume::detail::field_description<S, M>...>> {
    static constexpr std::size_t value = (std::size_t{0} + ... + traced<M>::width);
};
}  // namespace detail

/// The interface port of a traced type (name left empty): its Shape, or for a described
/// struct its registration in the module being traced.
template <class T>
Port port_of() {
    if constexpr (requires { traced<T>::shape(); })
        return Port{"", traced<T>::shape()};
    else
        return traced<T>::port();
}

/// The scalar and vector leaves of a traced type (leaf_ports of its port, ir.hpp).
template <class T>
void leaf_ports(const std::string& name, std::vector<Port>& out) {
    leaf_ports(*builder::current().module, port_of<T>(), name, out);
}

/// A described struct (BRUME_STRUCT) of traced values: its fields' components in field order;
/// at function boundaries a GLSL struct `brume_<name>`.
template <class T>
requires brume::described<T>
struct traced<T> {
    static constexpr std::size_t width =
        detail::fields_width<decltype(brume::description<T>().fields)>::value;
    static Port port() {
        StructDecl d;
        d.name = brume::struct_name<T>();
        std::apply(
            [&](const auto&... f) {
                (
                    [&] {
                        const Port p = port_of<typename std::remove_cvref_t<decltype(f)>::type>();
                        d.fields.push_back(StructField{f.name, p.shape, p.structure});
                    }(),
                    ...);
            },
            brume::description<T>().fields);
        Port p;
        p.shape = Shape{Type::Float, 0};
        p.structure = builder::current().module->struct_decl(std::move(d));
        p.components = static_cast<std::uint32_t>(width);
        return p;
    }
    static void flatten(const T& v, std::vector<std::uint32_t>& out) {
        brume::for_each_field(v, [&](const char*, const auto& f) {
            traced<std::remove_cvref_t<decltype(f)>>::flatten(f, out);
        });
    }
    static T make(const std::uint32_t*& it) {
        T t{};
        brume::for_each_field(t, [&](const char*, auto& f) {
            f = traced<std::remove_cvref_t<decltype(f)>>::make(it);
        });
        return t;
    }
};

/// Loop state and multi-output results: tuples of traced values.
template <class... Ts>
struct tuple_traced {
    static void flatten(const std::tuple<Ts...>& t, std::vector<std::uint32_t>& out) {
        std::apply(
            [&](const auto&... e) {
                (traced<std::remove_cvref_t<decltype(e)>>::flatten(e, out), ...);
            },
            t);
    }
    static std::tuple<Ts...> make(const std::uint32_t*& it) {
        return std::tuple<Ts...>{traced<Ts>::make(it)...};
    }
    static std::vector<Port> ports() { return {port_of<Ts>()...}; }
};

template <class T>
struct result_traits {
    static std::vector<Port> ports() { return {port_of<T>()}; }
    static void flatten(const T& v, std::vector<std::uint32_t>& out) { traced<T>::flatten(v, out); }
    static T make(const std::uint32_t*& it) { return traced<T>::make(it); }
};
template <class... Ts>
struct result_traits<std::tuple<Ts...>> {
    static std::vector<Port> ports() { return tuple_traced<Ts...>::ports(); }
    static void flatten(const std::tuple<Ts...>& v, std::vector<std::uint32_t>& out) {
        tuple_traced<Ts...>::flatten(v, out);
    }
    static std::tuple<Ts...> make(const std::uint32_t*& it) {
        return tuple_traced<Ts...>::make(it);
    }
};

// ---- Function boundaries -----------------------------------------------------------------

namespace detail {

std::string shape_key(Shape s);
std::string port_key(const Module& m, const Port& p);

/// A non-traced argument of call_function (a callable): identified by its codegen_key() when
/// it has one (extern_function does), by its type otherwise.
template <class T>
std::string opaque_key(const T& v) {
    if constexpr (requires { v.codegen_key(); }) {
        return std::string(v.codegen_key());
    } else {
        return std::string("type:") + typeid(T).name();
    }
}

template <class A>
void key_part(std::string& key, const A& a) {
    if constexpr (Traced<A>) {
        key += port_key(*builder::current().module, port_of<A>());
    } else {
        key += "{" + opaque_key(a) + "}";
    }
    key += ",";
}

/// Opens a fresh function for tracing (pushes a frame); finish() registers it.
class FunctionScope {
public:
    FunctionScope(Module& m, const char* name, std::string key, std::vector<std::string> names);
    ~FunctionScope();
    FunctionScope(const FunctionScope&) = delete;
    FunctionScope& operator=(const FunctionScope&) = delete;

    /// Declares the next parameter and returns its component nodes.
    std::vector<std::uint32_t> param(Port p);
    /// Sets the outputs (names are given here) and closes the function.
    Function& finish(std::vector<Port> ports, const std::vector<std::uint32_t>& flat);
    Function& function() { return *fn_; }

private:
    Module& module_;
    Function* fn_;
    std::vector<std::string> names_;
    bool done_ = false;
};

template <class A>
decltype(auto) placeholder(FunctionScope& scope, const A& original) {
    if constexpr (Traced<A>) {
        std::vector<std::uint32_t> comps = scope.param(port_of<A>());
        const std::uint32_t* it = comps.data();
        return traced<A>::make(it);
    } else {
        return (original);  // a callable: passed through by reference
    }
}

template <class R>
using result_of_t = std::remove_cvref_t<R>;

/// Traces `fn` as the function `name` (once per signature) and returns it.
template <class Fn, class... Args>
Function& trace_function(const char* name, std::vector<std::string> params, Fn&& fn,
                         const Args&... args) {
    Module& m = *builder::current().module;
    std::string key = std::string(name) + "(";
    (key_part(key, args), ...);
    // The body's type is part of the signature: two different kernels (e.g. two
    // instantiations of one template) never share a trace even if name and types agree.
    key += ")#" + std::string(typeid(std::remove_cvref_t<Fn>).name());
    if (Function* existing = m.find(key)) {
        if (existing->results.empty() && existing->outputs.empty())
            throw Error("function 'brume_" + std::string(name) +
                        "' calls itself (GLSL has no recursion)");
        return *existing;
    }
    FunctionScope scope(m, name, key, std::move(params));
    // Placeholders are created in parameter order (braced initialisation is sequenced).
    auto holders = std::tuple<decltype(placeholder(scope, args))...>{placeholder(scope, args)...};
    using R = result_of_t<decltype(std::apply(fn, holders))>;
    R r = std::apply(fn, holders);
    std::vector<std::uint32_t> flat;
    result_traits<R>::flatten(r, flat);
    return scope.finish(result_traits<R>::ports(), flat);
}

template <class R, class... Args>
R call_traced(Function& callee, const Args&... args) {
    std::vector<std::uint32_t> flat;
    (
        [&] {
            if constexpr (Traced<Args>) traced<Args>::flatten(args, flat);
        }(),
        ...);
    std::vector<std::uint32_t> res = builder::call(callee, flat);
    const std::uint32_t* it = res.data();
    return result_traits<R>::make(it);
}

}  // namespace detail

/// Calls `fn(args...)` as the GLSL function brume_<name>: traced once per signature, emitted
/// before its callers. Non-traced arguments (callables) are passed through to `fn`; they are
/// part of the signature by their codegen_key() or type. A std::tuple result becomes the
/// return value (first element) and `out` parameters named by the names after the inputs.
template <class Fn, class... Args>
auto function(const char* name, std::vector<std::string> params, Fn&& fn, const Args&... args) {
    Function& callee = detail::trace_function(name, std::move(params), fn, args...);
    using R = detail::result_of_t<decltype(fn(args...))>;
    return detail::call_traced<R>(callee, args...);
}

// ---- External functions, uniforms, inputs ----------------------------------------------------

template <class Sig>
class extern_function;

/// A function the user's shader defines, e.g.
///   extern_function<Float(Vec3)> density("density", {"p"});   // float brume_density(vec3 p);
/// Calling it records a call; the emitted code declares its prototype. Pass it to a kernel as
/// the callable (march's medium, shadow_transmittance's sigma_t, lut_lookup's fetch).
template <class R, class... A>
class extern_function<R(A...)> {
public:
    extern_function(std::string name, std::vector<std::string> param_names)
        : name_(std::move(name)), params_(std::move(param_names)) {
        if (params_.size() != sizeof...(A))
            throw Error("extern_function '" + name_ + "': wrong number of parameter names");
    }

    R operator()(const A&... args) const {
        Module& m = *builder::current().module;
        ExternDecl d;
        d.name = name_;
        Shape shapes[] = {traced<A>::shape()...};
        for (std::size_t k = 0; k < sizeof...(A); ++k)
            d.params.push_back(Port{params_[k], shapes[k]});
        d.result = traced<R>::shape();
        const std::uint32_t ext = m.extern_decl(d);
        std::vector<std::uint32_t> flat;
        (traced<A>::flatten(args, flat), ...);
        std::vector<std::uint32_t> res = builder::call_extern(ext, flat);
        const std::uint32_t* it = res.data();
        return traced<R>::make(it);
    }

    std::string codegen_key() const { return "extern:" + name_; }
    const std::string& name() const { return name_; }
    const std::vector<std::string>& param_names() const { return params_; }

    /// Traces `body` (a generic callable taking A...) as this function's definition, for
    /// modules that must be complete (the SPIR-V kernels' reference media).
    template <class Body>
    void define(Module& m, Body&& body) const;

private:
    std::string name_;
    std::vector<std::string> params_;
};

/// A uniform of the current module (a tweakable parameter that survives into the shader).
/// A described struct becomes one uniform per leaf field, named by leaf_ports.
template <class T>
T uniform(const std::string& name) {
    Module& m = *builder::current().module;
    std::vector<Port> leaves;
    leaf_ports<T>(name, leaves);
    std::vector<std::uint32_t> comps;
    for (const Port& leaf : leaves) {
        const std::uint32_t u = m.uniform(leaf.name, leaf.shape);
        for (std::uint32_t c = 0; c < leaf.shape.width; ++c)
            comps.push_back(builder::make(Op::Uniform, leaf.shape.type, {}, u, c));
    }
    const std::uint32_t* it = comps.data();
    return traced<T>::make(it);
}

/// A texture the shader reads, e.g.
///   codegen::sampler3d density("brume_density");   // uniform highp sampler3D brume_density;
/// `fetch(i, j, k)` is texelFetch(density, ivec3(i, j, k), 0) (exact texels), `sample(s)` is
/// the filtered read at normalised coordinates s (textureLod(density, s, 0.0): LINEAR,
/// CLAMP_TO_EDGE as the runtime binds it), each returning one channel as Float. These are
/// brume::dense_grid_view's members (brume/grid.hpp), so a kernel template written against
/// either (brume::sample_grid_exact, sample_grid_filtered) traces to texture reads. The
/// sampler is declared in the module on first use, so one that no live code reads is never
/// declared; the shader entries record the ones they declare in ShaderInterface::samplers.
/// Throws Error for a name that is not a GLSL identifier (Module::sampler's rules) or
/// components outside 1..4, and for reading a channel it does not have.
template <std::uint32_t Dim>
class sampler {
    static_assert(Dim == 2 || Dim == 3, "codegen::sampler: 2 or 3 dimensions");

public:
    explicit sampler(std::string name, std::uint32_t components = 1)
        : name_(std::move(name)), components_(components) {
        if (!is_glsl_identifier(name_))
            throw Error("sampler name '" + name_ +
                        "' is not a valid GLSL identifier (letters, digits and '_', not starting "
                        "with a digit, no '__', no 'gl_' prefix, not a GLSL keyword or built-in)");
        if (components_ < 1 || components_ > 4)
            throw Error("sampler '" + name_ + "': " + std::to_string(components_) +
                        " components; allowed: 1 to 4");
    }

    /// Channel `component` of texel (i, j, k) (texelFetch at lod 0; x fastest in the data).
    Float fetch(const Int& i, const Int& j, const Int& k, std::uint32_t component = 0) const
        requires(Dim == 3) {
        return read(Op::TexelFetch, {i.node(), j.node(), k.node()}, component);
    }
    Float fetch(const Int& i, const Int& j, std::uint32_t component = 0) const requires(Dim == 2) {
        return read(Op::TexelFetch, {i.node(), j.node()}, component);
    }
    /// Channel `component` filtered at normalised coordinates s (texel i's centre at
    /// (i + ½)/n).
    Float sample(const Vec3& s, std::uint32_t component = 0) const requires(Dim == 3) {
        return read(Op::TextureSample, {s.x.node(), s.y.node(), s.z.node()}, component);
    }
    Float sample(const Vec2& s, std::uint32_t component = 0) const requires(Dim == 2) {
        return read(Op::TextureSample, {s.x.node(), s.y.node()}, component);
    }

    const std::string& name() const { return name_; }
    std::uint32_t components() const { return components_; }
    std::string codegen_key() const { return "sampler:" + name_; }

private:
    Float read(Op op, std::initializer_list<std::uint32_t> coords, std::uint32_t component) const {
        if (component >= components_)
            throw Error("sampler '" + name_ + "': channel " + std::to_string(component) +
                        " read, it has " + std::to_string(components_));
        const std::uint32_t s = builder::current().module->sampler(name_, Dim, components_);
        return Float::from_node(builder::make(op, Type::Float, coords, s, component));
    }
    std::string name_;
    std::uint32_t components_;
};
using sampler2d = sampler<2>;
using sampler3d = sampler<3>;

/// Traces the entry (main) of a shader: its per-invocation inputs and its outputs.
class Entry {
public:
    Entry(Module& m, std::string name);
    ~Entry();
    Entry(const Entry&) = delete;
    Entry& operator=(const Entry&) = delete;

    /// A per-invocation input (in a compute kernel, read from the input buffer). A described
    /// struct is flattened into one input per leaf field, named by leaf_ports
    /// (`scene_camera_eye`, ...), in field order.
    template <class T>
    T input(const std::string& name) {
        std::vector<Port> leaves;
        leaf_ports<T>(name, leaves);
        std::vector<std::uint32_t> comps;
        for (const Port& leaf : leaves) {
            const auto idx = static_cast<std::uint32_t>(fn_->params.size());
            fn_->params.push_back(leaf);
            for (std::uint32_t c = 0; c < leaf.shape.width; ++c)
                comps.push_back(builder::make(Op::Input, leaf.shape.type, {}, idx, c));
        }
        const std::uint32_t* it = comps.data();
        return traced<T>::make(it);
    }

    /// Declares an output (in a compute kernel, written to the output buffer); a described
    /// struct is flattened as for input().
    template <class T>
    void output(const std::string& name, const T& value) {
        leaf_ports<T>(name, fn_->outputs);
        std::vector<std::uint32_t> flat;
        traced<T>::flatten(value, flat);
        fn_->results.insert(fn_->results.end(), flat.begin(), flat.end());
    }

    Function& function() { return *fn_; }
    /// Stops tracing (also done by the destructor).
    Function& finish();

private:
    Module& module_;
    Function* fn_;
    bool open_ = true;
};

template <class R, class... A>
template <class Body>
void extern_function<R(A...)>::define(Module& m, Body&& body) const {
    std::string key = name_ + "(";
    Shape shapes[] = {traced<A>::shape()...};
    for (Shape s : shapes) key += detail::shape_key(s) + ",";
    key += ")#definition";
    if (m.find(key) != nullptr) return;
    detail::FunctionScope scope(m, name_.c_str(), key, {});
    std::size_t k = 0;
    auto make_param = [&](auto tag) {
        using T = typename decltype(tag)::type;
        std::vector<std::uint32_t> comps = scope.param(Port{"", traced<T>::shape()});
        scope.function().params.back().name = params_[k++];
        const std::uint32_t* it = comps.data();
        return traced<T>::make(it);
    };
    auto holders = std::tuple<A...>{make_param(std::type_identity<A>{})...};
    R r = std::apply(body, holders);
    std::vector<std::uint32_t> flat;
    traced<R>::flatten(r, flat);
    Function& f = scope.finish({Port{"", traced<R>::shape()}}, flat);
    f.defines_extern = true;
}

// ---- Traced constants of native values ------------------------------------------------------

/// A native value as traced constants, each float the literal of the shader bit for bit:
/// float or double -> Float (rounded to float once), int -> Int, unsigned -> UInt,
/// bool -> Bool, glm vectors -> Vec2/3/4, and a described struct S<float> (or S<double>) ->
/// S<Float>, field by field (nested structs included).
inline Float traced_constant(float v) { return Float(v); }
inline Float traced_constant(double v) { return Float(v); }
inline Int traced_constant(int v) { return Int(v); }
inline UInt traced_constant(unsigned v) { return UInt(v); }
inline Bool traced_constant(bool v) { return Bool(v); }
template <class T, glm::qualifier Q>
Vec2 traced_constant(const glm::vec<2, T, Q>& v) {
    return Vec2(traced_constant(v.x), traced_constant(v.y));
}
template <class T, glm::qualifier Q>
Vec3 traced_constant(const glm::vec<3, T, Q>& v) {
    return Vec3(traced_constant(v.x), traced_constant(v.y), traced_constant(v.z));
}
template <class T, glm::qualifier Q>
Vec4 traced_constant(const glm::vec<4, T, Q>& v) {
    return Vec4(traced_constant(v.x), traced_constant(v.y), traced_constant(v.z),
                traced_constant(v.w));
}
template <template <class> class S, class N>
requires(std::floating_point<N>&& brume::described<S<N>>&& brume::described<S<Float>>)
    S<Float> traced_constant(const S<N>& v) {
    S<Float> out{};
    constexpr auto src = brume::description<S<N>>().fields;
    constexpr auto dst = brume::description<S<Float>>().fields;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        ((out.*(std::get<I>(dst).member) = traced_constant(v.*(std::get<I>(src).member))), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<decltype(src)>>{});
    return out;
}

}  // namespace brume::codegen

// ---- The customisation point of brume/math.hpp ------------------------------------------------

namespace brume {

template <>
struct scalar_traits<codegen::Float> {
    using bool_type = codegen::Bool;
    using int_type = codegen::Int;
    using uint_type = codegen::UInt;
    using vec2 = codegen::Vec2;
    using vec3 = codegen::Vec3;
    using vec4 = codegen::Vec4;
    static constexpr int mantissa_bits = 24;  // GLSL highp float

    /// Records a structured loop: the body is traced once with placeholder state; the loop
    /// node carries the initial values, the next values and the active flag.
    template <class State, class Body>
    static State loop(int_type count, State state, Body&& body) {
        using ST = codegen::result_traits<State>;
        std::vector<std::uint32_t> init;
        ST::flatten(state, init);
        const std::uint32_t count_node = count.node();
        codegen::builder::open_loop();
        try {
            const std::uint32_t region = codegen::builder::current().region;
            std::vector<std::uint32_t> vars;
            for (std::uint32_t v : init)
                vars.push_back(
                    codegen::builder::loop_var(codegen::builder::current().fn->nodes[v].type));
            const std::uint32_t* it = vars.data();
            State s = ST::make(it);
            int_type i =
                int_type::from_node(codegen::builder::current().fn->regions[region].index_node);
            bool_type active = body(i, s);
            std::vector<std::uint32_t> next;
            ST::flatten(s, next);
            const std::uint32_t active_node = active.node();
            std::vector<std::uint32_t> res =
                codegen::builder::close_loop(count_node, init, next, active_node);
            const std::uint32_t* rit = res.data();
            return ST::make(rit);
        } catch (...) {
            codegen::builder::abandon_loop();
            throw;
        }
    }

    /// Records a conditional: each body is traced once, in its own branch region, on a copy
    /// of the state; the If node carries the condition, the initial values and each branch's
    /// final values. A constant condition (with folding on) traces only the taken body, in
    /// place, as a native `if` would run it.
    template <class State, class Then, class Else>
    static State branch(bool_type cond, State state, Then&& then_body, Else&& else_body) {
        using ST = codegen::result_traits<State>;
        auto& b = codegen::builder::current();
        const std::uint32_t c = cond.node();
        const codegen::Node& cn = b.fn->nodes[c];
        if (cn.op == codegen::Op::Const && b.module->options.fold) {
            if (cn.aux != 0)
                then_body(state);
            else
                else_body(state);
            return state;
        }
        std::vector<std::uint32_t> init, thens, elses;
        ST::flatten(state, init);
        codegen::builder::open_then();
        try {
            State s = state;
            then_body(s);
            ST::flatten(s, thens);
            codegen::builder::open_else();
            State e = state;
            else_body(e);
            ST::flatten(e, elses);
            std::vector<std::uint32_t> res = codegen::builder::close_if(c, init, thens, elses);
            const std::uint32_t* it = res.data();
            return ST::make(it);
        } catch (...) {
            codegen::builder::abandon_branch();
            throw;
        }
    }

    template <std::size_t N>
    static codegen::Float fetch(const constant_table<N>& table, int_type index) {
        auto& m = *codegen::builder::current().module;
        const std::uint32_t t = m.table(table.name, table.values.data(), N);
        const std::uint32_t idx = index.node();
        const codegen::Node nd = codegen::builder::current().fn->nodes[idx];
        if (nd.op == codegen::Op::Const) {
            const auto k = static_cast<std::int32_t>(nd.aux);
            if (k < 0 || static_cast<std::size_t>(k) >= N)
                throw codegen::Error(std::string("fetch from table '") + table.name +
                                     "' out of range");
            if (m.options.fold)
                return codegen::Float(m.tables[t].values[static_cast<std::size_t>(k)]);
        }
        return codegen::Float::from_node(
            codegen::builder::make(codegen::Op::Fetch, codegen::Type::Float, {idx}, t));
    }

    /// A described kernel's boundary (brume/kernel.hpp): brume_<K::name> with the parameter and
    /// output names of K's description.
    template <class K, class Fn, class... Args>
    static auto call_kernel(Fn&& fn, const Args&... args) {
        return codegen::function(K::name, kernel::signature_names<K>(), std::forward<Fn>(fn),
                                 args...);
    }
};

}  // namespace brume
