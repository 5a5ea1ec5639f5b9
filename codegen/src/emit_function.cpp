// emit_function.cpp - the function printer: GLSL functions, statements, loops, tables and
// the snippet library (see emit.hpp for the shape of the output).
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/passes.hpp"
#include "emit_detail.hpp"

namespace brume::codegen {

std::string format_float(float v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".eEn") == std::string::npos)
        s += ".0";  // 'n': inf / nan (never emitted as such)
    return s;
}

namespace {

using emit_detail::swizzle_letter;

const std::set<std::string>& reserved_words() {
    // GLSL ES 3.00 §3.7-3.8 and GLSL 4.50 §3.6 keywords and reserved words, plus the names of
    // every built-in function this emitter writes (a parameter must not hide one it calls).
    static const std::set<std::string> words = {
        "attribute", "const", "uniform", "varying", "buffer", "shared", "coherent", "volatile",
        "restrict", "readonly", "writeonly", "atomic_uint", "layout", "centroid", "flat", "smooth",
        "noperspective", "patch", "sample", "break", "continue", "do", "for", "while", "switch",
        "case", "default", "if", "else", "subroutine", "in", "out", "inout", "float", "double",
        "int", "void", "bool", "true", "false", "invariant", "precise", "discard", "return", "mat2",
        "mat3", "mat4", "dmat2", "dmat3", "dmat4", "mat2x2", "mat2x3", "mat2x4", "mat3x2", "mat3x3",
        "mat3x4", "mat4x2", "mat4x3", "mat4x4", "vec2", "vec3", "vec4", "ivec2", "ivec3", "ivec4",
        "bvec2", "bvec3", "bvec4", "dvec2", "dvec3", "dvec4", "uint", "uvec2", "uvec3", "uvec4",
        "lowp", "mediump", "highp", "precision", "sampler1D", "sampler2D", "sampler3D",
        "samplerCube", "sampler2DShadow", "samplerCubeShadow", "sampler2DArray",
        "sampler2DArrayShadow", "isampler2D", "isampler3D", "isamplerCube", "isampler2DArray",
        "usampler2D", "usampler3D", "usamplerCube", "usampler2DArray", "struct", "common",
        "partition", "active", "asm", "class", "union", "enum", "typedef", "template", "this",
        "resource", "goto", "inline", "noinline", "public", "static", "extern", "external",
        "interface", "long", "short", "half", "fixed", "unsigned", "superp", "input", "output",
        "hvec2", "hvec3", "hvec4", "fvec2", "fvec3", "fvec4", "sampler3DRect", "filter", "image1D",
        "image2D", "image3D", "imageCube", "iimage1D", "iimage2D", "iimage3D", "iimageCube",
        "uimage1D", "uimage2D", "uimage3D", "uimageCube", "image1DArray", "image2DArray", "sizeof",
        "cast", "namespace", "using", "row_major", "main",
        // built-ins written by the emitter
        "abs", "sign", "sqrt", "inversesqrt", "exp", "exp2", "log", "log2", "pow", "sin", "cos",
        "tan", "asin", "acos", "atan", "floor", "ceil", "fract", "min", "max", "clamp", "mix",
        "step", "isnan", "isinf", "uintBitsToFloat", "texelFetch", "textureLod", "ivec2"};
    return words;
}

bool valid_identifier(const std::string& s) {
    if (s.empty()) return false;
    if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return s.find("__") == std::string::npos && s.rfind("gl_", 0) != 0;
}

}  // namespace

bool is_glsl_identifier(const std::string& s) {
    return valid_identifier(s) && reserved_words().count(s) == 0;
}

namespace {

/// A kernel-given name made safe for GLSL (kept as is whenever it already is).
std::string sanitize(std::string s) {
    std::string out;
    for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
    while (out.find("__") != std::string::npos) out.replace(out.find("__"), 2, "_");
    if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "p_" + out;
    if (out.rfind("gl_", 0) == 0) out = "p_" + out;
    while (reserved_words().count(out) != 0) out += "_";
    if (!valid_identifier(out)) out = "p_" + out;
    return out;
}

enum Prec : int {
    p_atom = 0,
    p_unary = 1,
    p_mul = 2,
    p_add = 3,
    p_shift = 4,
    p_rel = 5,
    p_eq = 6,
    p_band = 7,
    p_bxor = 8,
    p_bor = 9,
    p_and = 10,
    p_or = 12,
    p_ternary = 13
};

int binary_prec(Op op) {
    switch (op) {
        case Op::Mul:
        case Op::Div:
        case Op::Mod:
            return p_mul;
        case Op::Add:
        case Op::Sub:
            return p_add;
        case Op::Shl:
        case Op::Shr:
            return p_shift;
        case Op::Lt:
        case Op::Le:
        case Op::Gt:
        case Op::Ge:
            return p_rel;
        case Op::Eq:
        case Op::Ne:
            return p_eq;
        case Op::BitAnd:
            return p_band;
        case Op::BitXor:
            return p_bxor;
        case Op::BitOr:
            return p_bor;
        case Op::And:
            return p_and;
        case Op::Or:
            return p_or;
        default:
            return -1;
    }
}

bool is_builtin(Op op) { return op >= Op::Abs && op < Op::Count_; }

struct Expr {
    std::string text;
    int prec = p_atom;
};

std::string paren(const Expr& e, bool need) { return need ? "(" + e.text + ")" : e.text; }

std::string literal_text(Type t, std::uint32_t bits, int& prec) {
    prec = p_atom;
    switch (t) {
        case Type::Bool:
            return bits != 0 ? "true" : "false";
        case Type::Int: {
            const auto v = static_cast<std::int32_t>(bits);
            if (v == std::numeric_limits<std::int32_t>::min()) {
                prec = p_add;
                return "-2147483647 - 1";
            }
            if (v < 0) prec = p_unary;
            return std::to_string(v);
        }
        case Type::UInt:
            return std::to_string(bits) + "u";
        case Type::Float: {
            const float f = bits_float(bits);
            if (!std::isfinite(f)) {
                char buf[40];
                std::snprintf(buf, sizeof buf, "uintBitsToFloat(0x%08Xu)", bits);
                return buf;
            }
            if (std::signbit(f)) prec = p_unary;
            return format_float(f);
        }
    }
    return "?";
}

/// The names of a module's functions as emitted: brume_<name>, suffixed _2, _3 ... where two
/// functions share a name and parameter types.
std::vector<std::string> function_names(const Module& m) {
    std::vector<std::string> names(m.functions.size());
    std::map<std::string, int> seen;
    auto assign = [&](const Function& fn) {
        std::string sig = fn.name + "(";
        for (const Port& p : fn.params) sig += glsl_type(m, p) + ",";
        int& n = seen[sig];
        ++n;
        names[fn.id] = "brume_" + fn.name + (n > 1 ? "_" + std::to_string(n) : "");
    };
    for (std::uint32_t id : m.order) assign(*m.functions[id]);
    for (const auto& fn : m.functions)
        if (names[fn->id].empty()) names[fn->id] = fn->entry ? "main" : "brume_" + fn->name;
    return names;
}

/// An expression used once is written inline up to this length; longer ones get a temporary.
constexpr std::size_t max_inline_chars = 100;

class FnEmitter {
public:
    FnEmitter(const Module& m, const Function& fn, const std::vector<std::string>& fnames)
        : m_(m), fn_(fn), fnames_(fnames), lv_(dead_code(fn)) {
        const std::size_t n = fn.nodes.size();
        uses_.assign(n, 0);
        cross_.assign(n, false);
        force_.assign(n, false);
        result_use_.assign(n, false);
        name_.assign(n, {});
        region_nodes_.resize(fn.regions.size());
        for (std::uint32_t i = 0; i < n; ++i)
            if (lv_.node[i]) region_nodes_[fn.nodes[i].region].push_back(i);
        // Samplers are globals: no parameter, temporary or counter may hide one.
        for (const SamplerDecl& s : m.samplers) taken_.insert(s.name);
        count_uses();
        name_ports();
    }

    const std::string& port_name(std::size_t k) const { return port_names_[k]; }
    const std::string& output_name(std::size_t k) const { return output_names_[k]; }

    /// `float brume_f(float a, out float b)`.
    std::string signature() const {
        std::string s = glsl_type(m_, fn_.outputs.at(0)) + " " + fnames_[fn_.id] + "(";
        for (std::size_t k = 0; k < fn_.params.size(); ++k) {
            if (k) s += ", ";
            s += glsl_type(m_, fn_.params[k]) + " " + port_names_[k];
        }
        for (std::size_t k = 1; k < fn_.outputs.size(); ++k) {
            if (k > 1 || !fn_.params.empty()) s += ", ";
            s += "out " + glsl_type(m_, fn_.outputs[k]) + " " + output_names_[k];
        }
        return s + ")";
    }

    /// The statements of the function body (region 0).
    void statements(std::string& out, int indent) { emit_region(out, 0, indent); }

    /// The expression of output port `k` (vector outputs grouped where possible).
    std::string output_expr(std::size_t k) {
        std::uint32_t off = 0;
        for (std::size_t j = 0; j < k; ++j) off += fn_.outputs[j].width();
        return value_expr(fn_.results.data() + off, fn_.outputs[k]).text;
    }
    /// The expression of flat result component `c` (a scalar).
    std::string result_component(std::uint32_t c) { return expr(fn_.results[c]).text; }

    /// A whole function definition.
    std::string definition() {
        std::string out = signature() + " {\n";
        statements(out, 1);
        for (std::size_t k = 1; k < fn_.outputs.size(); ++k)
            out += "    " + output_names_[k] + " = " + output_expr(k) + ";\n";
        out += "    return " + output_expr(0) + ";\n}\n";
        return out;
    }

private:
    const Module& m_;
    const Function& fn_;
    const std::vector<std::string>& fnames_;
    Liveness lv_;
    std::vector<std::uint32_t> uses_;
    std::vector<bool> cross_;
    std::vector<bool> force_;
    std::vector<bool> result_use_;  // an output of the function
    std::vector<std::string> name_;
    std::vector<std::vector<std::uint32_t>> region_nodes_;
    std::vector<std::string> port_names_, output_names_;
    std::set<std::string> taken_;
    std::vector<std::string> var_name_;  // per region: the counter name
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::string> loop_var_names_;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::string> if_var_names_;  // (If, var)
    int temp_counter_ = 0, var_counter_ = 0;

    const Node& node(std::uint32_t n) const { return fn_.nodes[n]; }
    std::uint32_t op(std::uint32_t n, std::uint32_t k) const { return fn_.op(n, k); }

    void use(std::uint32_t operand, std::uint32_t user_region) {
        ++uses_[operand];
        if (node(operand).region != user_region) cross_[operand] = true;
    }

    bool statement_call(std::uint32_t n) const {
        const Node& nd = node(n);
        if (nd.op == Op::Call)
            return m_.functions[nd.index]->flat_outputs() != 1 ||
                   m_.functions[nd.index]->outputs[0].structure != none;
        if (nd.op == Op::Extern) return m_.externs[nd.index].result.width != 1;
        return false;
    }
    bool is_atom(std::uint32_t n) const {
        switch (node(n).op) {
            case Op::Const:
            case Op::Param:
            case Op::Uniform:
            case Op::Input:
            case Op::LoopIndex:
            case Op::LoopVar:
            case Op::LoopResult:
            case Op::IfResult:
                return true;
            case Op::Result:
                return statement_call(op(n, 0));
            default:
                return false;
        }
    }
    bool inlinable(std::uint32_t n) const {
        return !is_atom(n) && !force_[n] && uses_[n] == 1 && !cross_[n] && node(n).op != Op::Loop &&
               node(n).op != Op::If && !statement_call(n) && node(n).op != Op::Call &&
               node(n).op != Op::Extern;
    }

    void count_uses() {
        for (std::uint32_t n = 0; n < fn_.nodes.size(); ++n) {
            if (!lv_.node[n]) continue;
            const Node& nd = node(n);
            if (nd.op == Op::Loop) {
                const Region& reg = fn_.regions[nd.index];
                const auto nv = static_cast<std::uint32_t>(reg.vars.size());
                use(op(n, 0), nd.region);
                if (!is_atom(op(n, 0))) force_[op(n, 0)] = true;  // evaluated once, before the loop
                for (std::uint32_t k = 0; k < nv; ++k) {
                    if (!lv_.loop_var[nd.index][k]) continue;
                    use(op(n, 1 + k), nd.region);
                    if (op(n, 1 + nv + k) != reg.vars[k]) use(op(n, 1 + nv + k), nd.index);
                }
                use(op(n, 1 + 2 * nv), nd.index);
                continue;
            }
            if (nd.op == Op::If) {
                const std::uint32_t nv = (nd.count - 1) / 3;
                use(op(n, 0), nd.region);
                for (std::uint32_t k = 0; k < nv; ++k) {
                    if (!lv_.if_var[nd.index][k]) continue;
                    const std::uint32_t init = op(n, 1 + k), then = op(n, 1 + nv + k),
                                        els = op(n, 1 + 2 * nv + k);
                    if (then == init || els == init) use(init, nd.region);
                    if (then != init) use(then, nd.index);
                    if (els != init) use(els, nd.aux);
                }
                continue;
            }
            if (nd.op == Op::Result) continue;  // structural: the call is emitted once
            for (std::uint32_t k = 0; k < nd.count; ++k) use(op(n, k), nd.region);
        }
        for (std::uint32_t r : fn_.results) {
            use(r, 0);
            result_use_[r] = true;
        }
    }

    void name_ports() {
        for (const Port& p : fn_.params) {
            port_names_.push_back(claim(sanitize(p.name)));
        }
        output_names_.push_back("");
        for (std::size_t k = 1; k < fn_.outputs.size(); ++k) {
            output_names_.push_back(claim(sanitize(fn_.outputs[k].name)));
        }
    }

    /// `base` if free, else base_, then base_2, base_3, ... (base2, ... after a trailing '_'):
    /// never two underscores in a row, which GLSL ES 3.00 reserves (§3.8; ANGLE, WebGL2's
    /// compiler, refuses them, glslang accepts them).
    std::string claim(const std::string& base) {
        const bool trailing = !base.empty() && base.back() == '_';
        std::string s = base;
        if (taken_.count(s) && !trailing) s = base + "_";
        for (int n = 2; taken_.count(s); ++n) s = base + (trailing ? "" : "_") + std::to_string(n);
        taken_.insert(s);
        return s;
    }

    std::string fresh(const std::string& prefix, int& counter) {
        for (;;) {
            std::string s = prefix + std::to_string(counter++);
            if (!taken_.count(s)) {
                taken_.insert(s);
                return s;
            }
        }
    }
    std::string fresh_counter(std::uint32_t depth) {
        static const char* const letters[] = {"i", "j", "k"};
        return claim(depth >= 1 && depth <= 3 ? letters[depth - 1] : "i" + std::to_string(depth));
    }

    static std::string indent_str(int indent) {
        return std::string(static_cast<std::size_t>(indent) * 4, ' ');
    }

    // ---- expressions ----

    Expr vec_expr(const std::uint32_t* comps, Shape s) {
        if (s.width == 1) return expr(comps[0]);
        // The whole vector of one parameter, uniform or call output (or a field of one): its
        // name.
        if (const Node& first = node(comps[0]); first.op == Op::Uniform) {
            bool group = m_.uniforms[first.index].shape.width == s.width;
            for (std::uint32_t c = 0; group && c < s.width; ++c)
                group = node(comps[c]).op == Op::Uniform && node(comps[c]).index == first.index &&
                        node(comps[c]).aux == c;
            if (group) return {m_.uniforms[first.index].name, p_atom};
        }
        std::string whole;
        if (source_text(comps, Port{"", s}, whole)) return {whole, p_atom};
        std::string t = glsl_type(s) + "(";
        for (std::uint32_t c = 0; c < s.width; ++c) {
            if (c) t += ", ";
            t += expr(comps[c]).text;
        }
        return {t + ")", p_atom};
    }

    /// A value of a port's type from its components: a named source (see source_text), a
    /// vector constructor, or for a struct its constructor `brume_<name>(fields...)`.
    Expr value_expr(const std::uint32_t* comps, const Port& type) {
        if (type.structure == none) return vec_expr(comps, type.shape);
        std::string whole;
        if (source_text(comps, type, whole)) return {whole, p_atom};
        const StructDecl& d = m_.structs[type.structure];
        std::string t = "brume_" + d.name + "(";
        for (std::size_t k = 0; k < d.fields.size(); ++k) {
            if (k) t += ", ";
            t += value_expr(comps + d.field_offset[k], field_port(d.fields[k])).text;
        }
        return {t + ")", p_atom};
    }

    static Port field_port(const StructField& f) {
        Port p{f.name, f.shape, f.structure, 0};
        return p;
    }
    std::uint32_t port_width(const Port& p) const {
        return p.structure == none
                   ? p.shape.width
                   : static_cast<std::uint32_t>(m_.structs[p.structure].types.size());
    }
    static bool same_type(const Port& a, const Port& b) {
        return a.structure == b.structure && (a.structure != none || a.shape == b.shape);
    }

    /// The access path (".camera.eye") of the part of `container` at component `offset` that
    /// has `want`'s type; "" for the whole; false when no field starts there with that type.
    bool subobject_path(const Port& container, std::uint32_t offset, const Port& want,
                        std::string& path) const {
        if (offset == 0 && same_type(container, want)) {
            path.clear();
            return true;
        }
        if (container.structure == none) return false;
        const StructDecl& d = m_.structs[container.structure];
        for (std::size_t k = 0; k < d.fields.size(); ++k) {
            const Port f = field_port(d.fields[k]);
            const std::uint32_t lo = d.field_offset[k], w = port_width(f);
            if (offset < lo || offset >= lo + w) continue;
            std::string sub;
            if (!subobject_path(f, offset - lo, want, sub)) return false;
            path = "." + sanitize(f.name) + sub;
            return true;
        }
        return false;
    }

    /// The path of component `comp` of a value of type `p` (".camera.eye.x", ".x" or "").
    std::string component_path(const Port& p, std::uint32_t comp) const {
        if (p.structure == none)
            return p.shape.width > 1 ? std::string(".") + swizzle_letter(comp) : "";
        const StructDecl& d = m_.structs[p.structure];
        for (std::size_t k = d.fields.size(); k-- > 0;) {
            if (comp < d.field_offset[k]) continue;
            return "." + sanitize(d.fields[k].name) +
                   component_path(field_port(d.fields[k]), comp - d.field_offset[k]);
        }
        return "";
    }

    /// A whole value of type `type` held by one parameter or one call output (or one field
    /// of a struct one): its name, with the field path. False when the components come from
    /// anywhere else.
    bool source_text(const std::uint32_t* comps, const Port& type, std::string& text) const {
        const std::uint32_t w = port_width(type);
        const Node& first = node(comps[0]);
        if (first.op == Op::Param || first.op == Op::Input) {
            for (std::uint32_t c = 0; c < w; ++c) {
                const Node& nd = node(comps[c]);
                if (nd.op != first.op || nd.index != first.index || nd.aux != first.aux + c)
                    return false;
            }
            std::string path;
            if (!subobject_path(fn_.params[first.index], first.aux, type, path)) return false;
            text = port_names_[first.index] + path;
            return true;
        }
        if (first.op == Op::Result && statement_call(op(comps[0], 0))) {
            for (std::uint32_t c = 0; c < w; ++c) {
                const Node& nd = node(comps[c]);
                if (nd.op != Op::Result || op(comps[c], 0) != op(comps[0], 0) ||
                    nd.index != first.index + c)
                    return false;
            }
            std::string name;
            std::uint32_t comp = 0;
            const Port* out = nullptr;
            if (!output_component(comps[0], name, comp, out)) return false;
            std::string path;
            if (!subobject_path(*out, comp, type, path)) return false;
            text = name + path;
            return true;
        }
        return false;
    }

    /// For a Result of a statement call: the output variable, the component within it and
    /// the output's port.
    bool output_component(std::uint32_t result, std::string& name, std::uint32_t& comp,
                          const Port*& port) const {
        const std::uint32_t call = op(result, 0);
        const auto it = call_output_names_.find(call);
        if (it == call_output_names_.end()) return false;
        std::uint32_t flat = node(result).index;
        const std::vector<Port>& ports = call_ports(call);
        for (std::size_t k = 0; k < ports.size(); ++k) {
            if (flat < ports[k].width()) {
                name = it->second[k];
                comp = flat;
                port = &ports[k];
                return true;
            }
            flat -= ports[k].width();
        }
        return false;
    }
    const std::vector<Port>& call_ports(std::uint32_t call) const {
        const Node& nd = node(call);
        if (nd.op == Op::Call) return m_.functions[nd.index]->outputs;
        auto it = extern_ports_.find(nd.index);
        if (it == extern_ports_.end())
            it = extern_ports_
                     .emplace(nd.index, std::vector<Port>{Port{"", m_.externs[nd.index].result}})
                     .first;
        return it->second;
    }
    mutable std::map<std::uint32_t, std::vector<Port>> extern_ports_;
    std::map<std::uint32_t, std::vector<std::string>> call_output_names_;

    std::string call_text(std::uint32_t call, const std::vector<std::string>& out_args) {
        const Node& nd = node(call);
        std::string callee;
        const std::vector<Port>* params;
        if (nd.op == Op::Call) {
            callee = fnames_[nd.index];
            params = &m_.functions[nd.index]->params;
        } else {
            callee = "brume_" + m_.externs[nd.index].name;
            params = &m_.externs[nd.index].params;
        }
        std::string t = callee + "(";
        std::uint32_t off = 0;
        bool firstarg = true;
        for (const Port& p : *params) {
            if (!firstarg) t += ", ";
            firstarg = false;
            t += value_expr(fn_.operands.data() + nd.first + off, p).text;
            off += p.width();
        }
        for (const std::string& o : out_args) {
            if (!firstarg) t += ", ";
            firstarg = false;
            t += o;
        }
        return t + ")";
    }

    Expr expr(std::uint32_t n) {
        if (!name_[n].empty()) return {name_[n], p_atom};
        const Node& nd = node(n);
        auto sub = [&](std::uint32_t k) { return expr(op(n, k)); };
        switch (nd.op) {
            case Op::Const: {
                int prec = p_atom;
                std::string t = literal_text(nd.type, nd.aux, prec);
                return {t, prec};
            }
            case Op::Param:
            case Op::Input:
                return {port_names_[nd.index] + component_path(fn_.params[nd.index], nd.aux),
                        p_atom};
            case Op::Uniform: {
                const UniformDecl& u = m_.uniforms[nd.index];
                return {
                    u.name + (u.shape.width > 1 ? std::string(".") + swizzle_letter(nd.aux) : ""),
                    p_atom};
            }
            case Op::LoopIndex:
                return {var_name_.at(nd.region), p_atom};
            case Op::LoopVar:
                return {loop_var_names_.at({nd.region, nd.index}), p_atom};
            case Op::LoopResult:
                return {loop_var_names_.at({node(op(n, 0)).index, nd.index}), p_atom};
            case Op::IfResult:
                return {if_var_names_.at({op(n, 0), nd.index}), p_atom};
            case Op::Result: {
                const std::uint32_t call = op(n, 0);
                if (!statement_call(call)) return {call_text(call, {}), p_atom};
                std::string name;
                std::uint32_t comp = 0;
                const Port* port = nullptr;
                if (!output_component(n, name, comp, port))
                    throw Error("internal: call output used before the call");
                return {name + component_path(*port, comp), p_atom};
            }
            case Op::Fetch:
                return {"brume_" + m_.tables[nd.index].name + "[" + sub(0).text + "]", p_atom};
            case Op::TexelFetch:
            case Op::TextureSample: {
                // Lod 0 explicitly: the grids have one level, and implicit derivatives are
                // undefined in a march's non-uniform control flow (and absent in compute).
                const SamplerDecl& s = m_.samplers[nd.index];
                const bool fetch = nd.op == Op::TexelFetch;
                const Expr c = vec_expr(
                    fn_.operands.data() + nd.first,
                    Shape{fetch ? Type::Int : Type::Float, static_cast<std::uint8_t>(nd.count)});
                return {std::string(op_name(nd.op)) + "(" + s.name + ", " + c.text +
                            (fetch ? ", 0)." : ", 0.0).") + swizzle_letter(nd.aux),
                        p_atom};
            }
            case Op::Convert:
                return {glsl_type(nd.type) + "(" + sub(0).text + ")", p_atom};
            case Op::Select: {
                Expr c = sub(0), a = sub(1), b = sub(2);
                return {paren(c, c.prec >= p_ternary) + " ? " + paren(a, a.prec >= p_ternary) +
                            " : " + paren(b, b.prec >= p_ternary),
                        p_ternary};
            }
            case Op::Neg:
            case Op::Not:
            case Op::BitNot: {
                Expr a = sub(0);
                return {std::string(op_name(nd.op)) + paren(a, a.prec >= p_unary), p_unary};
            }
            default:
                break;
        }
        if (const int prec = binary_prec(nd.op); prec >= 0) {
            Expr a = sub(0), b = sub(1);
            // Left-associative: the right operand needs parentheses at equal precedence; a
            // right operand that starts with a unary minus is parenthesised for readability.
            return {paren(a, a.prec > prec) + " " + op_name(nd.op) + " " +
                        paren(b, b.prec >= prec || b.prec == p_unary),
                    prec};
        }
        if (is_builtin(nd.op)) {
            std::string t = std::string(op_name(nd.op)) + "(";
            for (std::uint32_t k = 0; k < nd.count; ++k) {
                if (k) t += ", ";
                t += sub(k).text;
            }
            return {t + ")", p_atom};
        }
        throw Error(std::string("internal: cannot write op '") + op_name(nd.op) +
                    "' as an expression");
    }

    /// This loop's variables that the inline text of `n` reads.
    void reads(std::uint32_t n, std::uint32_t region, std::set<std::uint32_t>& out) const {
        const Node& nd = node(n);
        if (nd.op == Op::LoopVar && nd.region == region) {
            out.insert(nd.index);
            return;
        }
        if (!name_[n].empty()) return;
        if (nd.op == Op::Result && !statement_call(op(n, 0))) {
            const Node& c = node(op(n, 0));
            for (std::uint32_t k = 0; k < c.count; ++k) reads(op(op(n, 0), k), region, out);
            return;
        }
        if (is_atom(n)) return;
        for (std::uint32_t k = 0; k < nd.count; ++k) reads(op(n, k), region, out);
    }

    // ---- statements ----

    void emit_region(std::string& out, std::uint32_t region, int indent) {
        const std::string pad = indent_str(indent);
        for (std::uint32_t n : region_nodes_[region]) {
            const Node& nd = node(n);
            if (nd.op == Op::Loop) {
                emit_loop(out, n, indent);
                continue;
            }
            if (nd.op == Op::If) {
                emit_if(out, n, indent);
                continue;
            }
            if (nd.op == Op::Call || nd.op == Op::Extern) {
                if (!statement_call(n)) continue;
                emit_call_statement(out, n, indent);
                continue;
            }
            if (is_atom(n)) continue;
            const std::string text = expr(n).text;
            // Written inline at its single use, unless that would make a very long line.
            if (inlinable(n) && (text.size() <= max_inline_chars || result_use_[n])) continue;
            name_[n] = fresh("t", temp_counter_);
            out += pad + glsl_type(nd.type) + " " + name_[n] + " = " + text + ";\n";
        }
    }

    void emit_call_statement(std::string& out, std::uint32_t call, int indent) {
        const std::string pad = indent_str(indent);
        const std::vector<Port>& ports = call_ports(call);
        std::vector<std::string> names;
        for (std::size_t k = 0; k < ports.size(); ++k) names.push_back(fresh("t", temp_counter_));
        std::vector<std::string> outs(names.begin() + 1, names.end());
        for (std::size_t k = 1; k < ports.size(); ++k)
            out += pad + glsl_type(m_, ports[k]) + " " + names[k] + ";\n";
        const std::string text = call_text(call, outs);
        out += pad + glsl_type(m_, ports[0]) + " " + names[0] + " = " + text + ";\n";
        call_output_names_[call] = names;
    }

    /// `T sN = <init>;` (or `T sN;` when both branches assign it) for each live state
    /// variable, then `if (c) { <then>; sN = ...; } else { <else>; sN = ...; }`, the else part
    /// left out when it is empty.
    void emit_if(std::string& out, std::uint32_t n, int indent) {
        const std::string pad = indent_str(indent), inner = indent_str(indent + 1);
        const Node& nd = node(n);
        const std::uint32_t nv = (nd.count - 1) / 3;
        const std::vector<bool>& live = lv_.if_var[nd.index];
        std::string then_assigns, else_assigns;
        for (std::uint32_t k = 0; k < nv; ++k) {
            if (!live[k]) continue;
            const std::uint32_t init = op(n, 1 + k), then = op(n, 1 + nv + k),
                                els = op(n, 1 + 2 * nv + k);
            const std::string name = fresh("s", var_counter_);
            if_var_names_[{n, k}] = name;
            const std::string type = glsl_type(node(init).type);
            if (then != init && els != init)
                out += pad + type + " " + name + ";\n";
            else
                out += pad + type + " " + name + " = " + expr(init).text + ";\n";
        }
        const std::string cond = expr(op(n, 0)).text;
        std::string then_text, else_text;
        emit_region(then_text, nd.index, indent + 1);
        for (std::uint32_t k = 0; k < nv; ++k)
            if (live[k] && op(n, 1 + nv + k) != op(n, 1 + k))
                then_text +=
                    inner + if_var_names_.at({n, k}) + " = " + expr(op(n, 1 + nv + k)).text + ";\n";
        emit_region(else_text, nd.aux, indent + 1);
        for (std::uint32_t k = 0; k < nv; ++k)
            if (live[k] && op(n, 1 + 2 * nv + k) != op(n, 1 + k))
                else_text += inner + if_var_names_.at({n, k}) + " = " +
                             expr(op(n, 1 + 2 * nv + k)).text + ";\n";
        out += pad + "if (" + cond + ") {\n" + then_text;
        if (!else_text.empty()) out += pad + "} else {\n" + else_text;
        out += pad + "}\n";
    }

    void emit_loop(std::string& out, std::uint32_t loop, int indent) {
        const std::string pad = indent_str(indent);
        const Node& ln = node(loop);
        const std::uint32_t body = ln.index;
        const Region& reg = fn_.regions[body];
        const auto nv = static_cast<std::uint32_t>(reg.vars.size());
        std::vector<bool> live = lv_.loop_var[body];
        for (std::uint32_t k = 0; k < nv; ++k) {
            if (!live[k]) continue;
            const std::string init = expr(op(loop, 1 + k)).text;
            const std::string name = fresh("s", var_counter_);
            loop_var_names_[{body, k}] = name;
            out += pad + glsl_type(node(reg.vars[k]).type) + " " + name + " = " + init + ";\n";
        }
        const std::string count = expr(op(loop, 0)).text;
        const std::string counter = fresh_counter(reg.depth);
        var_name_.resize(fn_.regions.size());
        var_name_[body] = counter;
        out += pad + "for (int " + counter + " = 0; " + counter + " < " + count + "; ++" + counter +
               ") {\n";
        emit_region(out, body, indent + 1);

        // Next values: computed from this iteration's variables before any is reassigned.
        const std::string inner = indent_str(indent + 1);
        std::vector<std::uint32_t> assigned;
        for (std::uint32_t k = 0; k < nv; ++k)
            if (live[k] && op(loop, 1 + nv + k) != reg.vars[k]) assigned.push_back(k);
        std::string pre, assigns;
        std::set<std::uint32_t> done;
        for (std::uint32_t k : assigned) {
            const std::uint32_t next = op(loop, 1 + nv + k);
            std::set<std::uint32_t> r;
            reads(next, body, r);
            bool conflict = false;
            for (std::uint32_t j : r) conflict = conflict || done.count(j) != 0;
            std::string text = expr(next).text;
            if (conflict) {
                const std::string tmp = fresh("t", temp_counter_);
                pre += inner + glsl_type(node(next).type) + " " + tmp + " = " + text + ";\n";
                text = tmp;
            }
            assigns += inner + loop_var_names_.at({body, k}) + " = " + text + ";\n";
            done.insert(k);
        }
        const std::uint32_t active = op(loop, 1 + 2 * nv);
        std::string brk;
        const Node& an = node(active);
        if (an.op == Op::Const) {
            if (an.aux == 0) brk = inner + "break;\n";
        } else {
            std::set<std::uint32_t> r;
            reads(active, body, r);
            bool conflict = false;
            for (std::uint32_t j : r) conflict = conflict || done.count(j) != 0;
            Expr a = expr(active);
            if (conflict) {
                const std::string tmp = fresh("t", temp_counter_);
                pre += inner + "bool " + tmp + " = " + a.text + ";\n";
                a = {tmp, p_atom};
            }
            brk = inner + "if (!" + paren(a, a.prec >= p_unary) + ") break;\n";
        }
        out += pre + assigns + brk + pad + "}\n";
    }
};

std::string tables_text(const Module& m, const std::vector<std::uint32_t>& tables) {
    std::string out;
    for (std::uint32_t t : tables) {
        const Table& tb = m.tables[t];
        const std::string n = std::to_string(tb.values.size());
        out += "const float brume_" + tb.name + "[" + n + "] = float[" + n + "](";
        for (std::size_t k = 0; k < tb.values.size(); ++k) {
            if (k % 8 == 0) out += "\n    ";
            int prec = 0;
            out += literal_text(Type::Float, float_bits(tb.values[k]), prec);
            if (k + 1 < tb.values.size()) out += k % 8 == 7 ? "," : ", ";
        }
        out += ");\n";
    }
    return out;
}

/// `struct brume_<name> { <fields> };` for every struct the functions' interfaces use, each
/// once and after the structs it contains (module order is dependency order).
std::string struct_declarations(const Module& m, const std::vector<std::uint32_t>& functions) {
    std::vector<bool> used(m.structs.size(), false);
    std::function<void(std::uint32_t)> mark = [&](std::uint32_t sid) {
        if (sid == none || used[sid]) return;
        used[sid] = true;
        for (const StructField& f : m.structs[sid].fields) mark(f.structure);
    };
    for (std::uint32_t f : functions) {
        for (const Port& p : m.functions[f]->params) mark(p.structure);
        for (const Port& p : m.functions[f]->outputs) mark(p.structure);
    }
    std::string out;
    for (std::uint32_t sid = 0; sid < m.structs.size(); ++sid) {
        if (!used[sid]) continue;
        const StructDecl& d = m.structs[sid];
        out += "struct brume_" + d.name + " {\n";
        for (const StructField& f : d.fields) {
            const std::string type =
                f.structure == none ? glsl_type(f.shape) : "brume_" + m.structs[f.structure].name;
            out += "    " + type + " " + sanitize(f.name) + ";\n";
        }
        out += "};\n";
    }
    return out;
}

std::string prototype(const ExternDecl& d) {
    std::string s = glsl_type(d.result) + " brume_" + d.name + "(";
    for (std::size_t k = 0; k < d.params.size(); ++k) {
        if (k) s += ", ";
        s += glsl_type(d.params[k].shape) + " " + sanitize(d.params[k].name);
    }
    return s + ");";
}

}  // namespace

namespace emit_detail {

std::string comment_block(const std::vector<std::string>& lines, const std::string& pad) {
    std::string out;
    for (const std::string& l : lines) out += l.empty() ? pad + "//\n" : pad + "// " + l + "\n";
    return out;
}

Closure closure(const Module& m, std::vector<std::uint32_t> roots, bool with_definitions) {
    Closure c;
    for (;;) {
        c.functions = reachable_functions(m, roots);
        c.uses = module_uses(m, c.functions);
        if (!with_definitions) return c;
        bool added = false;
        for (std::uint32_t e : c.uses.externs) {
            const Function* def = extern_definition(m, m.externs[e].name);
            if (def && std::find(roots.begin(), roots.end(), def->id) == roots.end()) {
                roots.push_back(def->id);
                added = true;
            }
        }
        if (!added) return c;
    }
}

std::string library_body(const Module& m, const Closure& c, const LibraryOptions& opts,
                         bool skip_entries) {
    const std::vector<std::string> names = function_names(m);
    std::string out;
    if (const std::string decls = struct_declarations(m, c.functions); !decls.empty())
        out += decls + "\n";
    if (!c.uses.tables.empty()) out += tables_text(m, c.uses.tables) + "\n";
    if (!c.uses.externs.empty()) {
        out += comment_block(opts.externs_header);
        for (std::uint32_t e : c.uses.externs) {
            const ExternDecl& d = m.externs[e];
            auto it = opts.extern_docs.find(d.name);
            if (it != opts.extern_docs.end()) out += comment_block(it->second);
            out += prototype(d) + "\n";
        }
        out += "\n";
    }
    for (std::uint32_t f : c.functions) {
        const Function& fn = *m.functions[f];
        if (fn.entry && skip_entries) continue;
        if (fn.entry) continue;
        std::string guard;
        if (opts.guard_externals)
            for (std::uint32_t x : module_uses(m, reachable_functions(m, {f})).externs)
                guard += (guard.empty() ? "#if " : " && ") + std::string("defined(") +
                         extern_guard_macro(m.externs[x].name) + ")";
        if (!guard.empty()) out += guard + "\n";
        auto it = opts.docs.find(fn.name);
        if (it != opts.docs.end() && !fn.defines_extern) out += comment_block(it->second);
        FnEmitter e(m, fn, names);
        out += e.definition() + (guard.empty() ? "" : "#endif\n") + "\n";
    }
    return out;
}

EntryText entry_text(const Module& m, const Function& entry, int indent) {
    const std::vector<std::string> names = function_names(m);
    FnEmitter e(m, entry, names);
    EntryText t;
    for (std::size_t k = 0; k < entry.params.size(); ++k) t.input_names.push_back(e.port_name(k));
    e.statements(t.statements, indent);
    for (std::uint32_t c = 0; c < entry.flat_outputs(); ++c)
        t.outputs.push_back(e.result_component(c));
    return t;
}

}  // namespace emit_detail

using emit_detail::closure;
using emit_detail::Closure;
using emit_detail::comment_block;
using emit_detail::library_body;

std::string extern_guard_macro(const std::string& extern_name) {
    std::string s = "BRUME_HAS_";
    for (char c : extern_name) s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

const Function* extern_definition(const Module& m, const std::string& name) {
    for (const auto& fn : m.functions)
        if (fn->defines_extern && fn->name == name) return fn.get();
    return nullptr;
}

std::string glsl_zero_value(const Module& m, const Port& p) {
    if (p.structure == none) return glsl_type(p.shape) + "(0)";
    const StructDecl& d = m.structs.at(p.structure);
    std::string t = "brume_" + d.name + "(";
    for (std::size_t k = 0; k < d.fields.size(); ++k)
        t += (k ? ", " : "") +
             glsl_zero_value(m, Port{"", d.fields[k].shape, d.fields[k].structure, 0});
    return t + ")";
}

namespace {

/// `sum += ` each scalar component of the value of port p held in `e`, as float.
void add_leaves(const Module& m, const Port& p, const std::string& e, const std::string& sum,
                std::string& out) {
    if (p.structure != none) {
        for (const StructField& f : m.structs.at(p.structure).fields)
            add_leaves(m, Port{f.name, f.shape, f.structure, 0}, e + "." + f.name, sum, out);
        return;
    }
    static const char* const component[] = {"x", "y", "z", "w"};
    for (std::uint32_t c = 0; c < p.shape.width; ++c) {
        const std::string v = p.shape.width > 1 ? e + "." + component[c] : e;
        out += "    " + sum + " += ";
        switch (p.shape.type) {
            case Type::Float:
                out += v;
                break;
            case Type::Bool:
                out += "(" + v + " ? 1.0 : 0.0)";
                break;
            default:
                out += "float(" + v + ")";
                break;
        }
        out += ";\n";
    }
}

}  // namespace

std::string glsl_call_with_zeros(const Module& m, const Function& fn, const std::string& sum,
                                 const std::string& prefix) {
    std::string decls, call = glsl_function_name(m, fn) + "(";
    for (std::size_t k = 0; k < fn.params.size(); ++k)
        call += (k ? ", " : "") + glsl_zero_value(m, fn.params[k]);
    for (std::size_t k = 1; k < fn.outputs.size(); ++k) {
        const std::string v = prefix + "_" + std::to_string(k);
        decls += "    " + glsl_type(m, fn.outputs[k]) + " " + v + ";\n";
        call += (k > 1 || !fn.params.empty() ? ", " : "") + v;
    }
    call += ")";
    const std::string result = prefix + "_0";
    std::string out =
        decls + "    " + glsl_type(m, fn.outputs[0]) + " " + result + " = " + call + ";\n";
    add_leaves(m, fn.outputs[0], result, sum, out);
    for (std::size_t k = 1; k < fn.outputs.size(); ++k)
        add_leaves(m, fn.outputs[k], prefix + "_" + std::to_string(k), sum, out);
    return out;
}

std::string glsl_function_name(const Module& m, const Function& fn) {
    return function_names(m)[fn.id];
}

std::string emit_function(const Module& m, const Function& fn) {
    const std::vector<std::string> names = function_names(m);
    FnEmitter e(m, fn, names);
    return e.definition();
}

std::string emit_library(const Module& m, const std::vector<std::uint32_t>& roots,
                         const LibraryOptions& opts) {
    const Closure c = closure(m, roots, false);
    std::string out = comment_block(opts.header);
    if (!opts.header.empty()) out += "\n";
    out += library_body(m, c, opts, true);
    while (out.size() >= 2 && out[out.size() - 1] == '\n' && out[out.size() - 2] == '\n')
        out.pop_back();
    return out;
}

}  // namespace brume::codegen
