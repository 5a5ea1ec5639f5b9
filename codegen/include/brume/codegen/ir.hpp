// brume/codegen/ir.hpp - the intermediate representation that tracing records.
//
// A Module holds traced functions, constant tables, external function declarations and
// uniforms. A Function is a list of scalar nodes in SSA form, in creation order, each owned by
// a region: region 0 is the function body, every structured loop owns one region (its body)
// and every conditional two (its then and else branches), nested in the region where the loop
// or conditional was built. Vectors exist only at interfaces (parameters,
// results, calls, uniforms, inputs); inside a function every node is a scalar, so component
// operations of brume::generic::generic_vec3 become scalar nodes.
//
// Nodes are built through `Builder::make`, which applies, in order:
//   1. constant folding in float semantics (the same float operations the native
//      instantiation performs, so a folded constant equals what the native kernel computes),
//      plus a few exact algebraic identities (x·1, −(−x), select(c, a, a), ...);
//   2. hash-consing: a node equal to an existing one (same op, type, operands) is reused;
//   3. placement: a node lives in the innermost region of its operands, so a computation
//      inside a loop body that reads no loop-carried value is hoisted out of the loop; but
//      never out of a conditional branch (that would compute skipped work unconditionally):
//      the innermost branch enclosing the region being built is a floor for placement, and
//      hash-consing only reuses a node visible from there (never one inside another branch).
// Dead-code elimination runs afterwards (passes.hpp), from a function's results.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace brume::codegen {

/// Any failure to trace or emit: a kernel that does something the IR cannot express, a value
/// used outside the function or loop it belongs to, a validation failure.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

enum class Type : std::uint8_t { Bool, Int, UInt, Float };

/// An interface type: a scalar type and a width (1 = scalar, 2..4 = GLSL vector).
struct Shape {
    Type type = Type::Float;
    std::uint8_t width = 1;
    friend bool operator==(const Shape&, const Shape&) = default;
};

/// Whether `s` may name a global of an emitted shader: letters, digits and '_', not starting
/// with a digit, no "__", no "gl_" prefix (GLSL ES 3.00 §3.8), not a keyword, reserved word
/// or built-in function the emitter writes.
bool is_glsl_identifier(const std::string& s);

/// GLSL spelling: float, vec3, int, ivec2, uint, bool, ...
std::string glsl_type(Shape s);
std::string glsl_type(Type t);

enum class Op : std::uint8_t {
    // Leaves.
    Const,      ///< bits = value (float bits, int32, uint32 or 0/1)
    Param,      ///< index = parameter, aux = component
    Uniform,    ///< index = module uniform, aux = component
    Input,      ///< index = entry input, aux = component (entry functions only)
    LoopIndex,  ///< the loop counter of region `region`
    LoopVar,    ///< index = loop-carried variable of region `region`
    // Structure.
    Loop,        ///< operands: count, inits..., nexts..., active; index = body region
    LoopResult,  ///< operand: loop; index = variable
    If,          ///< operands: cond, inits..., thens..., elses...; index = then region, aux = else
    IfResult,    ///< operand: if; index = variable
    Call,        ///< operands: flattened arguments; index = callee function
    Extern,      ///< operands: flattened arguments; index = module extern
    Result,      ///< operand: call or extern; index = flattened result component
    Fetch,       ///< operand: int index; index = module table
    // Textures (pure: folded never, hash-consed, hoisted and removed like arithmetic).
    TexelFetch,     ///< operands: int texel coordinates, one per dimension; index = module
                    ///< sampler, aux = component; texelFetch at lod 0
    TextureSample,  ///< operands: float normalised coordinates, one per dimension; index =
                    ///< module sampler, aux = component; filtered read at lod 0
    // Arithmetic (Float, Int, UInt).
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    // Comparisons (result Bool).
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    // Logic (Bool).
    Not,
    And,
    Or,
    // Bitwise (Int, UInt).
    BitNot,
    BitAnd,
    BitOr,
    BitXor,
    Shl,
    Shr,
    // Other.
    Select,   ///< operands: condition, if_true, if_false
    Convert,  ///< operand converted to the node's type (GLSL constructor conversion)
    // GLSL ES 3.00 built-ins (§8), with math.hpp's native meaning.
    Abs,
    Sign,
    Sqrt,
    InverseSqrt,
    Exp,
    Exp2,
    Log,
    Log2,
    Pow,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Floor,
    Ceil,
    Fract,
    Min,
    Max,
    Clamp,
    Mix,
    Step,
    IsNan,
    IsInf,
    Count_
};

/// The GLSL operator or built-in name of an op ("+", "exp", ...); "" for structural ops.
const char* op_name(Op op);
/// Number of operands of a fixed-arity op; -1 for variadic (Loop, Call, Extern).
int op_arity(Op op);

struct Node {
    Op op = Op::Const;
    Type type = Type::Float;
    std::uint32_t region = 0;
    std::uint32_t first = 0;  ///< operands are Function::operands[first, first + count)
    std::uint32_t count = 0;
    std::uint32_t index = 0;  ///< see Op
    std::uint32_t aux = 0;    ///< Const: value bits; Param/Uniform/Input: component
};

enum class RegionKind : std::uint8_t { Body, Loop, Then, Else };

/// A region: the body of a function (region 0), of a loop, or a branch of a conditional.
struct Region {
    RegionKind kind = RegionKind::Body;
    std::uint32_t parent = none;
    std::uint32_t depth = 0;
    std::uint32_t loop = none;        ///< the Loop node (set when the loop is closed)
    std::uint32_t index_node = none;  ///< the LoopIndex node
    std::vector<std::uint32_t> vars;  ///< LoopVar nodes, in state order
    std::uint32_t branch = none;      ///< Then/Else: the If node (set when it is closed)
    std::uint32_t sibling = none;     ///< Else: its Then region
    /// The innermost Then/Else region at or above this one (0 if none): nodes built here are
    /// never placed above it.
    std::uint32_t floor = 0;
};

/// A named value at a function interface.
struct Port {
    std::string name;
    Shape shape;                     ///< a scalar or vector port (structure == none)
    std::uint32_t structure = none;  ///< a struct port: its Module::structs index
    std::uint32_t components = 0;    ///< a struct port: its scalar component count
    /// Scalar component count.
    std::uint32_t width() const { return structure == none ? shape.width : components; }
};

/// A field of a described struct (BRUME_STRUCT): a scalar, vector or nested struct.
struct StructField {
    std::string name;
    Shape shape;                     ///< when structure == none
    std::uint32_t structure = none;  ///< a nested struct
};

/// A described struct crossing the tracer, emitted as `struct brume_<name> { ... };`. Its
/// scalar components are its fields' components in field order, depth first.
struct StructDecl {
    std::string name;  ///< the C++ struct's name (BRUME_STRUCT), without the brume_ prefix
    std::vector<StructField> fields;
    // Derived when registered: the type of each scalar component, the first component of
    // each field.
    std::vector<Type> types;
    std::vector<std::uint32_t> field_offset;
};

class Module;

class Function {
public:
    std::uint32_t id = 0;   ///< position in Module::functions
    std::uint32_t uid = 0;  ///< process-wide identity (values remember which function made them)
    std::string name;       ///< kernel name without the brume_ prefix
    std::string key;        ///< signature key (name + argument types)
    bool entry = false;     ///< a shader entry (main), not a GLSL function
    bool defines_extern = false;         ///< the body of an external function (a reference medium)
    std::vector<Port> params;            ///< inputs (entry: its per-invocation inputs)
    std::vector<Port> outputs;           ///< [0] the return value, then `out` parameters
    std::vector<std::uint32_t> results;  ///< flattened output components (node ids)

    std::vector<Node> nodes;
    std::vector<std::uint32_t> operands;
    std::vector<Region> regions{Region{}};

    const std::uint32_t* ops(const Node& n) const { return operands.data() + n.first; }
    std::uint32_t op(std::uint32_t node, std::uint32_t k) const {
        return operands[nodes[node].first + k];
    }

    /// Scalar component count of the outputs / params.
    std::uint32_t flat_outputs() const;
    std::uint32_t flat_params() const;

    // Hash-consing table: hash -> node ids with that hash.
    std::unordered_multimap<std::uint64_t, std::uint32_t> cse;
};

/// A constant array (brume::constant_table), emitted once as `const float brume_<name>[N]`.
struct Table {
    std::string name;
    std::vector<float> values;  ///< rounded to float once, as the native fetch does
};

/// A function the user's shader defines (e.g. `float brume_density(vec3 p);`).
struct ExternDecl {
    std::string name;  ///< without the brume_ prefix
    std::vector<Port> params;
    Shape result;
};

struct UniformDecl {
    std::string name;
    Shape shape;
};

/// A texture the shader reads (`uniform highp sampler3D <name>;`), which the runtime binds.
/// Its texels hold `components` float channels; a kernel reads them with TexelFetch (exact
/// texels) or TextureSample (the hardware's LINEAR filter, CLAMP_TO_EDGE).
struct SamplerDecl {
    std::string name;              ///< the GLSL name, as given (a validated identifier)
    std::uint32_t dimension = 3;   ///< 2 (sampler2D) or 3 (sampler3D)
    std::uint32_t components = 1;  ///< channels read: 1 (R) to 4 (RGBA)
};

/// Options for building nodes; the defaults are what the generator uses. Tests switch passes
/// off to observe each one separately.
struct BuildOptions {
    bool fold = true;        ///< constant folding and exact identities
    bool cse = true;         ///< hash-consing
    bool fold_calls = true;  ///< a call whose callee returns constants becomes those constants
};

class Module {
public:
    Module() = default;
    Module(const Module&) = delete;
    Module& operator=(const Module&) = delete;

    BuildOptions options;
    std::vector<std::unique_ptr<Function>> functions;
    std::vector<Table> tables;
    std::vector<ExternDecl> externs;
    std::vector<UniformDecl> uniforms;
    std::vector<SamplerDecl> samplers;
    /// Described structs, each after the structs it contains.
    std::vector<StructDecl> structs;

    /// Functions (not entries) in completion order: every callee precedes its callers.
    std::vector<std::uint32_t> order;

    Function* find(const std::string& key);
    const Function* find_by_name(const std::string& name) const;
    Function& create(std::string name, std::string key);
    Function* by_uid(std::uint32_t uid);

    std::uint32_t table(const std::string& name, const double* values, std::size_t n);
    std::uint32_t extern_decl(const ExternDecl& decl);
    std::uint32_t uniform(const std::string& name, Shape shape);
    /// Registers a sampler (once by name). Throws Error for a name that is not a GLSL
    /// identifier (is_glsl_identifier), a dimension other than 2 or 3, components outside
    /// 1..4, or one name declared twice with different dimension or components.
    std::uint32_t sampler(const std::string& name, std::uint32_t dimension,
                          std::uint32_t components);
    /// Registers a struct (once by name; two layouts under one name are an error); its nested
    /// structs must be registered already. Returns its index.
    std::uint32_t struct_decl(StructDecl decl);

    /// Scalar component types of a port.
    std::vector<Type> component_types(const Port& p) const;

private:
    std::unordered_map<std::string, std::uint32_t> by_key_;
    std::unordered_map<std::uint32_t, std::uint32_t> by_uid_;
};

/// A value handle: which function made it, and which node.
struct Ref {
    std::uint32_t fn = none;
    std::uint32_t node = none;
    bool valid() const { return node != none; }
};

// ---- The tracing context -------------------------------------------------------------------

/// The function being traced and the region being filled; a stack, because tracing a call
/// traces the callee inside the caller.
struct Frame {
    Module* module = nullptr;
    Function* fn = nullptr;
    std::uint32_t region = 0;
};

namespace builder {

/// The innermost frame; throws Error when nothing is being traced.
Frame& current();
bool active();
void push(Frame f);
void pop();

/// Returns the node of `r` in the current function: the node itself when `r` belongs to it,
/// a copy for constants and uniforms from elsewhere, and throws otherwise.
std::uint32_t resolve(Ref r);
Ref ref(std::uint32_t node);

/// Builds a node with folding, hash-consing and placement (see the file comment).
std::uint32_t make(Op op, Type type, std::initializer_list<std::uint32_t> operands,
                   std::uint32_t index = 0, std::uint32_t aux = 0);
std::uint32_t make_n(Op op, Type type, const std::vector<std::uint32_t>& operands,
                     std::uint32_t index = 0, std::uint32_t aux = 0);

std::uint32_t constant(Type type, std::uint32_t bits);
std::uint32_t constant_float(float v);
std::uint32_t constant_int(std::int32_t v);
std::uint32_t constant_uint(std::uint32_t v);
std::uint32_t constant_bool(bool v);

// Loops: open a body region, create its variables, close it with the next values.
std::uint32_t open_loop();  ///< returns the body region; creates the LoopIndex node
std::uint32_t loop_var(Type type);
/// Closes the innermost loop; returns the result node of every variable.
std::vector<std::uint32_t> close_loop(std::uint32_t count, const std::vector<std::uint32_t>& inits,
                                      const std::vector<std::uint32_t>& nexts,
                                      std::uint32_t active);
/// Abandons the innermost open loop after an exception (restores the region).
void abandon_loop();

// Conditionals: open the then branch, switch to the else branch, close with each branch's
// final state. The state's initial values are visible inside both branches as they are.
std::uint32_t open_then();  ///< returns the then region
std::uint32_t open_else();  ///< closes the then region, returns the else region
/// Closes the innermost conditional (the current region is its else branch); returns the
/// value of every state variable after it.
std::vector<std::uint32_t> close_if(std::uint32_t cond, const std::vector<std::uint32_t>& inits,
                                    const std::vector<std::uint32_t>& thens,
                                    const std::vector<std::uint32_t>& elses);
/// Abandons the innermost open branch after an exception (restores the region).
void abandon_branch();

/// A call of a traced function: returns its flattened results.
std::vector<std::uint32_t> call(Function& callee, const std::vector<std::uint32_t>& args);
std::vector<std::uint32_t> call_extern(std::uint32_t ext, const std::vector<std::uint32_t>& args);

}  // namespace builder

/// Float bits helpers.
inline std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f); }
inline float bits_float(std::uint32_t b) { return std::bit_cast<float>(b); }

/// Scalar component count of a list of ports.
std::uint32_t flat_size(const std::vector<Port>& ports);

/// GLSL spelling of a port's type: a glsl_type(Shape), or brume_<struct name>.
std::string glsl_type(const Module& m, const Port& p);

/// The scalar and vector leaves of a port, named `name` for a scalar or vector and
/// `name_field` (recursively `name_field_subfield`) for the fields of a struct port: the rule
/// by which a struct is flattened into shader-entry inputs, outputs and uniforms (and
/// kernel::append_leaves's for description parameters).
void leaf_ports(const Module& m, const Port& p, const std::string& name, std::vector<Port>& out);

}  // namespace brume::codegen
