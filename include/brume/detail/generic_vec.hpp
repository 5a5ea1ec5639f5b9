// brume/detail/generic_vec.hpp - small vectors over any scalar type.
//
// Native kernels use GLM; a scalar type GLM cannot hold (the code generator's symbolic Float,
// a test stand-in) uses these instead through its scalar_traits. vec2, vec3 and vec4 carry the
// same operations, with GLM's (and GLSL's) meaning: component-wise +, −, ×, ÷ between vectors
// and with a scalar on either side, their compound assignments, unary minus, select on a
// scalar condition, min, max, mix with a scalar weight, dot, length and normalize; cross for
// vec3. Every operation is written once for the three sizes (`zip` spells the components), and
// evaluates component x first, then y, z, w, so that traced code records its operations in
// that fixed order.
#pragma once

#include <concepts>
#include <type_traits>

namespace brume::generic {

template <class F>
struct generic_vec2 {
    using component = F;
    static constexpr int size = 2;
    F x, y;
    generic_vec2() : x(F(0)), y(F(0)) {}
    explicit generic_vec2(F s) : x(s), y(s) {}
    generic_vec2(F x_, F y_) : x(x_), y(y_) {}
};

template <class F>
struct generic_vec3 {
    using component = F;
    static constexpr int size = 3;
    F x, y, z;
    generic_vec3() : x(F(0)), y(F(0)), z(F(0)) {}
    explicit generic_vec3(F s) : x(s), y(s), z(s) {}
    generic_vec3(F x_, F y_, F z_) : x(x_), y(y_), z(z_) {}
};

template <class F>
struct generic_vec4 {
    using component = F;
    static constexpr int size = 4;
    F x, y, z, w;
    generic_vec4() : x(F(0)), y(F(0)), z(F(0)), w(F(0)) {}
    explicit generic_vec4(F s) : x(s), y(s), z(s), w(s) {}
    generic_vec4(F x_, F y_, F z_, F w_) : x(x_), y(y_), z(z_), w(w_) {}
};

/// One of the three generic vector types.
template <class V>
concept generic_vector = requires {
    typename V::component;
}
&&(std::same_as<V, generic_vec2<typename V::component>> ||
   std::same_as<V, generic_vec3<typename V::component>> ||
   std::same_as<V, generic_vec4<typename V::component>>);

namespace detail {

/// Component I of a vector, or the scalar itself (a scalar operand is broadcast).
template <int I, class T>
const auto& lane(const T& v) {
    if constexpr (generic_vector<T>) {
        if constexpr (I == 0)
            return v.x;
        else if constexpr (I == 1)
            return v.y;
        else if constexpr (I == 2)
            return v.z;
        else
            return v.w;
    } else {
        return v;
    }
}

/// V{fn(lane 0 of args...), fn(lane 1 of args...), ...}; braced, so evaluated in lane order.
template <generic_vector V, class Fn, class... A>
V zip(Fn&& fn, const A&... args) {
    if constexpr (V::size == 2)
        return V{fn(lane<0>(args)...), fn(lane<1>(args)...)};
    else if constexpr (V::size == 3)
        return V{fn(lane<0>(args)...), fn(lane<1>(args)...), fn(lane<2>(args)...)};
    else
        return V{fn(lane<0>(args)...), fn(lane<1>(args)...), fn(lane<2>(args)...),
                 fn(lane<3>(args)...)};
}

}  // namespace detail

// Component-wise arithmetic, vector-vector and vector-scalar.
#define BRUME_GENERIC_VEC_OP(op)                                                          \
    template <generic_vector V>                                                           \
    V operator op(const V& a, const V& b) {                                               \
        return detail::zip<V>([](const auto& p, const auto& q) { return p op q; }, a, b); \
    }                                                                                     \
    template <generic_vector V>                                                           \
    V operator op(const V& a, const typename V::component& s) {                           \
        return detail::zip<V>([](const auto& p, const auto& q) { return p op q; }, a, s); \
    }                                                                                     \
    template <generic_vector V>                                                           \
    V operator op(const typename V::component& s, const V& a) {                           \
        return detail::zip<V>([](const auto& p, const auto& q) { return p op q; }, s, a); \
    }                                                                                     \
    template <generic_vector V>                                                           \
    V& operator op##=(V& a, const V& b) {                                                 \
        return a = a op b;                                                                \
    }                                                                                     \
    template <generic_vector V>                                                           \
    V& operator op##=(V& a, const typename V::component& s) {                             \
        return a = a op s;                                                                \
    }
BRUME_GENERIC_VEC_OP(+)
BRUME_GENERIC_VEC_OP(-)
BRUME_GENERIC_VEC_OP(*)
BRUME_GENERIC_VEC_OP(/)
#undef BRUME_GENERIC_VEC_OP

template <generic_vector V>
V operator-(const V& a) {
    return detail::zip<V>([](const auto& p) { return -p; }, a);
}

/// Sum of the component products, x first: a.x·b.x + a.y·b.y (+ a.z·b.z (+ a.w·b.w)).
template <generic_vector V>
typename V::component dot(const V& a, const V& b) {
    if constexpr (V::size == 2)
        return a.x * b.x + a.y * b.y;
    else if constexpr (V::size == 3)
        return a.x * b.x + a.y * b.y + a.z * b.z;
    else
        return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

template <class F>
generic_vec3<F> cross(const generic_vec3<F>& a, const generic_vec3<F>& b) {
    return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}

template <generic_vector V>
typename V::component length(const V& a) {
    return sqrt(dot(a, a));
}

template <generic_vector V>
V normalize(const V& a) {
    return a * inversesqrt(dot(a, a));
}

/// Component-wise select on a scalar condition.
template <class B, generic_vector V>
V select(const B& c, const V& a, const V& b) {
    return detail::zip<V>([&c](const auto& p, const auto& q) { return select(c, p, q); }, a, b);
}

template <generic_vector V>
V min(const V& a, const V& b) {
    return detail::zip<V>([](const auto& p, const auto& q) { return min(p, q); }, a, b);
}
template <generic_vector V>
V max(const V& a, const V& b) {
    return detail::zip<V>([](const auto& p, const auto& q) { return max(p, q); }, a, b);
}
template <generic_vector V>
V mix(const V& a, const V& b, const typename V::component& t) {
    return detail::zip<V>([&t](const auto& p, const auto& q) { return mix(p, q, t); }, a, b);
}

}  // namespace brume::generic
