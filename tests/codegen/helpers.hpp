// helpers.hpp - tracing small test kernels for the codegen tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/interp.hpp"
#include "brume/codegen/passes.hpp"
#include "brume/codegen/symbolic.hpp"

namespace codegen_test {

using namespace brume::codegen;

template <class R>
void put(Entry& e, const R& r) {
    e.output("result", r);
}
template <class... Ts>
void put(Entry& e, const std::tuple<Ts...>& t) {
    int k = 0;
    std::apply(
        [&](const auto&... v) {
            ((e.output(k == 0 ? "result" : "out" + std::to_string(k), v), ++k), ...);
        },
        t);
}

/// Traces `fn` as the function brume_<name> called from an entry whose inputs have the types
/// Args...; returns the function.
template <class... Args, class Fn, std::size_t... I>
Function& trace_impl(Module& m, const char* name, std::vector<std::string> params, Fn fn,
                     std::index_sequence<I...>) {
    Entry e(m, std::string("test_") + name);
    std::tuple<Args...> in{e.input<Args>("in" + std::to_string(I))...};
    auto r = std::apply([&](const auto&... a) { return function(name, params, fn, a...); }, in);
    put(e, r);
    e.finish();
    const Function* f = nullptr;
    for (std::uint32_t id : m.order)
        if (m.functions[id]->name == name) f = m.functions[id].get();
    REQUIRE(f != nullptr);
    return *m.functions[f->id];
}

template <class... Args, class Fn>
Function& trace(Module& m, const char* name, std::vector<std::string> params, Fn fn) {
    return trace_impl<Args...>(m, name, params, fn, std::index_sequence_for<Args...>{});
}

/// The entry traced most recently (the caller of the function `trace` returns).
inline Function& last_entry(Module& m) {
    for (auto it = m.functions.rbegin(); it != m.functions.rend(); ++it)
        if ((*it)->entry) return **it;
    throw Error("no entry");
}

inline std::size_t count_substr(const std::string& hay, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
    return n;
}

inline bool same_float(float a, float b) {
    if (a != a && b != b) return true;  // any NaN equals any NaN
    std::uint32_t x, y;
    std::memcpy(&x, &a, 4);
    std::memcpy(&y, &b, 4);
    return x == y;
}

}  // namespace codegen_test
