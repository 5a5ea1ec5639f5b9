// brume/detail/describe.hpp - a light-weight reflection of kernel structs.
//
// A struct template over the scalar type is described once, after its definition, in the
// namespace where it is defined:
//
//   template <class F> struct ray { vec3<F> origin; vec3<F> direction; };
//   BRUME_STRUCT(ray, origin, direction)
//
// The macro defines `brume_describe(const ray<F>*)`, found by argument-dependent lookup, which
// returns the struct's name and, per field, its name and member pointer, in the order given.
// List every field, in declaration order: a tracing scalar type (the code generator) builds a
// value field by field in that order and emits the struct with exactly those fields.
// Generic code uses brume::described<T>, brume::struct_name<T>() and brume::for_each_field.
#pragma once

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace brume {

namespace detail {

/// One described field: its name and the pointer to the member.
template <class T, class M>
struct field_description {
    const char* name;
    M T::*member;
    using type = M;
};

template <class T, class... Fields>
struct struct_description {
    const char* name;
    std::tuple<Fields...> fields;
};

template <class T, class... M>
constexpr auto describe_struct(const char* name, field_description<T, M>... fields) {
    return struct_description<T, field_description<T, M>...>{name, {fields...}};
}

}  // namespace detail

/// True for a struct described with BRUME_STRUCT.
template <class T>
concept described = requires(const T* p) {
    brume_describe(p);
};

/// The description of a described struct: `.name` and `.fields` (a tuple of {name, member}).
template <described T>
constexpr auto description() {
    return brume_describe(static_cast<const T*>(nullptr));
}

/// The struct's name as given to BRUME_STRUCT (without template arguments).
template <described T>
constexpr const char* struct_name() {
    return description<T>().name;
}

/// Number of described fields.
template <described T>
constexpr std::size_t field_count() {
    return std::tuple_size_v<decltype(description<T>().fields)>;
}

/// Calls `fn(name, value.field)` for each described field in order (a reference to the field,
/// const when `value` is const).
template <class T, class Fn>
requires described<std::remove_const_t<T>>
constexpr void for_each_field(T& value, Fn&& fn) {
    std::apply([&](const auto&... f) { (fn(f.name, value.*(f.member)), ...); },
               description<std::remove_const_t<T>>().fields);
}

}  // namespace brume

// ---- The macro -------------------------------------------------------------------------------

#define BRUME_DETAIL_FIELD(f) \
    ::brume::detail::field_description<brume_self, decltype(brume_self::f)> { #f, &brume_self::f }

// Applies BRUME_DETAIL_FIELD to each of up to 16 arguments, comma-separated.
#define BRUME_DETAIL_FE_1(x) BRUME_DETAIL_FIELD(x)
#define BRUME_DETAIL_FE_2(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_1(__VA_ARGS__)
#define BRUME_DETAIL_FE_3(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_2(__VA_ARGS__)
#define BRUME_DETAIL_FE_4(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_3(__VA_ARGS__)
#define BRUME_DETAIL_FE_5(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_4(__VA_ARGS__)
#define BRUME_DETAIL_FE_6(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_5(__VA_ARGS__)
#define BRUME_DETAIL_FE_7(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_6(__VA_ARGS__)
#define BRUME_DETAIL_FE_8(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_7(__VA_ARGS__)
#define BRUME_DETAIL_FE_9(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_8(__VA_ARGS__)
#define BRUME_DETAIL_FE_10(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_9(__VA_ARGS__)
#define BRUME_DETAIL_FE_11(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_10(__VA_ARGS__)
#define BRUME_DETAIL_FE_12(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_11(__VA_ARGS__)
#define BRUME_DETAIL_FE_13(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_12(__VA_ARGS__)
#define BRUME_DETAIL_FE_14(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_13(__VA_ARGS__)
#define BRUME_DETAIL_FE_15(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_14(__VA_ARGS__)
#define BRUME_DETAIL_FE_16(x, ...) BRUME_DETAIL_FIELD(x), BRUME_DETAIL_FE_15(__VA_ARGS__)
#define BRUME_DETAIL_COUNT(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, \
                           n, ...)                                                                \
    n
#define BRUME_DETAIL_CAT2(a, b) a##b
#define BRUME_DETAIL_CAT(a, b) BRUME_DETAIL_CAT2(a, b)
#define BRUME_DETAIL_FIELDS(...)                                                                   \
    BRUME_DETAIL_CAT(BRUME_DETAIL_FE_, BRUME_DETAIL_COUNT(__VA_ARGS__, 16, 15, 14, 13, 12, 11, 10, \
                                                          9, 8, 7, 6, 5, 4, 3, 2, 1))              \
    (__VA_ARGS__)

/// Describes `template <class F> struct Name` (1 to 16 fields); place it after the struct, in
/// its namespace.
#define BRUME_STRUCT(Name, ...)                                                                \
    template <class BrumeScalar>                                                               \
    constexpr auto brume_describe(const Name<BrumeScalar>*) {                                  \
        using brume_self = Name<BrumeScalar>;                                                  \
        return ::brume::detail::describe_struct<brume_self>(#Name,                             \
                                                            BRUME_DETAIL_FIELDS(__VA_ARGS__)); \
    }
