// embed.cpp - brume_add_shaders' outputs and the header embedding them (embed.hpp).
#include "brume/codegen/embed.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "brume/codegen/describe_trace.hpp"
#include "brume/codegen/emit.hpp"
#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "brume/codegen/shader_tools.hpp"

namespace brume::codegen::embed {

namespace {

const char* const known_formats[] = {"glsl", "spirv"};

bool is_identifier(const std::string& s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return true;
}

/// "cloud.frag" -> "cloud_frag"; a leading digit gets a '_'.
std::string identifier_of(const std::string& file) {
    std::string id;
    for (char c : file) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
    return id;
}

std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
        switch (c) {
            case '"':
                q += "\\\"";
                break;
            case '\\':
                q += "\\\\";
                break;
            case '\n':
                q += "\\n";
                break;
            case '\t':
                q += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\%03o", static_cast<unsigned>(c) & 0xffu);
                    q += buf;
                } else {
                    q += c;
                }
        }
    }
    return q + "\"";
}

/// Text as adjacent string literals, one per source line (readable in the header).
std::string text_literal(const std::string& text) {
    if (text.empty()) return "\"\"";
    std::string out;
    std::size_t at = 0;
    while (at < text.size()) {
        std::size_t end = text.find('\n', at);
        end = end == std::string::npos ? text.size() : end + 1;
        out += "\n    " + quoted(text.substr(at, end - at));
        at = end;
    }
    return out;
}

std::string float_literal(float v) {
    std::string s = format_float(v);
    if (s.find("uintBitsToFloat") != std::string::npos) return "0.0f";  // not a scene value
    return s + "f";
}

const char* role_name(ShaderInterface::Role r) {
    switch (r) {
        case ShaderInterface::Role::image_width:
            return "image_width";
        case ShaderInterface::Role::image_height:
            return "image_height";
        default:
            return "value";
    }
}

const char* holds_name(ShaderInterface::Buffer::Holds h) {
    switch (h) {
        case ShaderInterface::Buffer::Holds::outputs:
            return "outputs";
        case ShaderInterface::Buffer::Holds::uniforms:
            return "uniforms";
        default:
            return "inputs";
    }
}

std::string shape_name(Shape s) { return glsl_type(s); }

struct uniform_row {
    std::string name, type, storage;
    std::uint32_t offset = 0;
    std::string role;
};

/// The uniforms a runtime sets: GLES default-block uniforms or a compute module's block
/// members, and the push constants of a pixel compute module (image size) after them.
std::vector<uniform_row> uniform_rows(const ShaderInterface& i) {
    std::vector<uniform_row> rows;
    bool in_buffer = false;
    for (const ShaderInterface::Buffer& b : i.buffers)
        in_buffer = in_buffer || b.holds == ShaderInterface::Buffer::Holds::uniforms;
    const char* storage = i.uniform_block ? "block" : in_buffer ? "buffer" : "default";
    for (const ShaderInterface::Uniform& u : i.uniforms)
        rows.push_back({u.name, shape_name(u.shape), storage, u.offset, role_name(u.role)});
    for (const ShaderInterface::PushConstant& p : i.push_constants)
        rows.push_back({p.name, shape_name(p.shape), "push_constant", p.offset, role_name(p.role)});
    return rows;
}

}  // namespace

void check_formats(const std::vector<std::string>& formats) {
    if (formats.empty()) throw Error("no format asked for; the formats are: glsl, spirv");
    for (const std::string& f : formats) {
        bool ok = false;
        for (const char* k : known_formats) ok = ok || f == k;
        if (!ok) throw Error("unknown format '" + f + "'; the formats are: glsl, spirv");
    }
}

bool has_format(const std::vector<std::string>& formats, const std::string& f) {
    for (const std::string& x : formats)
        if (x == f) return true;
    return false;
}

std::string file_bytes(const item& it) {
    return it.spirv.empty() ? it.glsl : spirv_bytes(it.spirv);
}

std::string header(const std::string& ns, const std::vector<item>& items, bool part) {
    {
        std::size_t at = 0;
        for (;;) {
            const std::size_t end = ns.find("::", at);
            if (!is_identifier(ns.substr(at, end == std::string::npos ? end : end - at)))
                throw Error("namespace '" + ns + "' is not a C++ namespace name");
            if (end == std::string::npos) break;
            at = end + 2;
        }
    }
    std::string h;
    h += "// GENERATED by brume_add_shaders (brume " BRUME_CODEGEN_VERSION "); do not edit.\n";
    h += "// The shaders written next to this header, embedded with their interfaces; the types\n";
    h += "// are in <brume/embedded_shader.hpp> (docs/codegen.md, \"Shaders at build time\").\n";
    h += "#pragma once\n\n#include <cstddef>\n#include <cstdint>\n#include <iterator>\n\n"
         "#include <brume/embedded_shader.hpp>\n\n";
    h += "namespace " + ns + " {\n";
    std::set<std::string> ids;
    std::vector<std::string> all;
    for (const item& it : items) {
        const std::string id = identifier_of(it.file);
        if (!ids.insert(id).second)
            throw Error("two generated files are both named '" + id + "' in the header (" +
                        it.file + "); give the scenes or sets different names");
        all.push_back(id);
        const ShaderInterface& i = it.interface;
        h += "\n// ---- " + it.file + " (" + it.kind + ") ----\n";
        const bool spirv = !it.spirv.empty();
        if (spirv) {
            h += "inline constexpr std::uint32_t " + id + "_words[] = {";
            for (std::size_t k = 0; k < it.spirv.size(); ++k) {
                char buf[16];
                std::snprintf(buf, sizeof buf, "0x%08xu,", static_cast<unsigned>(it.spirv[k]));
                h += (k % 8 == 0 ? "\n    " : " ") + std::string(buf);
            }
            h += "\n};\n";
        } else {
            h += "inline constexpr char " + id + "_text[] =" + text_literal(it.glsl) + ";\n";
        }
        const std::vector<uniform_row> rows = uniform_rows(i);
        if (!rows.empty()) {
            h += "inline constexpr brume::embedded::uniform " + id + "_uniforms[] = {\n";
            for (const uniform_row& u : rows) {
                std::vector<float> v;
                for (const auto& [name, values] : it.values)
                    if (name == u.name) v = values;
                v.resize(4, 0.0f);
                h += "    {" + quoted(u.name) + ", " + quoted(u.type) + ", " + quoted(u.storage) +
                     ", " + std::to_string(u.offset) + ", " + quoted(u.role) + ", {" +
                     float_literal(v[0]) + ", " + float_literal(v[1]) + ", " + float_literal(v[2]) +
                     ", " + float_literal(v[3]) + "}},\n";
            }
            h += "};\n";
        }
        if (!i.samplers.empty()) {
            h += "inline constexpr brume::embedded::sampler " + id + "_samplers[] = {\n";
            for (const ShaderInterface::Sampler& s : i.samplers)
                h += "    {" + quoted(s.name) + ", " + std::to_string(s.dimension) + ", " +
                     std::to_string(s.binding) + ", " + std::to_string(s.components) + ", " +
                     (s.filtered ? "true" : "false") + "},\n";
            h += "};\n";
        }
        if (!i.buffers.empty()) {
            h += "inline constexpr brume::embedded::buffer " + id + "_buffers[] = {\n";
            for (const ShaderInterface::Buffer& b : i.buffers)
                h += "    {" + std::to_string(b.binding) + ", " + quoted(b.block) + ", " +
                     quoted(b.array) + ", " + quoted(holds_name(b.holds)) + ", " +
                     std::to_string(b.stride) + "},\n";
            h += "};\n";
        }
        auto list = [&](bool any, const char* suffix) {
            return any ? id + suffix + ", std::size(" + id + suffix + ")"
                       : std::string("nullptr, 0");
        };
        h += "inline constexpr brume::embedded::shader " + id + " = {\n";
        h += "    " + quoted(it.name) + ", " + quoted(it.file) +
             ", brume::embedded::kind::" + it.kind + ", " +
             quoted(it.kind == "snippet" ? "" : i.entry_point) + ",\n";
        h += spirv ? "    {}, " + id + "_words, std::size(" + id + "_words),\n"
                   : "    {" + id + "_text, sizeof " + id + "_text - 1}, nullptr, 0,\n";
        h += "    {" + std::to_string(i.workgroup_size[0]) + ", " +
             std::to_string(i.workgroup_size[1]) + ", " + std::to_string(i.workgroup_size[2]) +
             "},\n";
        h += "    " + list(!rows.empty(), "_uniforms") + ",\n";
        h += "    " + list(!i.samplers.empty(), "_samplers") + ",\n";
        h += "    " + list(!i.buffers.empty(), "_buffers") + ",\n";
        h += "    " + std::to_string(i.push_constant_bytes) + "};\n";
    }
    if (!part) {
        h += "\n/// Every shader of this header, in generation order.\n";
        h += "inline constexpr const brume::embedded::shader* all[] = {";
        for (std::size_t k = 0; k < all.size(); ++k) h += (k ? ", &" : "&") + all[k];
        h += "};\n";
    }
    h += "\n}  // namespace " + ns + "\n";
    return h;
}

std::vector<item> kernel_set(const std::string& name, const std::vector<std::string>& kernels,
                             const std::vector<std::string>& formats) {
    check_formats(formats);
    if (!is_identifier(name)) throw Error("kernel set name '" + name + "' is not an identifier");
    std::vector<item> out;
    if (has_format(formats, "glsl")) {
        Library lib = build_library(
            kernels,
            {name + ".glsl - GENERATED by brume_add_shaders from C++ kernel templates (brume's and "
                    "the project's); do not edit.",
             "No #version, precision, uniforms or main: paste after your own `#version 300 es` (or",
             "310 es, 450) and `precision highp float;` lines. The external functions declared",
             "below without a definition here are your shader's to define (docs/codegen.md)."});
        std::string what;
        const shader_tools::Check c = validate_library(lib, &what);
        if (!c.ok)
            throw Error("validation of the snippet '" + name + "' by " + what + " failed:\n" +
                        c.log);
        item it;
        it.name = name;
        it.file = name + ".glsl";
        it.kind = "snippet";
        it.glsl = lib.glsl;
        out.push_back(std::move(it));
    }
    if (has_format(formats, "spirv")) {
        item it;
        it.name = name;
        it.file = name + ".spv";
        it.kind = "spirv_kernels";
        it.spirv = build_spirv(kernels);  // validated
        // One entry point per kernel; the layout (bindings, record strides) is the first
        // kernel's when one was asked for, shaders/README.md's in general.
        if (kernels.size() == 1)
            it.interface = build_kernel_module(kernels[0]).compute.interface;
        else
            it.interface.entry_point = "";
        out.push_back(std::move(it));
    }
    return out;
}

namespace {

struct pixel_trace {
    std::unique_ptr<Module> module = std::make_unique<Module>();
    TracedKernel traced;
};

pixel_trace trace_pixel(const std::string& kernel) {
    if (find_kernel(kernel) == nullptr)
        throw Error("unknown kernel '" + kernel + "'; valid kernels: " + kernel_list());
    pixel_trace p;
    p.traced = trace_kernel(*p.module, kernel);
    return p;
}

bool pixel_shaped(const Function& entry) {
    if (entry.params.size() != 4) return false;
    for (const Port& q : entry.params)
        if (!(q.shape == Shape{Type::Int, 1})) return false;
    std::uint32_t floats = 0;
    for (const Port& o : entry.outputs) floats += o.shape.width;
    return floats <= 4;
}

}  // namespace

bool is_pixel_kernel(const std::string& kernel) {
    const pixel_trace p = trace_pixel(kernel);
    return pixel_shaped(*p.traced.entry);
}

std::vector<item> pixel_kernel(const std::string& kernel, const std::vector<std::string>& formats) {
    check_formats(formats);
    pixel_trace p = trace_pixel(kernel);
    if (!pixel_shaped(*p.traced.entry))
        throw Error("kernel '" + kernel +
                    "' is not a pixel entry: its parameters must be int x, int y, int width, int "
                    "height and its outputs at most 4 floats");
    const std::vector<std::string> missing = define_registered_externs(*p.module);
    if (!missing.empty()) {
        std::string names;
        for (const std::string& n : missing) names += (names.empty() ? "brume_" : ", brume_") + n;
        throw Error("kernel '" + kernel +
                    "' calls external functions that no registered "
                    "definition defines: " +
                    names + " (list a definition of each in the kernel list, docs/codegen.md)");
    }
    const std::vector<std::string> head = {
        "brume_" + kernel +
            " - GENERATED by brume_add_shaders from its C++ description; do not "
            "edit.",
        "Pixel entry layout: brume/codegen/emit.hpp (emit_pixel_*)."};
    std::vector<item> out;
    if (has_format(formats, "glsl")) {
        item it;
        it.name = kernel;
        it.file = kernel + ".frag";
        it.kind = "es_fragment";
        EmittedShader s = emit_pixel_es_fragment_shader(*p.module, *p.traced.entry, head);
        const shader_tools::Check c =
            shader_tools::check_glsl_es(s.glsl, shader_tools::Stage::Fragment);
        if (!c.ok)
            throw Error("glslang (GLSL ES 3.00) failed for kernel '" + kernel + "':\n" + c.log);
        it.glsl = std::move(s.glsl);
        it.interface = std::move(s.interface);
        out.push_back(std::move(it));
    }
    if (has_format(formats, "spirv")) {
        item it;
        it.name = kernel;
        it.file = kernel + ".spv";
        it.kind = "spirv_compute";
        EmittedShader s = emit_pixel_compute_shader(*p.module, *p.traced.entry, {}, head);
        std::string log;
        if (!shader_tools::compile_spirv(s.glsl, shader_tools::Stage::Compute,
                                         s.interface.entry_point, it.spirv, log))
            throw Error("glslang (Vulkan GLSL 450) failed for kernel '" + kernel + "':\n" + log);
        const shader_tools::Check v = shader_tools::validate_spirv(it.spirv);
        if (!v.ok) throw Error("spirv-val failed for kernel '" + kernel + "':\n" + v.log);
        it.interface = std::move(s.interface);
        out.push_back(std::move(it));
    }
    return out;
}

std::vector<std::string> registered_user_kernels() {
    std::vector<std::string> names;
    const std::vector<KernelInfo>& all = kernels();
    for (const KernelInfo& k : all)
        if (k.header.empty()) names.push_back(k.name);  // brume's own have their header
    return names;
}

namespace {

void write_whole(const std::filesystem::path& path, const std::string& bytes) {
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) throw Error("cannot write '" + tmp.string() + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error("cannot write '" + path.string() + "': " + ec.message());
}

}  // namespace

void write_outputs(const std::string& out_dir, const std::string& header_path,
                   const std::string& ns, const std::vector<item>& items, bool part) {
    const std::string h = header(ns, items, part);  // checks names before anything is written
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw Error("cannot create the directory '" + out_dir + "': " + ec.message());
    for (const item& it : items)
        write_whole(std::filesystem::path(out_dir) / it.file, file_bytes(it));
    const std::filesystem::path hp(header_path);
    if (hp.has_parent_path()) std::filesystem::create_directories(hp.parent_path(), ec);
    write_whole(hp, h);
}

int run_generator(int argc, const char* const* argv) {
    const std::string prog = argc > 0 ? argv[0] : "brume-shader-generator";
    try {
        std::string out_dir, header_path, ns, set;
        std::vector<std::string> kernels, entries, formats;
        bool part = false;
        for (int k = 1; k < argc; ++k) {
            const std::string a = argv[k];
            auto value = [&]() -> std::string {
                if (k + 1 >= argc) throw Error("option '" + a + "' needs a value");
                return argv[++k];
            };
            if (a == "--out-dir")
                out_dir = value();
            else if (a == "--header")
                header_path = value();
            else if (a == "--namespace")
                ns = value();
            else if (a == "--set")
                set = value();
            else if (a == "--kernel")
                kernels.push_back(value());
            else if (a == "--entry")
                entries.push_back(value());
            else if (a == "--format")
                formats.push_back(value());
            else if (a == "--part")
                part = true;
            else
                throw Error("unknown argument '" + a +
                            "'; valid options: --out-dir, --header, --namespace, --set, --kernel, "
                            "--entry, --format, --part");
        }
        if (out_dir.empty() || header_path.empty() || ns.empty())
            throw Error("--out-dir, --header and --namespace are required");
        check_formats(formats);
        if (set.empty() && !kernels.empty()) throw Error("--kernel needs --set NAME");
        std::vector<item> items;
        if (!set.empty()) {
            std::vector<std::string> names = kernels;
            for (const std::string& u : registered_user_kernels()) names.push_back(u);
            if (names.empty())
                throw Error("the set '" + set +
                            "' has no kernels: name brume kernels or register "
                            "your own with BRUME_SHADER_KERNELS (docs/codegen.md)");
            for (item& it : kernel_set(set, names, formats)) items.push_back(std::move(it));
        }
        for (const std::string& e : entries)
            for (item& it : pixel_kernel(e, formats)) items.push_back(std::move(it));
        write_outputs(out_dir, header_path, ns, items, part);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << prog << ": error: " << e.what() << "\n";
        return 2;
    }
}

}  // namespace brume::codegen::embed
