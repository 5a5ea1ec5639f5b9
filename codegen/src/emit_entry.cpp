// emit_entry.cpp - the shader-entry wrappers around the function printer: compute, GLSL ES
// fragment and pixel entries (see emit.hpp for their interfaces).
#include <algorithm>
#include <string>
#include <vector>

#include "brume/codegen/emit.hpp"
#include "emit_detail.hpp"

namespace brume::codegen {

using emit_detail::closure;
using emit_detail::Closure;
using emit_detail::comment_block;
using emit_detail::entry_text;
using emit_detail::EntryText;
using emit_detail::library_body;
using emit_detail::swizzle_letter;

namespace {

std::string as_float(Type t, const std::string& text) {
    return t == Type::Float ? text : "float(" + text + ")";
}

std::string from_float(Type t, const std::string& text) {
    switch (t) {
        case Type::Float:
            return text;
        case Type::Int:
            return "int(" + text + ")";
        case Type::UInt:
            return "uint(" + text + ")";
        case Type::Bool:
            return "(" + text + " != 0.0)";
    }
    return text;
}

std::string output_value(Type t, const std::string& text) {
    if (t == Type::Bool) return "(" + text + ") ? 1.0 : 0.0";
    return as_float(t, text);
}

std::vector<Type> flat_output_types(const Function& fn) {
    std::vector<Type> t;
    for (const Port& p : fn.outputs)
        for (int c = 0; c < p.shape.width; ++c) t.push_back(p.shape.type);
    return t;
}

/// The entry's inputs and outputs as fields of float slots ("result" names an unnamed output).
void describe_ports(const Function& entry, ShaderInterface& i) {
    auto fields = [](const std::vector<Port>& ports, std::vector<ShaderInterface::Field>& out) {
        std::uint32_t off = 0;
        for (const Port& p : ports) {
            out.push_back({p.name.empty() ? "result" : p.name, p.shape, off});
            off += p.shape.width;
        }
        return off;
    };
    i.input_floats = fields(entry.params, i.inputs);
    i.output_floats = fields(entry.outputs, i.outputs);
}

/// std140 base alignment of a scalar or vector of 32-bit components (GLSL 4.50 §7.6.2.2).
std::uint32_t std140_align(Shape s) { return s.width == 1 ? 4u : s.width == 2 ? 8u : 16u; }

/// The module uniforms the entry reaches: a std140 block (Vulkan) or default-block uniforms.
void describe_uniforms(const Module& m, const std::vector<std::uint32_t>& uniforms, bool vulkan,
                       std::uint32_t binding, ShaderInterface& i) {
    if (uniforms.empty()) return;
    std::uint32_t off = 0;
    for (std::uint32_t u : uniforms) {
        const Shape s = m.uniforms[u].shape;
        ShaderInterface::Uniform d{m.uniforms[u].name, s, 0, ShaderInterface::Role::value};
        if (vulkan) {
            off = (off + std140_align(s) - 1) / std140_align(s) * std140_align(s);
            d.offset = off;
            off += 4u * s.width;
        }
        i.uniforms.push_back(std::move(d));
    }
    if (vulkan) {
        i.uniform_block = true;
        i.uniform_block_binding = binding;
        i.uniform_block_name = "BrumeUniforms";
    }
}

/// The declarations of the interface's uniforms of role `value` (block or default block).
std::string uniform_declarations(const ShaderInterface& i) {
    std::string out;
    for (const ShaderInterface::Uniform& u : i.uniforms)
        if (u.role == ShaderInterface::Role::value)
            out +=
                (i.uniform_block ? "    " : "uniform ") + glsl_type(u.shape) + " " + u.name + ";\n";
    if (out.empty()) return "";
    if (i.uniform_block)
        out = "layout(std140, set = 0, binding = " + std::to_string(i.uniform_block_binding) +
              ") uniform " + i.uniform_block_name + " {\n" + out + "};\n";
    return out + "\n";
}

/// Names that an entry wrapper declares itself (globals and main's locals): a sampler must not
/// take one.
bool wrapper_name(const std::string& s) {
    for (const char* prefix : {"brume_in", "brume_out", "brume_pixel", "brume_texel"})
        if (s.rfind(prefix, 0) == 0) return true;
    return s == "brume_width" || s == "brume_height" || s == "brume_image" || s == "id";
}

/// The module samplers the entry reaches, with consecutive bindings from `first` (in
/// first-use order), after checking that no name clashes with another global of the shader
/// and, in Vulkan (`who` names the emitter), that no binding is a buffer's or the uniform
/// block's.
void describe_samplers(const Module& m, const Closure& c, std::uint32_t first, ShaderInterface& i,
                       const char* who = nullptr) {
    for (std::uint32_t s : c.uses.samplers) {
        const SamplerDecl& d = m.samplers[s];
        auto clash = [&](const std::string& what) {
            throw Error("sampler '" + d.name + "' has the name of " + what +
                        " in the same shader; choose another name");
        };
        if (wrapper_name(d.name)) clash("a variable the shader entry declares");
        for (std::uint32_t u : c.uses.uniforms)
            if (m.uniforms[u].name == d.name) clash("a uniform");
        for (std::uint32_t t : c.uses.tables)
            if ("brume_" + m.tables[t].name == d.name) clash("a constant table");
        for (std::uint32_t x : c.uses.externs)
            if ("brume_" + m.externs[x].name == d.name) clash("an external function");
        for (std::uint32_t f : c.functions)
            if (!m.functions[f]->entry && glsl_function_name(m, *m.functions[f]) == d.name)
                clash("a function");
        const bool filtered =
            std::find(c.uses.filtered.begin(), c.uses.filtered.end(), s) != c.uses.filtered.end();
        if (who != nullptr) {
            bool taken = i.uniform_block && i.uniform_block_binding == first;
            for (const ShaderInterface::Buffer& b : i.buffers) taken = taken || b.binding == first;
            if (taken)
                throw Error(
                    std::string(who) + ": sampler '" + d.name + "' would take binding " +
                    std::to_string(first) +
                    ", which a buffer or the uniform block has; raise first_sampler_binding");
        }
        i.samplers.push_back({d.name, d.dimension, first++, d.components, filtered});
    }
}

/// The declarations of the interface's samplers: `uniform highp sampler3D name;` (GLSL ES) or
/// `layout(set = 0, binding = B) uniform sampler3D name;` (Vulkan).
std::string sampler_declarations(const ShaderInterface& i, bool vulkan) {
    std::string out;
    for (const ShaderInterface::Sampler& s : i.samplers) {
        const std::string type = "sampler" + std::to_string(s.dimension) + "D";
        out += vulkan ? "layout(set = 0, binding = " + std::to_string(s.binding) + ") uniform " +
                            type + " " + s.name + ";\n"
                      : "uniform highp " + type + " " + s.name + ";\n";
    }
    return out.empty() ? "" : out + "\n";
}

/// `layout(std430, set = 0, binding = N) readonly buffer Block {\n    float array[];\n};\n`.
std::string buffer_declaration(const ShaderInterface::Buffer& b) {
    const char* access = b.read && !b.write ? "readonly " : b.write && !b.read ? "writeonly " : "";
    return "layout(std430, set = " + std::to_string(b.set) +
           ", binding = " + std::to_string(b.binding) + ") " + access + "buffer " + b.block +
           " {\n    " + glsl_type(b.element) + " " + b.array + "[];\n};\n";
}

/// Declares the entry's parameters as locals, each component read from the flat float slot
/// that `read_slot(index)` names (inputs are laid out in parameter order, vectors by component).
template <class ReadSlot>
std::string unpack_params(const Function& entry, const EntryText& t, ReadSlot&& read_slot) {
    std::string out;
    std::uint32_t off = 0;
    for (std::size_t k = 0; k < entry.params.size(); ++k) {
        const Shape s = entry.params[k].shape;
        auto read = [&](std::uint32_t comp) { return from_float(s.type, read_slot(off + comp)); };
        std::string v;
        if (s.width == 1) {
            v = read(0);
        } else {
            v = glsl_type(s) + "(";
            for (std::uint32_t comp = 0; comp < s.width; ++comp)
                v += (comp ? ", " : "") + read(comp);
            v += ")";
        }
        out += "    " + glsl_type(s) + " " + t.input_names[k] + " = " + v + ";\n";
        off += s.width;
    }
    return out;
}

}  // namespace

EmittedShader emit_compute_shader(const Module& m, const Function& entry,
                                  const ComputeLayout& layout,
                                  const std::vector<std::string>& header) {
    if (!entry.entry) throw Error("emit_compute_shader: '" + entry.name + "' is not an entry");
    const Closure c = closure(m, {entry.id}, true);
    EmittedShader sh;
    ShaderInterface& i = sh.interface;
    i.stage = ShaderInterface::Stage::compute;
    i.workgroup_size = {layout.local_size_x, 1, 1};
    describe_ports(entry, i);
    const std::uint32_t n_in = i.input_floats, n_out = i.output_floats;
    if (n_out == 0) throw Error("emit_compute_shader: entry '" + entry.name + "' has no outputs");
    using Buffer = ShaderInterface::Buffer;
    if (n_in > 0)
        i.buffers.push_back({0, layout.input_binding, "BrumeInput", "brume_in", Shape{}, true,
                             false, Buffer::Holds::inputs, n_in});
    i.buffers.push_back({0, layout.output_binding, "BrumeOutput", "brume_out", Shape{}, false, true,
                         Buffer::Holds::outputs, n_out});
    describe_uniforms(m, c.uses.uniforms, true, layout.uniform_binding, i);
    if (!c.uses.samplers.empty() &&
        layout.first_sampler_binding <=
            std::max({layout.input_binding, layout.output_binding, layout.uniform_binding}))
        throw Error("emit_compute_shader: first_sampler_binding " +
                    std::to_string(layout.first_sampler_binding) +
                    " must lie above the buffer and uniform bindings");
    describe_samplers(m, c, layout.first_sampler_binding, i, "emit_compute_shader");

    std::string out = "#version 450\n";
    out += comment_block(header);
    out += "\nlayout(local_size_x = " + std::to_string(i.workgroup_size[0]) + ") in;\n\n";
    for (const Buffer& b : i.buffers) out += buffer_declaration(b);
    out += "\n";
    out += uniform_declarations(i);
    out += sampler_declarations(i, true);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    const std::string in_array = n_in > 0 ? i.buffers.front().array : "";
    const std::string& out_array = i.buffers.back().array;
    EntryText t = entry_text(m, entry, 1);
    out += "void main() {\n";
    out += "    uint id = gl_GlobalInvocationID.x;\n";
    out += "    if (id >= uint(" + out_array + ".length()) / " + std::to_string(n_out) +
           "u) return;\n";
    out += unpack_params(entry, t, [&](std::uint32_t slot) {
        return in_array + "[id * " + std::to_string(n_in) + "u + " + std::to_string(slot) + "u]";
    });
    out += t.statements;
    const std::vector<Type> types = flat_output_types(entry);
    for (std::uint32_t k = 0; k < n_out; ++k)
        out += "    " + out_array + "[id * " + std::to_string(n_out) + "u + " + std::to_string(k) +
               "u] = " + output_value(types[k], t.outputs[k]) + ";\n";
    out += "}\n";
    sh.glsl = std::move(out);
    return sh;
}

EmittedShader emit_es_fragment_shader(const Module& m, const Function& entry,
                                      const std::vector<std::string>& header) {
    if (!entry.entry) throw Error("emit_es_fragment_shader: '" + entry.name + "' is not an entry");
    const Closure c = closure(m, {entry.id}, true);
    EmittedShader sh;
    ShaderInterface& i = sh.interface;
    i.stage = ShaderInterface::Stage::fragment;
    describe_ports(entry, i);
    const std::uint32_t n_in = i.input_floats, n_out = i.output_floats;
    const std::uint32_t in_tex = (n_in + 3) / 4, out_tex = (n_out + 3) / 4;
    if (out_tex > 4) throw Error("emit_es_fragment_shader: more than 16 output components");
    for (std::uint32_t k = 0; k < in_tex; ++k)
        i.textures.push_back({"brume_in" + std::to_string(k), 4 * k});
    for (std::uint32_t k = 0; k < out_tex; ++k)
        i.targets.push_back({k, "brume_out" + std::to_string(k), 4 * k});
    describe_uniforms(m, c.uses.uniforms, false, 0, i);
    describe_samplers(m, c, in_tex, i);  // texture units after the input textures'

    std::string out = "#version 300 es\n";
    out += comment_block(header);
    out += "\nprecision highp float;\nprecision highp int;\n\n";
    for (const ShaderInterface::Texture& tx : i.textures)
        out += "uniform highp sampler2D " + tx.sampler + ";\n";
    for (const ShaderInterface::Target& tg : i.targets)
        out += "layout(location = " + std::to_string(tg.location) + ") out vec4 " + tg.name + ";\n";
    out += "\n";
    out += uniform_declarations(i);
    out += sampler_declarations(i, false);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    out += "void main() {\n";
    if (in_tex > 0) out += "    ivec2 brume_pixel = ivec2(gl_FragCoord.xy);\n";
    for (std::uint32_t k = 0; k < in_tex; ++k)
        out += "    vec4 brume_texel" + std::to_string(k) + " = texelFetch(" +
               i.textures[k].sampler + ", brume_pixel, 0);\n";
    out += unpack_params(entry, t, [](std::uint32_t slot) {
        return "brume_texel" + std::to_string(slot / 4) + "." + swizzle_letter(slot % 4);
    });
    out += t.statements;
    const std::vector<Type> types = flat_output_types(entry);
    for (const ShaderInterface::Target& tg : i.targets) {
        out += "    " + tg.name + " = vec4(";
        for (std::uint32_t comp = 0; comp < 4; ++comp) {
            const std::uint32_t f = tg.first_slot + comp;
            out += comp ? ", " : "";
            out += f < n_out ? output_value(types[f], t.outputs[f]) : "0.0";
        }
        out += ");\n";
    }
    out += "}\n";
    sh.glsl = std::move(out);
    return sh;
}

// ---- Pixel entries (emit.hpp) --------------------------------------------------------------

namespace {

/// Checks the pixel-entry interface: four int inputs, 1..4 output floats.
void check_pixel_entry(const Function& entry, const char* who) {
    if (!entry.entry) throw Error(std::string(who) + ": '" + entry.name + "' is not an entry");
    bool ok = entry.params.size() == 4;
    for (const Port& p : entry.params) ok = ok && p.shape.type == Type::Int && p.shape.width == 1;
    if (!ok)
        throw Error(std::string(who) + ": entry '" + entry.name +
                    "' must have exactly the inputs (int x, int y, int width, int height)");
    const std::uint32_t n_out = entry.flat_outputs();
    if (n_out == 0 || n_out > 4)
        throw Error(std::string(who) + ": entry '" + entry.name + "' has " + std::to_string(n_out) +
                    " output components (a pixel holds 1 to 4)");
}

/// `vec4(o0, o1, 0.0, 0.0)` of an entry's flat outputs.
std::string pixel_value(const Function& entry, const EntryText& t) {
    const std::vector<Type> types = flat_output_types(entry);
    std::string v = "vec4(";
    for (std::uint32_t c = 0; c < 4; ++c) {
        v += c ? ", " : "";
        v += c < types.size() ? output_value(types[c], t.outputs[c]) : "0.0";
    }
    return v + ")";
}

}  // namespace

EmittedShader emit_pixel_compute_shader(const Module& m, const Function& entry,
                                        const PixelComputeLayout& layout,
                                        const std::vector<std::string>& header) {
    check_pixel_entry(entry, "emit_pixel_compute_shader");
    const Closure c = closure(m, {entry.id}, true);
    if (layout.uniform_binding == layout.output_binding)
        throw Error("emit_pixel_compute_shader: uniform_binding and output_binding are both " +
                    std::to_string(layout.output_binding));
    EmittedShader sh;
    ShaderInterface& i = sh.interface;
    i.stage = ShaderInterface::Stage::compute;
    i.workgroup_size = {layout.local_size_x, layout.local_size_y, 1};
    describe_ports(entry, i);
    using Role = ShaderInterface::Role;
    i.push_constants = {{"width", Shape{Type::Int, 1}, 0, Role::image_width},
                        {"height", Shape{Type::Int, 1}, 4, Role::image_height}};
    i.push_constant_bytes = 8;
    i.buffers.push_back({0, layout.output_binding, "BrumePixels", "brume_pixels",
                         Shape{Type::Float, 4}, false, true,
                         ShaderInterface::Buffer::Holds::outputs, 4});
    // Module uniforms: members of a readonly std430 storage buffer (the runtime binds storage
    // buffers), at std430 offsets; the buffer's stride is its size in floats.
    if (!c.uses.uniforms.empty()) {
        std::uint32_t off = 0;
        for (std::uint32_t u : c.uses.uniforms) {
            const Shape s = m.uniforms[u].shape;
            const std::uint32_t align = s.width == 1 ? 4u : s.width == 2 ? 8u : 16u;
            off = (off + align - 1) / align * align;
            i.uniforms.push_back({m.uniforms[u].name, s, off, Role::value});
            off += 4u * s.width;
        }
        ShaderInterface::Buffer b{0,
                                  layout.uniform_binding,
                                  "BrumeUniforms",
                                  "",
                                  Shape{},
                                  true,
                                  false,
                                  ShaderInterface::Buffer::Holds::uniforms,
                                  (off + 15u) / 16u * 4u};
        i.buffers.push_back(b);
    }
    describe_samplers(m, c, layout.first_sampler_binding, i, "emit_pixel_compute_shader");

    std::string out = "#version 450\n";
    out += comment_block(header);
    out += "\nlayout(local_size_x = " + std::to_string(i.workgroup_size[0]) +
           ", local_size_y = " + std::to_string(i.workgroup_size[1]) + ") in;\n\n";
    out += "layout(push_constant) uniform BrumeImage {\n";
    for (const ShaderInterface::PushConstant& p : i.push_constants)
        out += "    " + glsl_type(p.shape) + " " + p.name + ";\n";
    out += "} brume_image;\n";
    out += buffer_declaration(i.buffers[0]) + "\n";
    if (!i.uniforms.empty()) {
        out += "layout(std430, set = 0, binding = " + std::to_string(layout.uniform_binding) +
               ") readonly buffer " + i.buffers[1].block + " {\n";
        for (const ShaderInterface::Uniform& u : i.uniforms)
            out += "    " + glsl_type(u.shape) + " " + u.name + ";\n";
        out += "};\n\n";
    }
    out += sampler_declarations(i, true);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    const std::vector<std::string>& in = t.input_names;
    const std::string& pixels = i.buffers[0].array;
    out += "void main() {\n";
    out += "    int " + in[0] + " = int(gl_GlobalInvocationID.x);\n";
    out += "    int " + in[1] + " = int(gl_GlobalInvocationID.y);\n";
    out += "    int " + in[2] + " = brume_image." + i.push_constants[0].name + ";\n";
    out += "    int " + in[3] + " = brume_image." + i.push_constants[1].name + ";\n";
    out += "    if (" + in[0] + " >= " + in[2] + " || " + in[1] + " >= " + in[3] + " || uint(" +
           in[1] + " * " + in[2] + " + " + in[0] + ") >= uint(" + pixels + ".length())) return;\n";
    out += t.statements;
    out += "    " + pixels + "[" + in[1] + " * " + in[2] + " + " + in[0] +
           "] = " + pixel_value(entry, t) + ";\n";
    out += "}\n";
    sh.glsl = std::move(out);
    return sh;
}

EmittedShader emit_pixel_es_fragment_shader(const Module& m, const Function& entry,
                                            const std::vector<std::string>& header,
                                            bool top_row_at_top) {
    check_pixel_entry(entry, "emit_pixel_es_fragment_shader");
    const Closure c = closure(m, {entry.id}, true);
    EmittedShader sh;
    ShaderInterface& i = sh.interface;
    i.stage = ShaderInterface::Stage::fragment;
    describe_ports(entry, i);
    using Role = ShaderInterface::Role;
    i.uniforms = {{"brume_width", Shape{Type::Int, 1}, 0, Role::image_width},
                  {"brume_height", Shape{Type::Int, 1}, 0, Role::image_height}};
    i.targets.push_back({0, "brume_pixel", 0});
    describe_uniforms(m, c.uses.uniforms, false, 0, i);
    describe_samplers(m, c, 0, i);

    std::string out = "#version 300 es\n";
    out += comment_block(header);
    out += "\nprecision highp float;\nprecision highp int;\n\n";
    out += "uniform int " + i.uniforms[0].name + ";\nuniform int " + i.uniforms[1].name + ";\n";
    out += "layout(location = 0) out vec4 " + i.targets[0].name + ";\n\n";
    out += uniform_declarations(i);
    out += sampler_declarations(i, false);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    const std::vector<std::string>& in = t.input_names;
    out += "void main() {\n";
    out += "    int " + in[0] + " = int(gl_FragCoord.x);\n";
    if (!top_row_at_top) out += "    int " + in[1] + " = int(gl_FragCoord.y);\n";
    out += "    int " + in[2] + " = " + i.uniforms[0].name + ";\n";
    out += "    int " + in[3] + " = " + i.uniforms[1].name + ";\n";
    if (top_row_at_top) out += "    int " + in[1] + " = " + in[3] + " - 1 - int(gl_FragCoord.y);\n";
    out += "    if (" + in[0] + " >= " + in[2] + " || " + in[1] + " >= " + in[3] + ") discard;\n";
    out += t.statements;
    out += "    " + i.targets[0].name + " = " + pixel_value(entry, t) + ";\n";
    out += "}\n";
    sh.glsl = std::move(out);
    return sh;
}

// ---- ShaderInterface (shader_interface.hpp) -------------------------------------------------

std::uint32_t ShaderInterface::groups_for(std::uint64_t n, int axis) const {
    const std::uint64_t size = workgroup_size.at(static_cast<std::size_t>(axis));
    return static_cast<std::uint32_t>((n + size - 1) / size);
}

const ShaderInterface::Buffer* ShaderInterface::buffer_at(std::uint32_t binding) const {
    for (const Buffer& b : buffers)
        if (b.set == 0 && b.binding == binding) return &b;
    return nullptr;
}

const ShaderInterface::PushConstant* ShaderInterface::push_constant(Role r) const {
    for (const PushConstant& p : push_constants)
        if (p.role == r) return &p;
    return nullptr;
}

const ShaderInterface::Uniform* ShaderInterface::uniform(Role r) const {
    for (const Uniform& u : uniforms)
        if (u.role == r) return &u;
    return nullptr;
}

}  // namespace brume::codegen
