// interp.cpp - the IR interpreter (see interp.hpp).
#include "brume/codegen/interp.hpp"

#include <brume/grid.hpp>

#include "brume/codegen/emit.hpp"
#include "scalar_ops.hpp"

namespace brume::codegen {

struct Interpreter::Prepared {
    Liveness lv;
    std::vector<std::vector<std::uint32_t>> region_nodes;
    std::vector<std::uint32_t> param_offset;
};

Interpreter::Interpreter(const Module& m) : m_(m) {}
Interpreter::~Interpreter() = default;

const Interpreter::Prepared& Interpreter::prepare(const Function& fn) {
    if (cache_.size() < m_.functions.size()) cache_.resize(m_.functions.size());
    auto& slot = cache_[fn.id];
    if (!slot) {
        slot = std::make_unique<Prepared>();
        slot->lv = dead_code(fn);
        slot->region_nodes.resize(fn.regions.size());
        for (std::uint32_t n = 0; n < fn.nodes.size(); ++n)
            if (slot->lv.node[n]) slot->region_nodes[fn.nodes[n].region].push_back(n);
        std::uint32_t off = 0;
        for (const Port& p : fn.params) {
            slot->param_offset.push_back(off);
            off += p.width();
        }
    }
    return *slot;
}

std::vector<std::uint32_t> Interpreter::run(const Function& fn,
                                            const std::vector<std::uint32_t>& args) {
    if (args.size() != fn.flat_params())
        throw Error("interpreter: 'brume_" + fn.name + "' takes " +
                    std::to_string(fn.flat_params()) + " values");
    const Prepared& p = prepare(fn);
    std::vector<std::uint32_t> v(fn.nodes.size(), 0);
    CallResults calls;
    eval_region(fn, p, 0, v, args, calls);
    std::vector<std::uint32_t> out;
    for (std::uint32_t r : fn.results) out.push_back(v[r]);
    return out;
}

std::vector<float> Interpreter::run_floats(const Function& fn, const std::vector<float>& args) {
    std::vector<std::uint32_t> a;
    for (float f : args) a.push_back(float_bits(f));
    std::vector<std::uint32_t> r = run(fn, a);
    std::vector<float> out;
    for (std::uint32_t b : r) out.push_back(bits_float(b));
    return out;
}

void Interpreter::eval_region(const Function& fn, const Prepared& p, std::uint32_t region,
                              std::vector<std::uint32_t>& v, const std::vector<std::uint32_t>& args,
                              CallResults& calls) {
    for (std::uint32_t n : p.region_nodes[region]) {
        if (budget != 0 && ++steps_ > budget)
            throw Error("interpreter: evaluation budget exceeded");
        const Node& nd = fn.nodes[n];
        const std::uint32_t* ops = fn.ops(nd);
        switch (nd.op) {
            case Op::Const:
                v[n] = nd.aux;
                break;
            case Op::Param:
            case Op::Input:
                v[n] = args[p.param_offset[nd.index] + nd.aux];
                break;
            case Op::Uniform:
                if (nd.index >= uniforms.size() || nd.aux >= uniforms[nd.index].size())
                    throw Error("interpreter: no value for uniform '" + m_.uniforms[nd.index].name +
                                "'");
                v[n] = uniforms[nd.index][nd.aux];
                break;
            case Op::LoopIndex:
            case Op::LoopVar:
                break;  // set by the loop
            case Op::LoopResult: {
                const Region& reg = fn.regions[fn.nodes[ops[0]].index];
                v[n] = v[reg.vars[nd.index]];
                break;
            }
            case Op::Loop: {
                const Region& reg = fn.regions[nd.index];
                const auto nv = static_cast<std::uint32_t>(reg.vars.size());
                const auto& live = p.lv.loop_var[nd.index];
                const auto count = static_cast<std::int32_t>(v[ops[0]]);
                for (std::uint32_t k = 0; k < nv; ++k) v[reg.vars[k]] = v[ops[1 + k]];
                std::vector<std::uint32_t> next(nv);
                for (std::int32_t i = 0; i < count; ++i) {
                    v[reg.index_node] = static_cast<std::uint32_t>(i);
                    eval_region(fn, p, nd.index, v, args, calls);
                    for (std::uint32_t k = 0; k < nv; ++k)
                        if (live[k]) next[k] = v[ops[1 + nv + k]];
                    for (std::uint32_t k = 0; k < nv; ++k)
                        if (live[k]) v[reg.vars[k]] = next[k];
                    if (v[ops[1 + 2 * nv]] == 0) break;
                }
                break;
            }
            case Op::If: {
                const std::uint32_t nv = (nd.count - 1) / 3;
                const bool taken = v[ops[0]] != 0;
                eval_region(fn, p, taken ? nd.index : nd.aux, v, args, calls);
                const auto& live = p.lv.if_var[nd.index];
                std::vector<std::uint32_t> r(nv, 0);
                for (std::uint32_t k = 0; k < nv; ++k)
                    if (live[k]) r[k] = v[ops[1 + (taken ? nv : 2 * nv) + k]];
                calls[n] = std::move(r);
                break;
            }
            case Op::IfResult:
                v[n] = calls.at(ops[0]).at(nd.index);
                break;
            case Op::Call: {
                const Function& callee = *m_.functions[nd.index];
                std::vector<std::uint32_t> a(ops, ops + nd.count);
                for (auto& x : a) x = v[x];
                std::vector<std::uint32_t> r = run(callee, a);
                calls[n] = std::move(r);
                break;
            }
            case Op::Extern: {
                const ExternDecl& d = m_.externs[nd.index];
                std::vector<std::uint32_t> a(ops, ops + nd.count);
                for (auto& x : a) x = v[x];
                std::vector<std::uint32_t> r(d.result.width, 0);
                if (const Function* def = extern_definition(m_, d.name)) {
                    r = run(*def, a);
                } else if (externs) {
                    externs(d, a.data(), r.data());
                } else {
                    throw Error("interpreter: no implementation of external function 'brume_" +
                                d.name + "'");
                }
                calls[n] = std::move(r);
                break;
            }
            case Op::Result:
                v[n] = calls.at(ops[0]).at(nd.index);
                break;
            case Op::Fetch: {
                const Table& t = m_.tables[nd.index];
                const auto k = static_cast<std::int32_t>(v[ops[0]]);
                v[n] = (k >= 0 && static_cast<std::size_t>(k) < t.values.size())
                           ? float_bits(t.values[k])
                           : 0u;
                break;
            }
            case Op::TexelFetch:
            case Op::TextureSample: {
                const SamplerDecl& d = m_.samplers[nd.index];
                const auto it = textures.find(d.name);
                if (it == textures.end())
                    throw Error("interpreter: no texture data for sampler '" + d.name + "'");
                const Texture& t = it->second;
                const std::size_t comps = d.components;
                if (t.width < 1 || t.height < 1 || t.depth < 1 ||
                    (d.dimension == 2 && t.depth != 1) ||
                    t.texels.size() !=
                        std::size_t(t.width) * std::size_t(t.height) * std::size_t(t.depth) * comps)
                    throw Error("interpreter: the texture data of sampler '" + d.name +
                                "' does not hold width x height x depth texels of " +
                                std::to_string(comps) + " floats");
                if (nd.op == Op::TexelFetch) {
                    int c[3] = {0, 0, 0};
                    for (std::uint32_t k = 0; k < nd.count; ++k)
                        c[k] = static_cast<std::int32_t>(v[ops[k]]);
                    if (c[0] < 0 || c[0] >= t.width || c[1] < 0 || c[1] >= t.height || c[2] < 0 ||
                        c[2] >= t.depth)
                        throw Error("interpreter: texelFetch of sampler '" + d.name +
                                    "' out of range at (" + std::to_string(c[0]) + ", " +
                                    std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")");
                    const std::size_t at =
                        std::size_t(c[0]) +
                        std::size_t(t.width) *
                            (std::size_t(c[1]) + std::size_t(t.height) * std::size_t(c[2]));
                    v[n] = float_bits(t.texels[at * comps + nd.aux]);
                } else {
                    glm::vec3 s(0.5f);
                    for (std::uint32_t k = 0; k < nd.count; ++k) s[int(k)] = bits_float(v[ops[k]]);
                    const brume::dense_grid_view<float> view{
                        t.texels.data() + nd.aux, t.width, t.height, t.depth, t.subtexel_bits,
                        static_cast<int>(comps)};
                    v[n] = float_bits(view.sample(s));
                }
                break;
            }
            default: {
                std::uint32_t a[3] = {0, 0, 0};
                for (std::uint32_t k = 0; k < nd.count && k < 3; ++k) a[k] = v[ops[k]];
                const Type at = nd.op == Op::Select ? fn.nodes[ops[1]].type : fn.nodes[ops[0]].type;
                detail::eval_scalar(nd.op, nd.type, at, a, v[n]);
            }
        }
    }
}

}  // namespace brume::codegen
