// brume/codegen/passes.hpp - analyses and passes that run on finished functions.
//
// Folding and hash-consing happen while nodes are built (ir.hpp); what remains is dead-code
// elimination: a node is live when a result depends on it. Loops are handled per variable: a
// loop-carried variable is live when its result is used after the loop or its value is read
// inside the body by a live node; a live loop keeps its count and active flag, and its dead
// variables are neither declared nor updated. Conditionals likewise: a state variable of an
// if_stmt is live when its result is used; then its initial value and both branches' final
// values are live, and a live conditional keeps its condition.
#pragma once

#include <cstdint>
#include <vector>

#include "ir.hpp"

namespace brume::codegen {

struct Liveness {
    std::vector<bool> node;                   ///< per node
    std::vector<std::vector<bool>> loop_var;  ///< per region, per loop-carried variable
    std::vector<std::vector<bool>> if_var;    ///< per then region, per if_stmt state variable
    std::size_t live_count() const;
};

/// Dead-code elimination: marks what the function's results depend on.
Liveness dead_code(const Function& fn);

/// Functions reachable from `roots` through live calls, in module order (callees first).
std::vector<std::uint32_t> reachable_functions(const Module& m,
                                               const std::vector<std::uint32_t>& roots);

/// Tables, externs, uniforms and samplers that the given functions use (live nodes only), in
/// first-use order; `filtered` lists the samplers read with TextureSample.
struct Uses {
    std::vector<std::uint32_t> tables;
    std::vector<std::uint32_t> externs;
    std::vector<std::uint32_t> uniforms;
    std::vector<std::uint32_t> samplers;
    std::vector<std::uint32_t> filtered;
};
Uses module_uses(const Module& m, const std::vector<std::uint32_t>& functions);

/// Counts of live nodes by op, for tests and statistics.
std::size_t count_live(const Function& fn, Op op);

}  // namespace brume::codegen
