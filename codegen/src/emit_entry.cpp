// emit_entry.cpp - the shader-entry wrappers around the function printer: compute, GLSL ES
// fragment and pixel entries (see emit.hpp for their interfaces).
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

std::string uniform_declarations(const Module& m, const std::vector<std::uint32_t>& uniforms,
                                 bool vulkan, std::uint32_t binding) {
    if (uniforms.empty()) return "";
    std::string out;
    if (vulkan) {
        out += "layout(std140, set = 0, binding = " + std::to_string(binding) +
               ") uniform BrumeUniforms {\n";
        for (std::uint32_t u : uniforms)
            out += "    " + glsl_type(m.uniforms[u].shape) + " " + m.uniforms[u].name + ";\n";
        out += "};\n";
    } else {
        for (std::uint32_t u : uniforms)
            out += "uniform " + glsl_type(m.uniforms[u].shape) + " " + m.uniforms[u].name + ";\n";
    }
    return out + "\n";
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

std::string emit_compute_shader(const Module& m, const Function& entry, const ComputeLayout& layout,
                                const std::vector<std::string>& header) {
    if (!entry.entry) throw Error("emit_compute_shader: '" + entry.name + "' is not an entry");
    const Closure c = closure(m, {entry.id}, true);
    const std::uint32_t n_in = entry.flat_params();
    const std::uint32_t n_out = entry.flat_outputs();
    if (n_out == 0) throw Error("emit_compute_shader: entry '" + entry.name + "' has no outputs");
    std::string out = "#version 450\n";
    out += comment_block(header);
    out += "\nlayout(local_size_x = " + std::to_string(layout.local_size_x) + ") in;\n\n";
    if (n_in > 0)
        out += "layout(std430, set = 0, binding = " + std::to_string(layout.input_binding) +
               ") readonly buffer BrumeInput {\n    float brume_in[];\n};\n";
    out += "layout(std430, set = 0, binding = " + std::to_string(layout.output_binding) +
           ") writeonly buffer BrumeOutput {\n    float brume_out[];\n};\n\n";
    out += uniform_declarations(m, c.uses.uniforms, true, layout.uniform_binding);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    out += "void main() {\n";
    out += "    uint id = gl_GlobalInvocationID.x;\n";
    out += "    if (id >= uint(brume_out.length()) / " + std::to_string(n_out) + "u) return;\n";
    out += unpack_params(entry, t, [&](std::uint32_t slot) {
        return "brume_in[id * " + std::to_string(n_in) + "u + " + std::to_string(slot) + "u]";
    });
    out += t.statements;
    const std::vector<Type> types = flat_output_types(entry);
    for (std::uint32_t k = 0; k < n_out; ++k)
        out += "    brume_out[id * " + std::to_string(n_out) + "u + " + std::to_string(k) +
               "u] = " + output_value(types[k], t.outputs[k]) + ";\n";
    out += "}\n";
    return out;
}

std::string emit_es_fragment_shader(const Module& m, const Function& entry,
                                    const std::vector<std::string>& header) {
    if (!entry.entry) throw Error("emit_es_fragment_shader: '" + entry.name + "' is not an entry");
    const Closure c = closure(m, {entry.id}, true);
    const std::uint32_t n_in = entry.flat_params();
    const std::uint32_t n_out = entry.flat_outputs();
    const std::uint32_t in_tex = (n_in + 3) / 4, out_tex = (n_out + 3) / 4;
    if (out_tex > 4) throw Error("emit_es_fragment_shader: more than 16 output components");
    std::string out = "#version 300 es\n";
    out += comment_block(header);
    out += "\nprecision highp float;\nprecision highp int;\n\n";
    for (std::uint32_t k = 0; k < in_tex; ++k)
        out += "uniform highp sampler2D brume_in" + std::to_string(k) + ";\n";
    for (std::uint32_t k = 0; k < out_tex; ++k)
        out += "layout(location = " + std::to_string(k) + ") out vec4 brume_out" +
               std::to_string(k) + ";\n";
    out += "\n";
    out += uniform_declarations(m, c.uses.uniforms, false, 0);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    out += "void main() {\n";
    if (in_tex > 0) out += "    ivec2 brume_pixel = ivec2(gl_FragCoord.xy);\n";
    for (std::uint32_t k = 0; k < in_tex; ++k)
        out += "    vec4 brume_texel" + std::to_string(k) + " = texelFetch(brume_in" +
               std::to_string(k) + ", brume_pixel, 0);\n";
    out += unpack_params(entry, t, [](std::uint32_t slot) {
        return "brume_texel" + std::to_string(slot / 4) + "." + swizzle_letter(slot % 4);
    });
    out += t.statements;
    const std::vector<Type> types = flat_output_types(entry);
    for (std::uint32_t k = 0; k < out_tex; ++k) {
        out += "    brume_out" + std::to_string(k) + " = vec4(";
        for (std::uint32_t comp = 0; comp < 4; ++comp) {
            const std::uint32_t f = 4 * k + comp;
            out += comp ? ", " : "";
            out += f < n_out ? output_value(types[f], t.outputs[f]) : "0.0";
        }
        out += ");\n";
    }
    out += "}\n";
    return out;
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

std::string emit_pixel_compute_shader(const Module& m, const Function& entry,
                                      const PixelComputeLayout& layout,
                                      const std::vector<std::string>& header) {
    check_pixel_entry(entry, "emit_pixel_compute_shader");
    const Closure c = closure(m, {entry.id}, true);
    if (!c.uses.uniforms.empty())
        throw Error("emit_pixel_compute_shader: entry '" + entry.name +
                    "' uses uniforms; a pixel compute shader takes none (pass constants)");
    std::string out = "#version 450\n";
    out += comment_block(header);
    out += "\nlayout(local_size_x = " + std::to_string(layout.local_size_x) +
           ", local_size_y = " + std::to_string(layout.local_size_y) + ") in;\n\n";
    out +=
        "layout(push_constant) uniform BrumeImage {\n    int width;\n    int height;\n} "
        "brume_image;\n";
    out += "layout(std430, set = 0, binding = " + std::to_string(layout.output_binding) +
           ") writeonly buffer BrumePixels {\n    vec4 brume_pixels[];\n};\n\n";
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    const std::vector<std::string>& in = t.input_names;
    out += "void main() {\n";
    out += "    int " + in[0] + " = int(gl_GlobalInvocationID.x);\n";
    out += "    int " + in[1] + " = int(gl_GlobalInvocationID.y);\n";
    out += "    int " + in[2] + " = brume_image.width;\n";
    out += "    int " + in[3] + " = brume_image.height;\n";
    out += "    if (" + in[0] + " >= " + in[2] + " || " + in[1] + " >= " + in[3] + " || uint(" +
           in[1] + " * " + in[2] + " + " + in[0] + ") >= uint(brume_pixels.length())) return;\n";
    out += t.statements;
    out += "    brume_pixels[" + in[1] + " * " + in[2] + " + " + in[0] +
           "] = " + pixel_value(entry, t) + ";\n";
    out += "}\n";
    return out;
}

std::string emit_pixel_es_fragment_shader(const Module& m, const Function& entry,
                                          const std::vector<std::string>& header) {
    check_pixel_entry(entry, "emit_pixel_es_fragment_shader");
    const Closure c = closure(m, {entry.id}, true);
    std::string out = "#version 300 es\n";
    out += comment_block(header);
    out += "\nprecision highp float;\nprecision highp int;\n\n";
    out += "uniform int brume_width;\nuniform int brume_height;\n";
    out += "layout(location = 0) out vec4 brume_pixel;\n\n";
    out += uniform_declarations(m, c.uses.uniforms, false, 0);
    LibraryOptions none_opts;
    out += library_body(m, c, none_opts, true);

    EntryText t = entry_text(m, entry, 1);
    const std::vector<std::string>& in = t.input_names;
    out += "void main() {\n";
    out += "    int " + in[0] + " = int(gl_FragCoord.x);\n";
    out += "    int " + in[1] + " = int(gl_FragCoord.y);\n";
    out += "    int " + in[2] + " = brume_width;\n";
    out += "    int " + in[3] + " = brume_height;\n";
    out += "    if (" + in[0] + " >= " + in[2] + " || " + in[1] + " >= " + in[3] + ") discard;\n";
    out += t.statements;
    out += "    brume_pixel = " + pixel_value(entry, t) + ";\n";
    out += "}\n";
    return out;
}

}  // namespace brume::codegen
