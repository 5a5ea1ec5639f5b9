// passes.cpp - dead-code elimination and reachability.
#include "brume/codegen/passes.hpp"

#include <algorithm>
#include <set>

namespace brume::codegen {

std::size_t Liveness::live_count() const {
    return static_cast<std::size_t>(std::count(node.begin(), node.end(), true));
}

Liveness dead_code(const Function& fn) {
    Liveness lv;
    lv.node.assign(fn.nodes.size(), false);
    lv.loop_var.resize(fn.regions.size());
    lv.if_var.resize(fn.regions.size());
    for (std::size_t r = 0; r < fn.regions.size(); ++r) {
        lv.loop_var[r].assign(fn.regions[r].vars.size(), false);
        const Region& reg = fn.regions[r];
        if (reg.kind == RegionKind::Then && reg.branch != none)
            lv.if_var[r].assign((fn.nodes[reg.branch].count - 1) / 3, false);
    }

    std::vector<std::uint32_t> work(fn.results.begin(), fn.results.end());
    auto mark_var = [&](std::uint32_t region, std::uint32_t k) {
        const Region& reg = fn.regions[region];
        if (reg.loop == none || lv.loop_var[region][k]) return;
        lv.loop_var[region][k] = true;
        const auto nvars = static_cast<std::uint32_t>(reg.vars.size());
        work.push_back(reg.loop);
        work.push_back(fn.op(reg.loop, 1 + k));          // initial value
        work.push_back(fn.op(reg.loop, 1 + nvars + k));  // next value
        work.push_back(reg.vars[k]);
    };
    auto mark_if_var = [&](std::uint32_t branch, std::uint32_t k) {
        const Node& b = fn.nodes[branch];
        auto&& live = lv.if_var[b.index][k];
        if (live) return;
        live = true;
        const std::uint32_t nvars = (b.count - 1) / 3;
        work.push_back(branch);
        // The initial value is live only through a branch that leaves it unchanged.
        work.push_back(fn.op(branch, 1 + nvars + k));      // then
        work.push_back(fn.op(branch, 1 + 2 * nvars + k));  // else
    };
    while (!work.empty()) {
        const std::uint32_t n = work.back();
        work.pop_back();
        const Node& nd = fn.nodes[n];
        if (nd.op == Op::LoopVar) mark_var(nd.region, nd.index);
        if (nd.op == Op::LoopResult) mark_var(fn.nodes[fn.op(n, 0)].index, nd.index);
        if (nd.op == Op::IfResult) mark_if_var(fn.op(n, 0), nd.index);
        if (lv.node[n]) continue;
        lv.node[n] = true;
        switch (nd.op) {
            case Op::Loop: {
                const Region& reg = fn.regions[nd.index];
                work.push_back(fn.op(n, 0));  // count
                work.push_back(
                    fn.op(n, 1 + 2 * static_cast<std::uint32_t>(reg.vars.size())));  // active
                work.push_back(reg.index_node);
                break;
            }
            case Op::If:
                work.push_back(fn.op(n, 0));  // condition
                break;
            case Op::LoopVar:
                break;
            default:
                for (std::uint32_t k = 0; k < nd.count; ++k) work.push_back(fn.op(n, k));
        }
    }
    return lv;
}

std::vector<std::uint32_t> reachable_functions(const Module& m,
                                               const std::vector<std::uint32_t>& roots) {
    std::vector<bool> seen(m.functions.size(), false);
    std::vector<std::uint32_t> work(roots.begin(), roots.end());
    while (!work.empty()) {
        const std::uint32_t f = work.back();
        work.pop_back();
        if (seen[f]) continue;
        seen[f] = true;
        const Function& fn = *m.functions[f];
        const Liveness lv = dead_code(fn);
        for (std::uint32_t n = 0; n < fn.nodes.size(); ++n)
            if (lv.node[n] && fn.nodes[n].op == Op::Call) work.push_back(fn.nodes[n].index);
    }
    std::vector<std::uint32_t> out;
    for (std::uint32_t f : m.order)
        if (seen[f]) out.push_back(f);
    // Entries (not in `order`) come last, in the order given.
    for (std::uint32_t f : roots)
        if (m.functions[f]->entry && std::find(out.begin(), out.end(), f) == out.end())
            out.push_back(f);
    return out;
}

Uses module_uses(const Module& m, const std::vector<std::uint32_t>& functions) {
    Uses u;
    std::set<std::uint32_t> tables, externs, uniforms, samplers, filtered;
    for (std::uint32_t f : functions) {
        const Function& fn = *m.functions[f];
        const Liveness lv = dead_code(fn);
        for (std::uint32_t n = 0; n < fn.nodes.size(); ++n) {
            if (!lv.node[n]) continue;
            const Node& nd = fn.nodes[n];
            if (nd.op == Op::Fetch && tables.insert(nd.index).second) u.tables.push_back(nd.index);
            if (nd.op == Op::Extern && externs.insert(nd.index).second)
                u.externs.push_back(nd.index);
            if (nd.op == Op::Uniform && uniforms.insert(nd.index).second)
                u.uniforms.push_back(nd.index);
            if ((nd.op == Op::TexelFetch || nd.op == Op::TextureSample) &&
                samplers.insert(nd.index).second)
                u.samplers.push_back(nd.index);
            if (nd.op == Op::TextureSample && filtered.insert(nd.index).second)
                u.filtered.push_back(nd.index);
        }
    }
    return u;
}

std::size_t count_live(const Function& fn, Op op) {
    const Liveness lv = dead_code(fn);
    std::size_t c = 0;
    for (std::uint32_t n = 0; n < fn.nodes.size(); ++n) c += lv.node[n] && fn.nodes[n].op == op;
    return c;
}

}  // namespace brume::codegen
