// A job's inputs to a linked program of brume::gpu's GLES backend: each texture bound to its
// sampler and each uniform set, after checking the name, the element and the type against the
// program's active uniforms; then either every active uniform must have been given (strict) or
// the rest are reset to zero.
#include "gles_impl.hpp"

#include <algorithm>
#include <cctype>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

namespace brume::gpu {

using namespace gles_detail;

namespace {

// Components and scalar kind of a GL uniform type: 'f', 'i', 'u', 'b', or 's' for a sampler
// (2 for sampler2D, 3 for sampler3D), 'x' for anything this runtime does not set.
std::pair<char, int> type_shape(GLenum t) {
    switch (t) {
        case GL_FLOAT:
            return {'f', 1};
        case GL_FLOAT_VEC2:
            return {'f', 2};
        case GL_FLOAT_VEC3:
            return {'f', 3};
        case GL_FLOAT_VEC4:
            return {'f', 4};
        case GL_INT:
            return {'i', 1};
        case GL_INT_VEC2:
            return {'i', 2};
        case GL_INT_VEC3:
            return {'i', 3};
        case GL_INT_VEC4:
            return {'i', 4};
        case GL_UNSIGNED_INT:
            return {'u', 1};
        case GL_UNSIGNED_INT_VEC2:
            return {'u', 2};
        case GL_UNSIGNED_INT_VEC3:
            return {'u', 3};
        case GL_UNSIGNED_INT_VEC4:
            return {'u', 4};
        case GL_BOOL:
            return {'b', 1};
        case GL_BOOL_VEC2:
            return {'b', 2};
        case GL_BOOL_VEC3:
            return {'b', 3};
        case GL_BOOL_VEC4:
            return {'b', 4};
        case GL_SAMPLER_2D:
            return {'s', 2};
        case GL_SAMPLER_3D:
            return {'s', 3};
        default:
            return {'x', 0};
    }
}

std::string glsl_type(char kind, int n) {
    if (kind == 's') return n == 3 ? "sampler3D" : "sampler2D";
    if (kind == 'x') return "a type this runtime does not set";
    static const char* scalar[] = {"float", "int", "uint", "bool"};
    static const char* prefix[] = {"vec", "ivec", "uvec", "bvec"};
    const int k = kind == 'f' ? 0 : kind == 'i' ? 1 : kind == 'u' ? 2 : 3;
    return n == 1 ? scalar[k] : prefix[k] + std::to_string(n);
}

std::pair<char, int> value_shape(const uniform_value& v) {
    return std::visit(
        []<class T>(const T&) -> std::pair<char, int> {
            if constexpr (std::is_same_v<T, float>)
                return {'f', 1};
            else if constexpr (std::is_same_v<T, int>)
                return {'i', 1};
            else if constexpr (std::is_same_v<T, unsigned>)
                return {'u', 1};
            else if constexpr (std::is_same_v<T, bool>)
                return {'b', 1};
            else {
                using E = typename T::value_type;
                constexpr int n = int(std::tuple_size_v<T>);
                if constexpr (std::is_same_v<E, float>)
                    return {'f', n};
                else if constexpr (std::is_same_v<E, int>)
                    return {'i', n};
                else
                    return {'u', n};
            }
        },
        v);
}

// The GL internal format, format and type of an upload of `f`.
struct gl_format {
    GLenum internal, format, type;
};
gl_format gl_format_of(texel_format f) {
    switch (f) {
        case texel_format::r8:
            return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
        case texel_format::r16f:
            return {GL_R16F, GL_RED, GL_HALF_FLOAT};
        case texel_format::r32f:
            return {GL_R32F, GL_RED, GL_FLOAT};
        case texel_format::rgb32f:
            return {GL_RGB32F, GL_RGB, GL_FLOAT};
        case texel_format::rgba32f:
            break;
    }
    return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
}

}  // namespace

// The sampler uniform `name` of `prog`, checked to be a non-array sampler of `dims` (2 or 3);
// nullptr when the program has no such active uniform and the job is not strict.
const uniform_slot* gles_context::impl::sampler_slot(const fragment_job& job, const program& prog,
                                                     const std::string& name, int dims,
                                                     const std::string& step) const {
    auto it = prog.uniforms.find(name);
    if (it == prog.uniforms.end()) {
        if (job.strict)
            fail(error::kind::invalid_argument, step,
                 "the program has no active sampler named \"" + name + "\"");
        return nullptr;
    }
    const auto [kind, n] = type_shape(it->second.type);
    if (kind != 's' || n != dims || it->second.array)
        fail(error::kind::invalid_argument, step,
             "\"" + name + "\" is a " + glsl_type(kind, n) + (it->second.array ? " array" : "") +
                 " in the shader, not the " + glsl_type('s', dims) + " the job's texture needs");
    return &it->second;
}

void gles_context::impl::bind_textures(const fragment_job& job, const program& prog,
                                       texture_list& inputs, name_set& set_names) {
    // RGBA32F textures on units 0..T-1, then sampled textures on T..T+S-1, in job order.
    const std::string tstep = "bind textures";
    l->glPixelStorei(GL_UNPACK_ALIGNMENT, 1);  // rows of any width are tightly packed
    GLint unit = 0;
    for (const texture& t : job.textures) {
        const GLint u = unit++;
        if (!sampler_slot(job, prog, t.sampler, 2, tstep)) continue;
        GLuint name = 0;
        l->glGenTextures(1, &name);
        inputs.names.push_back(name);
        l->glActiveTexture(GLenum(GL_TEXTURE0 + u));
        l->glBindTexture(GL_TEXTURE_2D, name);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        l->glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, t.width, t.height);
        l->glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, t.width, t.height, GL_RGBA, GL_FLOAT,
                           t.rgba.data());
        l->glUniform1i(l->glGetUniformLocation(prog.handle, t.sampler.c_str()), u);
        check_gl(tstep + " (\"" + t.sampler + "\", " + std::to_string(t.width) + "x" +
                 std::to_string(t.height) + ")");
        set_names.insert(t.sampler);
    }
    std::vector<std::uint16_t> halves;
    for (const sampled_texture& s : job.sampled) {
        const GLint u = unit++;
        const texture_image& t = s.image;
        const int dims = t.dimensions == 3 ? 3 : 2;
        if (!sampler_slot(job, prog, s.sampler, dims, tstep)) continue;
        const GLenum target = dims == 3 ? GL_TEXTURE_3D : GL_TEXTURE_2D;
        const gl_format f = gl_format_of(t.format);
        const void* data = t.floats.data();
        if (t.format == texel_format::r8) data = t.unorm8.data();
        if (t.format == texel_format::r16f) {
            // Converted here rather than by the driver, so that both GPU paths hold the same
            // halves (Vulkan cannot convert) and a caller can predict them with to_half().
            halves.resize(t.floats.size());
            for (std::size_t k = 0; k < halves.size(); ++k) halves[k] = to_half(t.floats[k]);
            data = halves.data();
        }
        GLuint name = 0;
        l->glGenTextures(1, &name);
        inputs.names.push_back(name);
        l->glActiveTexture(GLenum(GL_TEXTURE0 + u));
        l->glBindTexture(target, name);
        const GLint filter = t.filter == texel_filter::linear ? GL_LINEAR : GL_NEAREST;
        l->glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
        l->glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
        l->glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        l->glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        if (dims == 3) {
            l->glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
            l->glTexStorage3D(target, 1, f.internal, t.width, t.height, t.depth);
            l->glTexSubImage3D(target, 0, 0, 0, 0, t.width, t.height, t.depth, f.format, f.type,
                               data);
        } else {
            l->glTexStorage2D(target, 1, f.internal, t.width, t.height);
            l->glTexSubImage2D(target, 0, 0, 0, t.width, t.height, f.format, f.type, data);
        }
        l->glUniform1i(l->glGetUniformLocation(prog.handle, s.sampler.c_str()), u);
        check_gl(tstep + " (\"" + s.sampler + "\", " + to_string(t.format) + " " +
                 std::to_string(t.width) + "x" + std::to_string(t.height) + "x" +
                 std::to_string(t.depth) + ")");
        set_names.insert(s.sampler);
    }
    l->glActiveTexture(GL_TEXTURE0);
}

void gles_context::impl::set_uniforms(const fragment_job& job, const program& prog,
                                      name_set& set_names) {
    const std::string ustep = "set uniforms";
    for (const uniform& u : job.uniforms) {
        std::string base = u.name;
        int element = 0;
        if (auto open = u.name.find('['); open != std::string::npos && u.name.back() == ']') {
            base = u.name.substr(0, open);
            const std::string idx = u.name.substr(open + 1, u.name.size() - open - 2);
            if (idx.empty() || idx.size() > 6 ||
                !std::all_of(idx.begin(), idx.end(),
                             [](unsigned char c) { return std::isdigit(c); }))
                fail(error::kind::invalid_argument, ustep,
                     "\"" + u.name + "\" is not a uniform name or name[index]");
            element = std::stoi(idx);
        }
        auto it = prog.uniforms.find(base);
        if (it == prog.uniforms.end()) {
            if (job.strict)
                fail(error::kind::invalid_argument, ustep,
                     "the program has no active uniform named \"" + base +
                         "\" (misspelt, or unused and removed by the compiler)");
            continue;
        }
        const uniform_slot& slot = it->second;
        if (element >= slot.size || (element > 0 && !slot.array))
            fail(error::kind::invalid_argument, ustep,
                 "\"" + u.name + "\" is out of range; \"" + base + "\" has " +
                     std::to_string(slot.size) + " element(s)");
        const auto [kind, n] = type_shape(slot.type);
        const auto [vkind, vn] = value_shape(u.value);
        const bool compatible =
            (kind == vkind && n == vn && kind != 's' && kind != 'x') ||
            (kind == 'b' && vn == n && (vkind == 'i' || vkind == 'u'));  // bvecN from ivecN
        if (!compatible)
            fail(error::kind::invalid_argument, ustep,
                 "\"" + u.name + "\" is " + glsl_type(kind, n) +
                     " in the shader but the value is " + glsl_type(vkind, vn));
        const GLint loc = l->glGetUniformLocation(prog.handle, u.name.c_str());
        std::visit(
            [&]<class T>(const T& v) {
                if constexpr (std::is_same_v<T, float>)
                    l->glUniform1fv(loc, 1, &v);
                else if constexpr (std::is_same_v<T, int>)
                    l->glUniform1iv(loc, 1, &v);
                else if constexpr (std::is_same_v<T, unsigned>)
                    l->glUniform1uiv(loc, 1, &v);
                else if constexpr (std::is_same_v<T, bool>)
                    l->glUniform1i(loc, v ? 1 : 0);
                else {
                    using E = typename T::value_type;
                    constexpr std::size_t m = std::tuple_size_v<T>;
                    const E* p = v.data();
                    if constexpr (std::is_same_v<E, float>) {
                        if constexpr (m == 2)
                            l->glUniform2fv(loc, 1, p);
                        else if constexpr (m == 3)
                            l->glUniform3fv(loc, 1, p);
                        else
                            l->glUniform4fv(loc, 1, p);
                    } else if constexpr (std::is_same_v<E, int>) {
                        if constexpr (m == 2)
                            l->glUniform2iv(loc, 1, p);
                        else if constexpr (m == 3)
                            l->glUniform3iv(loc, 1, p);
                        else
                            l->glUniform4iv(loc, 1, p);
                    } else {
                        if constexpr (m == 2)
                            l->glUniform2uiv(loc, 1, p);
                        else if constexpr (m == 3)
                            l->glUniform3uiv(loc, 1, p);
                        else
                            l->glUniform4uiv(loc, 1, p);
                    }
                }
            },
            u.value);
        check_gl(ustep + " (\"" + u.name + "\")");
        set_names.insert(slot.array ? base + "[" + std::to_string(element) + "]" : base);
    }
}

void gles_context::impl::check_all_set(const program& prog, const name_set& set_names) const {
    const std::string ustep = "set uniforms";
    std::string missing;
    for (const auto& [name, slot] : prog.uniforms) {
        for (GLint i = 0; i < (slot.array ? slot.size : 1); ++i) {
            const std::string n = slot.array ? name + "[" + std::to_string(i) + "]" : name;
            const bool given = set_names.count(n) || (slot.array && set_names.count(name));
            if (!given) missing += (missing.empty() ? "" : ", ") + n;
        }
    }
    if (!missing.empty())
        fail(
            error::kind::invalid_argument, ustep,
            "no value or texture for the active uniform(s) " + missing + " (fragment_job::strict)");
}

void gles_context::impl::reset_unset_uniforms(const fragment_job& job, const program& prog,
                                              const name_set& set_names) {
    const std::string ustep = "set uniforms";
    // Programs are cached, so a uniform keeps the last run's value unless reset: every run
    // starts from zeros, and an unset sampler reads a unit with no texture bound.
    for (const auto& [name, slot] : prog.uniforms) {
        const auto [kind, n] = type_shape(slot.type);
        const GLint count = slot.array ? slot.size : 1;
        for (GLint i = 0; i < count; ++i) {
            const std::string element = slot.array ? name + "[" + std::to_string(i) + "]" : name;
            if (set_names.count(element) || (slot.array && i == 0 && set_names.count(name)))
                continue;
            const GLint loc = l->glGetUniformLocation(prog.handle, element.c_str());
            static const GLfloat zf[4] = {};
            static const GLint zi[4] = {};
            static const GLuint zu[4] = {};
            switch (kind) {
                case 'f':
                    (n == 1   ? l->glUniform1fv
                     : n == 2 ? l->glUniform2fv
                     : n == 3 ? l->glUniform3fv
                              : l->glUniform4fv)(loc, 1, zf);
                    break;
                case 'i':
                case 'b':
                    (n == 1   ? l->glUniform1iv
                     : n == 2 ? l->glUniform2iv
                     : n == 3 ? l->glUniform3iv
                              : l->glUniform4iv)(loc, 1, zi);
                    break;
                case 'u':
                    (n == 1   ? l->glUniform1uiv
                     : n == 2 ? l->glUniform2uiv
                     : n == 3 ? l->glUniform3uiv
                              : l->glUniform4uiv)(loc, 1, zu);
                    break;
                case 's': {
                    // Units past the job's textures, one per sampler type: two types on one
                    // unit are an error at the draw.
                    const GLint u = GLint(job.textures.size() + job.sampled.size()) + (n == 3);
                    if (u < max_units) l->glUniform1i(loc, u);
                    break;
                }
                default:
                    break;
            }
        }
    }
    check_gl(ustep + " (resetting unset uniforms)");
}

}  // namespace brume::gpu
