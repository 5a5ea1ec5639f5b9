// ir.cpp - IR containers and the node builder: folding, hash-consing, placement.
#include "brume/codegen/ir.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "brume/codegen/interp.hpp"
#include "scalar_ops.hpp"

namespace brume::codegen {

std::string glsl_type(Type t) {
    switch (t) {
        case Type::Bool:
            return "bool";
        case Type::Int:
            return "int";
        case Type::UInt:
            return "uint";
        case Type::Float:
            return "float";
    }
    return "?";
}

std::string glsl_type(Shape s) {
    if (s.width == 1) return glsl_type(s.type);
    const char* prefix = "";
    switch (s.type) {
        case Type::Bool:
            prefix = "b";
            break;
        case Type::Int:
            prefix = "i";
            break;
        case Type::UInt:
            prefix = "u";
            break;
        case Type::Float:
            prefix = "";
            break;
    }
    return std::string(prefix) + "vec" + std::to_string(int(s.width));
}

const char* op_name(Op op) {
    switch (op) {
        case Op::Neg:
            return "-";
        case Op::Add:
            return "+";
        case Op::Sub:
            return "-";
        case Op::Mul:
            return "*";
        case Op::Div:
            return "/";
        case Op::Mod:
            return "%";
        case Op::Lt:
            return "<";
        case Op::Le:
            return "<=";
        case Op::Gt:
            return ">";
        case Op::Ge:
            return ">=";
        case Op::Eq:
            return "==";
        case Op::Ne:
            return "!=";
        case Op::Not:
            return "!";
        case Op::And:
            return "&&";
        case Op::Or:
            return "||";
        case Op::BitNot:
            return "~";
        case Op::BitAnd:
            return "&";
        case Op::BitOr:
            return "|";
        case Op::BitXor:
            return "^";
        case Op::Shl:
            return "<<";
        case Op::Shr:
            return ">>";
        case Op::Abs:
            return "abs";
        case Op::Sign:
            return "sign";
        case Op::Sqrt:
            return "sqrt";
        case Op::InverseSqrt:
            return "inversesqrt";
        case Op::Exp:
            return "exp";
        case Op::Exp2:
            return "exp2";
        case Op::Log:
            return "log";
        case Op::Log2:
            return "log2";
        case Op::Pow:
            return "pow";
        case Op::Sin:
            return "sin";
        case Op::Cos:
            return "cos";
        case Op::Tan:
            return "tan";
        case Op::Asin:
            return "asin";
        case Op::Acos:
            return "acos";
        case Op::Atan:
            return "atan";
        case Op::Atan2:
            return "atan";
        case Op::Floor:
            return "floor";
        case Op::Ceil:
            return "ceil";
        case Op::Fract:
            return "fract";
        case Op::Min:
            return "min";
        case Op::Max:
            return "max";
        case Op::Clamp:
            return "clamp";
        case Op::Mix:
            return "mix";
        case Op::Step:
            return "step";
        case Op::IsNan:
            return "isnan";
        case Op::IsInf:
            return "isinf";
        case Op::TexelFetch:
            return "texelFetch";
        case Op::TextureSample:
            return "textureLod";
        default:
            return "";
    }
}

int op_arity(Op op) {
    switch (op) {
        case Op::Const:
        case Op::Param:
        case Op::Uniform:
        case Op::Input:
        case Op::LoopIndex:
        case Op::LoopVar:
            return 0;
        case Op::Loop:
        case Op::If:
        case Op::Call:
        case Op::Extern:
        case Op::TexelFetch:
        case Op::TextureSample:
            return -1;
        case Op::LoopResult:
        case Op::IfResult:
        case Op::Result:
        case Op::Fetch:
        case Op::Neg:
        case Op::Not:
        case Op::BitNot:
        case Op::Convert:
            return 1;
        case Op::Select:
        case Op::Clamp:
        case Op::Mix:
            return 3;
        case Op::Abs:
        case Op::Sign:
        case Op::Sqrt:
        case Op::InverseSqrt:
        case Op::Exp:
        case Op::Exp2:
        case Op::Log:
        case Op::Log2:
        case Op::Sin:
        case Op::Cos:
        case Op::Tan:
        case Op::Asin:
        case Op::Acos:
        case Op::Atan:
        case Op::Floor:
        case Op::Ceil:
        case Op::Fract:
        case Op::IsNan:
        case Op::IsInf:
            return 1;
        default:
            return 2;
    }
}

std::uint32_t flat_size(const std::vector<Port>& ports) {
    std::uint32_t n = 0;
    for (const Port& p : ports) n += p.width();
    return n;
}

void leaf_ports(const Module& m, const Port& p, const std::string& name, std::vector<Port>& out) {
    if (p.structure == none) {
        out.push_back(Port{name, p.shape});
        return;
    }
    for (const StructField& f : m.structs.at(p.structure).fields)
        leaf_ports(m, Port{f.name, f.shape, f.structure, 0}, name + "_" + f.name, out);
}

std::string glsl_type(const Module& m, const Port& p) {
    if (p.structure == none) return glsl_type(p.shape);
    return "brume_" + m.structs.at(p.structure).name;
}

std::uint32_t Function::flat_outputs() const { return flat_size(outputs); }
std::uint32_t Function::flat_params() const { return flat_size(params); }

// ---- Module --------------------------------------------------------------------------------

namespace {
std::atomic<std::uint32_t> next_uid{1};
}

Function* Module::find(const std::string& key) {
    auto it = by_key_.find(key);
    return it == by_key_.end() ? nullptr : functions[it->second].get();
}

const Function* Module::find_by_name(const std::string& name) const {
    for (std::uint32_t id : order)
        if (functions[id]->name == name) return functions[id].get();
    return nullptr;
}

Function& Module::create(std::string name, std::string key) {
    auto fn = std::make_unique<Function>();
    fn->id = static_cast<std::uint32_t>(functions.size());
    fn->uid = next_uid.fetch_add(1);
    fn->name = std::move(name);
    fn->key = key;
    if (!key.empty()) by_key_.emplace(std::move(key), fn->id);
    by_uid_.emplace(fn->uid, fn->id);
    functions.push_back(std::move(fn));
    return *functions.back();
}

Function* Module::by_uid(std::uint32_t uid) {
    auto it = by_uid_.find(uid);
    return it == by_uid_.end() ? nullptr : functions[it->second].get();
}

std::uint32_t Module::table(const std::string& name, const double* values, std::size_t n) {
    std::vector<float> v(values, values + n);
    for (std::uint32_t k = 0; k < tables.size(); ++k) {
        if (tables[k].name != name) continue;
        if (tables[k].values.size() != v.size() ||
            !std::equal(v.begin(), v.end(), tables[k].values.begin(),
                        [](float a, float b) { return float_bits(a) == float_bits(b); }))
            throw Error("two different constant tables are both named '" + name + "'");
        return k;
    }
    tables.push_back(Table{name, std::move(v)});
    return static_cast<std::uint32_t>(tables.size() - 1);
}

std::uint32_t Module::extern_decl(const ExternDecl& decl) {
    for (std::uint32_t k = 0; k < externs.size(); ++k) {
        if (externs[k].name != decl.name) continue;
        bool same =
            externs[k].result == decl.result && externs[k].params.size() == decl.params.size();
        for (std::size_t i = 0; same && i < decl.params.size(); ++i)
            same = externs[k].params[i].shape == decl.params[i].shape;
        if (!same)
            throw Error("external function 'brume_" + decl.name +
                        "' is declared with two signatures");
        return k;
    }
    externs.push_back(decl);
    return static_cast<std::uint32_t>(externs.size() - 1);
}

std::uint32_t Module::struct_decl(StructDecl decl) {
    decl.types.clear();
    decl.field_offset.clear();
    for (const StructField& f : decl.fields) {
        decl.field_offset.push_back(static_cast<std::uint32_t>(decl.types.size()));
        if (f.structure != none) {
            const StructDecl& inner = structs.at(f.structure);
            decl.types.insert(decl.types.end(), inner.types.begin(), inner.types.end());
        } else {
            decl.types.insert(decl.types.end(), f.shape.width, f.shape.type);
        }
    }
    for (std::uint32_t k = 0; k < structs.size(); ++k) {
        if (structs[k].name != decl.name) continue;
        bool same = structs[k].fields.size() == decl.fields.size();
        for (std::size_t i = 0; same && i < decl.fields.size(); ++i)
            same = structs[k].fields[i].name == decl.fields[i].name &&
                   structs[k].fields[i].shape == decl.fields[i].shape &&
                   structs[k].fields[i].structure == decl.fields[i].structure;
        if (!same)
            throw Error("two different structs are both named '" + decl.name +
                        "' (a GLSL struct has one layout)");
        return k;
    }
    structs.push_back(std::move(decl));
    return static_cast<std::uint32_t>(structs.size() - 1);
}

std::vector<Type> Module::component_types(const Port& p) const {
    if (p.structure != none) return structs.at(p.structure).types;
    return std::vector<Type>(p.shape.width, p.shape.type);
}

std::uint32_t Module::uniform(const std::string& name, Shape shape) {
    for (std::uint32_t k = 0; k < uniforms.size(); ++k) {
        if (uniforms[k].name != name) continue;
        if (!(uniforms[k].shape == shape))
            throw Error("uniform '" + name + "' is declared with two types");
        return k;
    }
    uniforms.push_back(UniformDecl{name, shape});
    return static_cast<std::uint32_t>(uniforms.size() - 1);
}

std::uint32_t Module::sampler(const std::string& name, std::uint32_t dimension,
                              std::uint32_t components) {
    if (!is_glsl_identifier(name))
        throw Error("sampler name '" + name +
                    "' is not a valid GLSL identifier (letters, digits and '_', not starting with "
                    "a digit, no '__', no 'gl_' prefix, not a GLSL keyword or built-in)");
    if (dimension != 2 && dimension != 3)
        throw Error("sampler '" + name + "': dimension " + std::to_string(dimension) +
                    " is not supported; allowed: 2 (sampler2D) or 3 (sampler3D)");
    if (components < 1 || components > 4)
        throw Error("sampler '" + name + "': " + std::to_string(components) +
                    " components; allowed: 1 to 4");
    for (std::uint32_t k = 0; k < samplers.size(); ++k) {
        if (samplers[k].name != name) continue;
        if (samplers[k].dimension != dimension || samplers[k].components != components)
            throw Error("sampler '" + name + "' is declared twice, as " +
                        std::to_string(samplers[k].dimension) + "D with " +
                        std::to_string(samplers[k].components) + " components and as " +
                        std::to_string(dimension) + "D with " + std::to_string(components));
        return k;
    }
    samplers.push_back(SamplerDecl{name, dimension, components});
    return static_cast<std::uint32_t>(samplers.size() - 1);
}

// ---- Builder -------------------------------------------------------------------------------

namespace builder {

namespace {

thread_local std::vector<Frame> frames;

bool is_commutative(Op op) {
    switch (op) {
        case Op::Add:
        case Op::Mul:
        case Op::Eq:
        case Op::Ne:
        case Op::And:
        case Op::Or:
        case Op::BitAnd:
        case Op::BitOr:
        case Op::BitXor:
            return true;
        default:
            return false;
    }
}

bool keyed_by_region(Op op) { return op == Op::LoopIndex || op == Op::LoopVar || op == Op::Loop; }

std::uint64_t mix_hash(std::uint64_t h, std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h * 0xff51afd7ed558ccdULL;
}

std::uint64_t node_hash(Op op, Type type, const std::uint32_t* ops, std::size_t n,
                        std::uint32_t index, std::uint32_t aux, std::uint32_t region) {
    std::uint64_t h =
        mix_hash(static_cast<std::uint64_t>(op) << 8 | static_cast<std::uint64_t>(type), index);
    h = mix_hash(h, aux);
    if (keyed_by_region(op)) h = mix_hash(h, region);
    for (std::size_t k = 0; k < n; ++k) h = mix_hash(h, ops[k]);
    return h;
}

bool same_node(const Function& fn, std::uint32_t id, Op op, Type type, const std::uint32_t* ops,
               std::size_t n, std::uint32_t index, std::uint32_t aux, std::uint32_t region) {
    const Node& m = fn.nodes[id];
    if (m.op != op || m.type != type || m.index != index || m.aux != aux || m.count != n)
        return false;
    if (keyed_by_region(op) && m.region != region) return false;
    return std::equal(ops, ops + n, fn.operands.begin() + m.first);
}

bool is_ancestor_or_self(const Function& fn, std::uint32_t ancestor, std::uint32_t region) {
    const std::uint32_t depth = fn.regions[ancestor].depth;
    while (region != none && fn.regions[region].depth > depth) region = fn.regions[region].parent;
    return region == ancestor;
}

const Node& node(std::uint32_t id) { return current().fn->nodes[id]; }
bool is_const(std::uint32_t id) { return node(id).op == Op::Const; }
std::uint32_t bits(std::uint32_t id) { return node(id).aux; }
bool is_float_const(std::uint32_t id, float v) {
    const Node& n = node(id);
    return n.op == Op::Const && n.type == Type::Float &&
           float_bits(bits_float(n.aux)) == float_bits(v);
}
bool is_int_const(std::uint32_t id, std::int64_t v) {
    const Node& n = node(id);
    if (n.op != Op::Const) return false;
    if (n.type == Type::Int) return static_cast<std::int32_t>(n.aux) == v;
    if (n.type == Type::UInt) return static_cast<std::int64_t>(n.aux) == v;
    return false;
}
bool is_one(std::uint32_t id) { return is_float_const(id, 1.0f) || is_int_const(id, 1); }
bool is_minus_one(std::uint32_t id) {
    return is_float_const(id, -1.0f) || (node(id).type == Type::Int && is_int_const(id, -1));
}
bool is_bool_const(std::uint32_t id, bool v) {
    const Node& n = node(id);
    return n.op == Op::Const && n.type == Type::Bool && (n.aux != 0) == v;
}
/// A float constant with its sign bit set (and not NaN): -c for some c ≥ 0.
bool is_negative_float_const(std::uint32_t id) {
    const Node& n = node(id);
    return n.op == Op::Const && n.type == Type::Float && std::signbit(bits_float(n.aux)) &&
           !std::isnan(bits_float(n.aux));
}

constexpr std::uint32_t not_folded = none;

/// Constant folding and exact identities; returns the replacement node or not_folded.
std::uint32_t fold(Op op, Type type, const std::uint32_t* a, std::size_t n) {
    if (!detail::is_scalar_op(op)) return not_folded;
    // All operands constant: evaluate in the operation's own semantics.
    bool all_const = n > 0;
    for (std::size_t k = 0; k < n; ++k) all_const = all_const && is_const(a[k]);
    if (all_const) {
        std::uint32_t vals[3] = {0, 0, 0};
        for (std::size_t k = 0; k < n; ++k) vals[k] = bits(a[k]);
        const Type at = op == Op::Select ? node(a[1]).type : node(a[0]).type;
        std::uint32_t out = 0;
        if (detail::eval_scalar(op, type, at, vals, out)) return constant(type, out);
        return not_folded;
    }
    const bool is_float = type == Type::Float;
    switch (op) {
        case Op::Neg:
            if (node(a[0]).op == Op::Neg) return current().fn->op(a[0], 0);  // −(−x) = x
            break;
        case Op::Not:
            if (node(a[0]).op == Op::Not) return current().fn->op(a[0], 0);
            break;
        case Op::Mul:
            if (is_one(a[1])) return a[0];  // x·1 = x (exact, also for NaN and ±0)
            if (is_one(a[0])) return a[1];
            if (is_float && is_minus_one(a[1])) return make(Op::Neg, type, {a[0]});
            if (is_float && is_minus_one(a[0])) return make(Op::Neg, type, {a[1]});
            // (−x)·y = −(x·y): round-to-nearest is symmetric, so the sign moves out exactly;
            // it then meets an enclosing + or − and becomes a subtraction.
            if (is_float && node(a[0]).op == Op::Neg)
                return make(Op::Neg, type,
                            {make(Op::Mul, type, {current().fn->op(a[0], 0), a[1]})});
            if (is_float && node(a[1]).op == Op::Neg)
                return make(Op::Neg, type,
                            {make(Op::Mul, type, {a[0], current().fn->op(a[1], 0)})});
            break;
        case Op::Div:
            if (is_one(a[1])) return a[0];
            if (is_float && is_minus_one(a[1])) return make(Op::Neg, type, {a[0]});
            if (is_float && node(a[0]).op == Op::Neg)
                return make(Op::Neg, type,
                            {make(Op::Div, type, {current().fn->op(a[0], 0), a[1]})});
            if (is_float && node(a[1]).op == Op::Neg)
                return make(Op::Neg, type,
                            {make(Op::Div, type, {a[0], current().fn->op(a[1], 0)})});
            break;
        case Op::Add:
            if (is_float) {
                // x + (−y) = x − y exactly (IEEE subtraction is addition of the negation).
                if (is_negative_float_const(a[1]))
                    return make(Op::Sub, type, {a[0], constant_float(-bits_float(bits(a[1])))});
                if (node(a[1]).op == Op::Neg)
                    return make(Op::Sub, type, {a[0], current().fn->op(a[1], 0)});
                if (node(a[0]).op == Op::Neg)
                    return make(Op::Sub, type, {a[1], current().fn->op(a[0], 0)});
            }
            if (!is_float && is_int_const(a[1], 0)) return a[0];
            if (!is_float && is_int_const(a[0], 0)) return a[1];
            break;
        case Op::Sub:
            if (is_float) {
                if (is_negative_float_const(a[1]))
                    return make(Op::Add, type, {a[0], constant_float(-bits_float(bits(a[1])))});
                if (node(a[1]).op == Op::Neg)
                    return make(Op::Add, type, {a[0], current().fn->op(a[1], 0)});
                if (is_float_const(a[1], 0.0f)) return a[0];  // x − (+0) = x
            } else if (is_int_const(a[1], 0)) {
                return a[0];
            }
            break;
        case Op::And:
            if (is_bool_const(a[0], true)) return a[1];
            if (is_bool_const(a[1], true)) return a[0];
            if (is_bool_const(a[0], false) || is_bool_const(a[1], false))
                return constant_bool(false);
            if (a[0] == a[1]) return a[0];
            break;
        case Op::Or:
            if (is_bool_const(a[0], false)) return a[1];
            if (is_bool_const(a[1], false)) return a[0];
            if (is_bool_const(a[0], true) || is_bool_const(a[1], true)) return constant_bool(true);
            if (a[0] == a[1]) return a[0];
            break;
        case Op::Select:
            if (is_bool_const(a[0], true)) return a[1];
            if (is_bool_const(a[0], false)) return a[2];
            if (a[1] == a[2]) return a[1];
            if (node(a[0]).op == Op::Not)
                return make(Op::Select, type, {current().fn->op(a[0], 0), a[2], a[1]});
            if (type == Type::Bool && is_bool_const(a[1], true) && is_bool_const(a[2], false))
                return a[0];
            break;
        case Op::Min:
        case Op::Max:
            if (a[0] == a[1]) return a[0];
            // max(max(x, c), c) = max(x, c), and likewise for min (idempotent in either slot).
            if (node(a[0]).op == op && current().fn->op(a[0], 1) == a[1]) return a[0];
            break;
        case Op::Lt:
        case Op::Le:
        case Op::Gt:
        case Op::Ge: {
            // A loop counter runs over [0, count): compare it with a constant bound below 0.
            if (node(a[0]).op == Op::LoopIndex && is_const(a[1]) && node(a[1]).type == Type::Int) {
                const std::int32_t c = static_cast<std::int32_t>(bits(a[1]));
                if (op == Op::Ge && c <= 0) return constant_bool(true);
                if (op == Op::Gt && c < 0) return constant_bool(true);
                if (op == Op::Lt && c <= 0) return constant_bool(false);
                if (op == Op::Le && c < 0) return constant_bool(false);
            }
            break;
        }
        default:
            break;
    }
    return not_folded;
}

std::uint32_t push_node(Function& fn, Op op, Type type, const std::uint32_t* ops, std::size_t n,
                        std::uint32_t index, std::uint32_t aux, std::uint32_t region,
                        std::uint64_t hash, bool hashed) {
    Node nd;
    nd.op = op;
    nd.type = type;
    nd.region = region;
    nd.first = static_cast<std::uint32_t>(fn.operands.size());
    nd.count = static_cast<std::uint32_t>(n);
    nd.index = index;
    nd.aux = aux;
    fn.operands.insert(fn.operands.end(), ops, ops + n);
    const auto id = static_cast<std::uint32_t>(fn.nodes.size());
    fn.nodes.push_back(nd);
    if (hashed) fn.cse.emplace(hash, id);
    return id;
}

std::uint32_t make_impl(Op op, Type type, const std::uint32_t* ops, std::size_t n,
                        std::uint32_t index, std::uint32_t aux) {
    Frame& f = current();
    Function& fn = *f.fn;
    const int arity = op_arity(op);
    if (arity >= 0 && static_cast<std::size_t>(arity) != n)
        throw Error(std::string("internal: wrong operand count for op '") + op_name(op) + "'");
    // Operands must be visible here: in this region or an enclosing one.
    std::uint32_t region = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (ops[k] >= fn.nodes.size()) throw Error("internal: operand out of range");
        const std::uint32_t r = fn.nodes[ops[k]].region;
        if (!is_ancestor_or_self(fn, r, f.region))
            throw Error("function 'brume_" + fn.name +
                        "': a value computed inside a loop body or a conditional branch is used "
                        "outside it; carry it in the loop's or the if_stmt's state instead");
        if (fn.regions[r].depth > fn.regions[region].depth) region = r;
    }
    if (op == Op::LoopIndex || op == Op::LoopVar) region = f.region;
    // Never above the innermost enclosing branch: skipped work stays skipped. Leaves
    // (constants, parameters, uniforms, inputs) cost nothing and stay where they are.
    const bool leaf = op == Op::Const || op == Op::Param || op == Op::Uniform || op == Op::Input;
    if (!leaf) {
        const std::uint32_t fl = fn.regions[f.region].floor;
        if (fn.regions[fl].depth > fn.regions[region].depth) region = fl;
    }

    Module& m = *f.module;
    if (m.options.fold) {
        const std::uint32_t folded = fold(op, type, ops, n);
        if (folded != not_folded) return folded;
    }
    const bool hashed = m.options.cse || op == Op::Const || op == Op::Param || op == Op::Uniform ||
                        op == Op::Input || op == Op::LoopIndex || op == Op::LoopVar ||
                        op == Op::Result || op == Op::LoopResult || op == Op::IfResult;
    const std::uint64_t hash = node_hash(op, type, ops, n, index, aux, region);
    if (hashed) {
        // Only a node visible here is reused: one inside another branch (or a branch that
        // is closed) is not, even if equal.
        auto visible = [&](std::uint32_t id) {
            return is_ancestor_or_self(fn, fn.nodes[id].region, f.region);
        };
        auto range = fn.cse.equal_range(hash);
        for (auto it = range.first; it != range.second; ++it)
            if (same_node(fn, it->second, op, type, ops, n, index, aux, region) &&
                visible(it->second))
                return it->second;
        if (m.options.cse && n == 2 && is_commutative(op)) {
            const std::uint32_t swapped[2] = {ops[1], ops[0]};
            const std::uint64_t h2 = node_hash(op, type, swapped, 2, index, aux, region);
            auto r2 = fn.cse.equal_range(h2);
            for (auto it = r2.first; it != r2.second; ++it)
                if (same_node(fn, it->second, op, type, swapped, 2, index, aux, region) &&
                    visible(it->second))
                    return it->second;
        }
    }
    return push_node(fn, op, type, ops, n, index, aux, region, hash, hashed);
}

}  // namespace

Frame& current() {
    if (frames.empty())
        throw Error(
            "a symbolic value was used while nothing is being traced (create a codegen::Entry or "
            "trace through codegen::Module)");
    return frames.back();
}
bool active() { return !frames.empty(); }
void push(Frame f) { frames.push_back(f); }
void pop() { frames.pop_back(); }

Ref ref(std::uint32_t node) { return Ref{current().fn->uid, node}; }

std::uint32_t resolve(Ref r) {
    Frame& f = current();
    if (!r.valid())
        throw Error("a symbolic value was used before it was assigned (default-constructed)");
    if (r.fn == f.fn->uid) return r.node;
    Function* other = f.module->by_uid(r.fn);
    if (other == nullptr) throw Error("a symbolic value from another module was used");
    const Node nd = other->nodes[r.node];
    if (nd.op == Op::Const) return constant(nd.type, nd.aux);
    if (nd.op == Op::Uniform) return make(Op::Uniform, nd.type, {}, nd.index, nd.aux);
    throw Error("a value traced in function 'brume_" + other->name + "' is used inside 'brume_" +
                f.fn->name +
                "'; pass it as an argument (only constants and uniforms may be captured)");
}

std::uint32_t make(Op op, Type type, std::initializer_list<std::uint32_t> operands,
                   std::uint32_t index, std::uint32_t aux) {
    return make_impl(op, type, operands.begin(), operands.size(), index, aux);
}

std::uint32_t make_n(Op op, Type type, const std::vector<std::uint32_t>& operands,
                     std::uint32_t index, std::uint32_t aux) {
    return make_impl(op, type, operands.data(), operands.size(), index, aux);
}

std::uint32_t constant(Type type, std::uint32_t b) {
    if (type == Type::Bool) b = b != 0 ? 1u : 0u;
    return make_impl(Op::Const, type, nullptr, 0, 0, b);
}
std::uint32_t constant_float(float v) { return constant(Type::Float, float_bits(v)); }
std::uint32_t constant_int(std::int32_t v) {
    return constant(Type::Int, static_cast<std::uint32_t>(v));
}
std::uint32_t constant_uint(std::uint32_t v) { return constant(Type::UInt, v); }
std::uint32_t constant_bool(bool v) { return constant(Type::Bool, v ? 1u : 0u); }

std::uint32_t open_loop() {
    Frame& f = current();
    Function& fn = *f.fn;
    Region r;
    r.kind = RegionKind::Loop;
    r.parent = f.region;
    r.depth = fn.regions[f.region].depth + 1;
    r.floor = fn.regions[f.region].floor;
    fn.regions.push_back(r);
    f.region = static_cast<std::uint32_t>(fn.regions.size() - 1);
    const std::uint32_t idx = make(Op::LoopIndex, Type::Int, {});
    fn.regions[f.region].index_node = idx;
    return f.region;
}

std::uint32_t loop_var(Type type) {
    Frame& f = current();
    Function& fn = *f.fn;
    auto k = static_cast<std::uint32_t>(fn.regions[f.region].vars.size());
    const std::uint32_t v = make(Op::LoopVar, type, {}, k);
    fn.regions[f.region].vars.push_back(v);
    return v;
}

void abandon_loop() {
    Frame& f = current();
    f.region = f.fn->regions[f.region].parent;
}

namespace {
std::uint32_t open_branch_region(RegionKind kind, std::uint32_t parent, std::uint32_t sibling) {
    Frame& f = current();
    Function& fn = *f.fn;
    Region r;
    r.kind = kind;
    r.parent = parent;
    r.depth = fn.regions[parent].depth + 1;
    r.sibling = sibling;
    const auto id = static_cast<std::uint32_t>(fn.regions.size());
    r.floor = id;
    fn.regions.push_back(r);
    f.region = id;
    return id;
}
}  // namespace

std::uint32_t open_then() { return open_branch_region(RegionKind::Then, current().region, none); }

std::uint32_t open_else() {
    Frame& f = current();
    const Region& then = f.fn->regions[f.region];
    if (then.kind != RegionKind::Then) throw Error("internal: open_else outside a then branch");
    return open_branch_region(RegionKind::Else, then.parent, f.region);
}

void abandon_branch() {
    Frame& f = current();
    f.region = f.fn->regions[f.region].parent;
}

std::vector<std::uint32_t> close_if(std::uint32_t cond, const std::vector<std::uint32_t>& inits,
                                    const std::vector<std::uint32_t>& thens,
                                    const std::vector<std::uint32_t>& elses) {
    Frame& f = current();
    Function& fn = *f.fn;
    const std::uint32_t else_region = f.region;
    const Region& er = fn.regions[else_region];
    if (er.kind != RegionKind::Else || er.branch != none)
        throw Error("internal: close_if without an open else branch");
    const std::uint32_t then_region = er.sibling;
    if (inits.size() != thens.size() || inits.size() != elses.size())
        throw Error("internal: if_stmt state size mismatch");
    for (std::uint32_t v : thens)
        if (!is_ancestor_or_self(fn, fn.nodes[v].region, then_region))
            throw Error("function 'brume_" + fn.name +
                        "': an if_stmt's then branch leaves its state holding a value from "
                        "another branch or loop");
    for (std::uint32_t v : elses)
        if (!is_ancestor_or_self(fn, fn.nodes[v].region, else_region))
            throw Error("function 'brume_" + fn.name +
                        "': an if_stmt's else branch leaves its state holding a value from "
                        "another branch or loop");
    f.region = er.parent;
    for (std::uint32_t v : inits)
        if (!is_ancestor_or_self(fn, fn.nodes[v].region, f.region))
            throw Error("internal: if_stmt initial value is not visible where it is built");
    if (!is_ancestor_or_self(fn, fn.nodes[cond].region, f.region))
        throw Error("internal: if_stmt condition is not visible where it is built");

    // A variable both branches leave equal needs no branch: it is that value (an initial
    // value or a node from outside, the only ones both branches can see).
    const bool fold = f.module->options.fold;
    std::vector<bool> same(inits.size());
    bool all_same = true;
    for (std::size_t k = 0; k < inits.size(); ++k) {
        same[k] = thens[k] == elses[k];
        all_same = all_same && same[k];
    }
    if (fold && all_same) return thens;

    std::vector<std::uint32_t> ops;
    ops.reserve(1 + 3 * inits.size());
    ops.push_back(cond);
    ops.insert(ops.end(), inits.begin(), inits.end());
    ops.insert(ops.end(), thens.begin(), thens.end());
    ops.insert(ops.end(), elses.begin(), elses.end());
    const std::uint32_t node = push_node(fn, Op::If, Type::Bool, ops.data(), ops.size(),
                                         then_region, else_region, f.region, 0, false);
    fn.regions[then_region].branch = node;
    fn.regions[else_region].branch = node;
    std::vector<std::uint32_t> results(inits.size());
    for (std::size_t k = 0; k < inits.size(); ++k)
        results[k] = fold && same[k] ? thens[k]
                                     : make(Op::IfResult, fn.nodes[inits[k]].type, {node},
                                            static_cast<std::uint32_t>(k));
    return results;
}

std::vector<std::uint32_t> close_loop(std::uint32_t count, const std::vector<std::uint32_t>& inits,
                                      const std::vector<std::uint32_t>& nexts,
                                      std::uint32_t active_flag) {
    Frame& f = current();
    Function& fn = *f.fn;
    const std::uint32_t body = f.region;
    const Region& reg = fn.regions[body];
    if (reg.loop != none || reg.parent == none)
        throw Error("internal: close_loop without an open loop");
    if (inits.size() != reg.vars.size() || nexts.size() != reg.vars.size())
        throw Error("internal: loop state size mismatch");
    for (std::uint32_t v : nexts)
        if (!is_ancestor_or_self(fn, fn.nodes[v].region, body))
            throw Error("function 'brume_" + fn.name +
                        "': a loop's next state uses a value from another loop");
    if (!is_ancestor_or_self(fn, fn.nodes[active_flag].region, body))
        throw Error("function 'brume_" + fn.name +
                    "': a loop's active flag uses a value from another loop");
    f.region = reg.parent;
    for (std::uint32_t v : inits)
        if (!is_ancestor_or_self(fn, fn.nodes[v].region, f.region))
            throw Error("internal: loop initial value is not visible where the loop is built");
    if (!is_ancestor_or_self(fn, fn.nodes[count].region, f.region))
        throw Error("internal: loop count is not visible where the loop is built");

    const bool fold = f.module->options.fold;
    std::vector<bool> invariant(nexts.size());
    bool all_invariant = true;
    for (std::size_t k = 0; k < nexts.size(); ++k) {
        invariant[k] = nexts[k] == reg.vars[k];
        all_invariant = all_invariant && invariant[k];
    }
    const Node& cn = fn.nodes[count];
    if (fold && (all_invariant || (cn.op == Op::Const && static_cast<std::int32_t>(cn.aux) <= 0)))
        return inits;

    std::vector<std::uint32_t> ops;
    ops.reserve(2 + 2 * inits.size());
    ops.push_back(count);
    ops.insert(ops.end(), inits.begin(), inits.end());
    ops.insert(ops.end(), nexts.begin(), nexts.end());
    ops.push_back(active_flag);
    const std::uint32_t loop =
        push_node(fn, Op::Loop, Type::Bool, ops.data(), ops.size(), body, 0, f.region, 0, false);
    fn.regions[body].loop = loop;
    std::vector<std::uint32_t> results(nexts.size());
    for (std::size_t k = 0; k < nexts.size(); ++k) {
        results[k] = fold && invariant[k] ? inits[k]
                                          : make(Op::LoopResult, fn.nodes[inits[k]].type, {loop},
                                                 static_cast<std::uint32_t>(k));
    }
    return results;
}

namespace {
std::vector<Type> flat_types(const Module& m, const std::vector<Port>& ports) {
    std::vector<Type> t;
    for (const Port& p : ports)
        for (Type c : m.component_types(p)) t.push_back(c);
    return t;
}
}  // namespace

namespace {
/// No external calls, uniforms or textures, here or in any callee: evaluable at trace time.
bool self_contained(const Module& m, const Function& fn) {
    for (const Node& n : fn.nodes) {
        if (n.op == Op::Extern || n.op == Op::Uniform || n.op == Op::Input ||
            n.op == Op::TexelFetch || n.op == Op::TextureSample)
            return false;
        if (n.op == Op::Call && !self_contained(m, *m.functions[n.index])) return false;
    }
    return true;
}
}  // namespace

std::vector<std::uint32_t> call(Function& callee, const std::vector<std::uint32_t>& args) {
    Frame& f = current();
    if (args.size() != callee.flat_params())
        throw Error("internal: call of 'brume_" + callee.name + "' with wrong arity");
    const std::vector<Type> out_types = flat_types(*f.module, callee.outputs);
    std::vector<std::uint32_t> results(out_types.size());
    if (f.module->options.fold && f.module->options.fold_calls) {
        bool all_const = true;
        for (std::uint32_t r : callee.results)
            all_const = all_const && callee.nodes[r].op == Op::Const;
        if (all_const) {
            for (std::size_t k = 0; k < results.size(); ++k)
                results[k] = constant(callee.nodes[callee.results[k]].type,
                                      callee.nodes[callee.results[k]].aux);
            return results;
        }
        // Constant arguments and a self-contained callee: evaluate the call now, in float,
        // with the interpreter (the semantics folding uses everywhere else).
        bool const_args = true;
        for (std::uint32_t a : args)
            const_args = const_args && current().fn->nodes[a].op == Op::Const;
        if (const_args && self_contained(*f.module, callee)) {
            std::vector<std::uint32_t> bits;
            for (std::uint32_t a : args) bits.push_back(current().fn->nodes[a].aux);
            Interpreter interp(*f.module);
            interp.budget = 1u << 22;
            std::vector<std::uint32_t> values;
            try {
                values = interp.run(callee, bits);
            } catch (const Error&) {
                values.clear();  // too long to evaluate now: keep the call
            }
            if (values.size() == results.size()) {
                for (std::size_t k = 0; k < results.size(); ++k)
                    results[k] = constant(out_types[k], values[k]);
                return results;
            }
        }
    }
    const std::uint32_t c =
        make_n(Op::Call, out_types.empty() ? Type::Float : out_types[0], args, callee.id);
    for (std::size_t k = 0; k < results.size(); ++k)
        results[k] = make(Op::Result, out_types[k], {c}, static_cast<std::uint32_t>(k));
    return results;
}

std::vector<std::uint32_t> call_extern(std::uint32_t ext, const std::vector<std::uint32_t>& args) {
    Frame& f = current();
    const ExternDecl& d = f.module->externs[ext];
    if (args.size() != flat_size(d.params))
        throw Error("internal: call of 'brume_" + d.name + "' with wrong arity");
    const std::uint32_t c = make_n(Op::Extern, d.result.type, args, ext);
    std::vector<std::uint32_t> results(d.result.width);
    for (std::uint32_t k = 0; k < d.result.width; ++k)
        results[k] = make(Op::Result, d.result.type, {c}, k);
    return results;
}

}  // namespace builder

}  // namespace brume::codegen
