// See spirv_interface.hpp. Opcode and enum values are from the SPIR-V 1.6 specification
// (sections 2.3 "Physical layout" and 3 "Binary form").
#include <brume/gpu/spirv_interface.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

namespace brume::gpu {

namespace {

constexpr std::uint32_t magic = 0x07230203;

enum op : std::uint32_t {
    op_entry_point = 15,
    op_execution_mode = 16,
    op_type_int = 21,
    op_type_float = 22,
    op_type_vector = 23,
    op_type_matrix = 24,
    op_type_image = 25,
    op_type_sampler = 26,
    op_type_sampled_image = 27,
    op_type_array = 28,
    op_type_runtime_array = 29,
    op_type_struct = 30,
    op_type_pointer = 32,
    op_constant = 43,
    op_variable = 59,
    op_decorate = 71,
    op_member_decorate = 72,
};

enum decoration : std::uint32_t {
    dec_block = 2,
    dec_buffer_block = 3,
    dec_array_stride = 6,
    dec_non_writable = 24,
    dec_non_readable = 25,
    dec_binding = 33,
    dec_descriptor_set = 34,
    dec_offset = 35,
};

enum storage_class : std::uint32_t {
    sc_uniform_constant = 0,
    sc_uniform = 2,
    sc_push_constant = 9,
    sc_storage_buffer = 12,
};

struct type_info {
    std::uint32_t opcode = 0;
    std::vector<std::uint32_t> operands;  // the words after the result id
};

struct reader {
    std::map<std::uint32_t, type_info> types;
    std::map<std::uint32_t, std::uint32_t> constants;  // 32-bit OpConstant values
    std::map<std::uint32_t, std::vector<std::pair<std::uint32_t, std::uint32_t>>> decorations;
    std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> member_offsets;
    // struct id -> member -> decorations without a value (NonWritable, NonReadable)
    std::map<std::uint32_t, std::map<std::uint32_t, std::vector<std::uint32_t>>> member_flags;
    std::map<std::uint32_t, std::array<std::uint32_t, 3>> local_sizes;  // by function id
    std::vector<std::uint32_t> entry_functions;                         // per entry point
    struct variable {
        std::uint32_t type, id, storage;
    };
    std::vector<variable> variables;

    std::optional<std::uint32_t> decoration_value(std::uint32_t id, std::uint32_t dec) const {
        auto it = decorations.find(id);
        if (it == decorations.end()) return std::nullopt;
        for (auto [d, v] : it->second)
            if (d == dec) return v;
        return std::nullopt;
    }
    bool decorated(std::uint32_t id, std::uint32_t dec) const {
        auto it = decorations.find(id);
        if (it == decorations.end()) return false;
        return std::any_of(it->second.begin(), it->second.end(),
                           [&](auto p) { return p.first == dec; });
    }
    const type_info* type(std::uint32_t id) const {
        auto it = types.find(id);
        return it == types.end() ? nullptr : &it->second;
    }

    // A lower bound of the size in bytes of a type in an explicitly laid-out block.
    std::uint32_t size_of(std::uint32_t id, int depth = 0) const {
        const type_info* t = type(id);
        if (!t || depth > 16) return 0;
        const auto& o = t->operands;
        switch (t->opcode) {
            case op_type_int:
            case op_type_float:
                return o.empty() ? 0 : o[0] / 8;
            case op_type_vector:
            case op_type_matrix:
                return o.size() < 2 ? 0 : o[1] * size_of(o[0], depth + 1);
            case op_type_array: {
                if (o.size() < 2) return 0;
                auto n = constants.find(o[1]);
                auto stride = decoration_value(id, dec_array_stride);
                if (n == constants.end()) return size_of(o[0], depth + 1);
                std::uint64_t s =
                    std::uint64_t(n->second) * (stride ? *stride : size_of(o[0], depth + 1));
                return s > 0xffffffffu ? 0xffffffffu : std::uint32_t(s);
            }
            case op_type_struct: {
                std::uint64_t end = 0;
                auto offsets = member_offsets.find(id);
                for (std::uint32_t m = 0; m < o.size(); ++m) {
                    std::uint64_t off = 0;
                    if (offsets != member_offsets.end()) {
                        auto f = offsets->second.find(m);
                        if (f != offsets->second.end()) off = f->second;
                    }
                    end = std::max(end, off + size_of(o[m], depth + 1));
                }
                return end > 0xffffffffu ? 0xffffffffu : std::uint32_t(end);
            }
            default:
                return 0;
        }
    }
};

// The GLSL name of a float image type's sampler ("sampler3D"), or "" when there is none.
std::string sampler_name(const spirv_binding& b) {
    static const char* dims[] = {"1D", "2D", "3D", "Cube", "2DRect", "Buffer"};
    if (b.image_dim > 5) return "";
    std::string s = std::string(b.image_float ? "sampler" : "isampler/usampler") +
                    dims[b.image_dim] + (b.image_multisampled ? "MS" : "") +
                    (b.image_arrayed ? "Array" : "") + (b.image_depth ? "Shadow" : "");
    return s;
}

// Fills the image fields and `what` of a UniformConstant binding whose type is `id`.
void describe_opaque(const reader& r, std::uint32_t id, spirv_binding& b) {
    const type_info* t = r.type(id);
    const std::uint32_t opcode = t ? t->opcode : 0;
    const type_info* image = nullptr;
    if (opcode == op_type_sampled_image && !t->operands.empty())
        image = r.type(t->operands[0]);
    else if (opcode == op_type_image)
        image = t;
    // OpTypeImage operands: sampled type, Dim, Depth, Arrayed, MS, Sampled, format, ...
    if (image && image->opcode == op_type_image && image->operands.size() >= 6) {
        const auto& o = image->operands;
        const type_info* sampled = r.type(o[0]);
        b.image_dim = o[1];
        b.image_depth = o[2] == 1;
        b.image_arrayed = o[3] != 0;
        b.image_multisampled = o[4] != 0;
        b.image_float = sampled && sampled->opcode == op_type_float;
    }
    if (opcode == op_type_sampled_image && image) {
        b.sampled_image = true;
        const std::string n = sampler_name(b);
        b.what = "combined image sampler" + (n.empty() ? std::string() : " (" + n + ")");
    } else if (opcode == op_type_image) {
        b.what = image && image->operands.size() >= 6 && image->operands[5] == 2 ? "storage image"
                                                                                 : "separate image";
    } else if (opcode == op_type_sampler) {
        b.what = "separate sampler";
    } else {
        b.what = "opaque resource (image, sampler or acceleration structure)";
    }
}

}  // namespace

std::optional<std::string> read_spirv_interface(std::span<const std::uint32_t> words,
                                                spirv_interface& out) {
    out = {};
    if (words.size() < 5)
        return "the module has " + std::to_string(words.size()) +
               " words; a SPIR-V header alone has 5";
    if (words[0] != magic) {
        if (words[0] == 0x03022307)
            return "the magic number is byte-swapped (0x03022307): the words were read with "
                   "the wrong endianness";
        char buf[64];
        std::snprintf(buf, sizeof buf, "the first word is 0x%08x, not the SPIR-V magic 0x07230203",
                      unsigned(words[0]));
        return std::string(buf);
    }
    out.version = words[1];
    const std::uint32_t bound = words[3];

    reader r;
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16;
        const std::uint32_t opcode = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size())
            return "malformed instruction at word " + std::to_string(i) + " (opcode " +
                   std::to_string(opcode) + ", word count " + std::to_string(count) + ")";
        std::span<const std::uint32_t> w = words.subspan(i, count);
        i += count;
        switch (opcode) {
            case op_entry_point:
                if (count >= 4) {
                    spirv_entry_point e;
                    e.execution_model = w[1];
                    // A nul-terminated UTF-8 literal packed little-end-first into words.
                    for (std::size_t k = 3; k < count; ++k) {
                        bool end = false;
                        for (int b = 0; b < 4; ++b) {
                            char c = char((w[k] >> (8 * b)) & 0xffu);
                            if (c == '\0') {
                                end = true;
                                break;
                            }
                            e.name += c;
                        }
                        if (end) break;
                    }
                    out.entry_points.push_back(std::move(e));
                    r.entry_functions.push_back(w[2]);
                }
                break;
            case op_type_int:
            case op_type_float:
            case op_type_vector:
            case op_type_matrix:
            case op_type_image:
            case op_type_sampler:
            case op_type_sampled_image:
            case op_type_array:
            case op_type_runtime_array:
            case op_type_struct:
            case op_type_pointer:
                if (count >= 2 && w[1] < bound)
                    r.types[w[1]] = {opcode, std::vector<std::uint32_t>(w.begin() + 2, w.end())};
                break;
            case op_constant:
                if (count == 4) r.constants[w[2]] = w[3];
                break;
            case op_variable:
                if (count >= 4) r.variables.push_back({w[1], w[2], w[3]});
                break;
            case op_decorate:
                if (count >= 3) r.decorations[w[1]].push_back({w[2], count >= 4 ? w[3] : 0});
                break;
            case op_execution_mode:
                if (count >= 6 && w[2] == 17)  // LocalSize x y z
                    r.local_sizes[w[1]] = {w[3], w[4], w[5]};
                break;
            case op_member_decorate:
                if (count >= 5 && w[3] == dec_offset) r.member_offsets[w[1]][w[2]] = w[4];
                if (count >= 4 && (w[3] == dec_non_writable || w[3] == dec_non_readable))
                    r.member_flags[w[1]][w[2]].push_back(w[3]);
                break;
            default:
                break;
        }
    }

    for (const auto& v : r.variables) {
        const type_info* ptr = r.type(v.type);
        std::uint32_t pointee = (ptr && ptr->opcode == op_type_pointer && ptr->operands.size() >= 2)
                                    ? ptr->operands[1]
                                    : 0;
        if (v.storage == sc_push_constant) {
            out.has_push_constants = true;
            out.push_constant_bytes = std::max(out.push_constant_bytes, r.size_of(pointee));
        }
        auto binding = r.decoration_value(v.id, dec_binding);
        if (!binding) continue;
        spirv_binding b;
        b.binding = *binding;
        if (auto set = r.decoration_value(v.id, dec_descriptor_set)) {
            b.set = *set;
            b.has_set = true;
        }
        std::uint32_t element = pointee;
        if (const type_info* t = r.type(pointee);
            t && (t->opcode == op_type_array || t->opcode == op_type_runtime_array) &&
            !t->operands.empty()) {
            b.arrayed = true;
            element = t->operands[0];
        }
        if (const type_info* st = r.type(element); st && st->opcode == op_type_struct) {
            const auto offsets = r.member_offsets.find(element);
            const auto flags = r.member_flags.find(element);
            bool all_nw = !st->operands.empty(), all_nr = !st->operands.empty();
            for (std::uint32_t m = 0; m < st->operands.size(); ++m) {
                std::uint32_t off = 0;
                if (offsets != r.member_offsets.end())
                    if (auto f = offsets->second.find(m); f != offsets->second.end())
                        off = f->second;
                b.member_offsets.push_back(off);
                std::vector<std::uint32_t> fl;
                if (flags != r.member_flags.end())
                    if (auto f = flags->second.find(m); f != flags->second.end()) fl = f->second;
                all_nw = all_nw && std::count(fl.begin(), fl.end(), dec_non_writable) > 0;
                all_nr = all_nr && std::count(fl.begin(), fl.end(), dec_non_readable) > 0;
                const type_info* mt = r.type(st->operands[m]);
                if (mt && mt->opcode == op_type_runtime_array)
                    b.runtime_array_stride =
                        r.decoration_value(st->operands[m], dec_array_stride).value_or(0);
            }
            b.non_writable = all_nw;
            b.non_readable = all_nr;
        }
        if (v.storage == sc_storage_buffer) {
            b.storage_buffer = true;
            b.what = "storage buffer";
        } else if (v.storage == sc_uniform) {
            b.storage_buffer = r.decorated(element, dec_buffer_block);
            b.what = b.storage_buffer ? "storage buffer" : "uniform buffer";
        } else if (v.storage == sc_uniform_constant) {
            describe_opaque(r, element, b);
        } else {
            b.what = "resource of storage class " + std::to_string(v.storage);
        }
        out.bindings.push_back(std::move(b));
    }
    for (std::size_t e = 0; e < out.entry_points.size() && e < r.entry_functions.size(); ++e)
        if (auto it = r.local_sizes.find(r.entry_functions[e]); it != r.local_sizes.end())
            out.entry_points[e].local_size = it->second;
    std::sort(out.bindings.begin(), out.bindings.end(), [](const auto& a, const auto& b) {
        return std::pair(a.set, a.binding) < std::pair(b.set, b.binding);
    });
    return std::nullopt;
}

}  // namespace brume::gpu
