// Programs of brume::gpu's GLES backend: compiling the fragment shader, linking it with the
// runtime's vertex shader, the active uniforms of the result, and the driver's info log with
// the source lines it names when either step fails. Linked programs are cached by source.
#include "gles_impl.hpp"

#include <algorithm>
#include <cstring>
#include <regex>
#include <sstream>

namespace brume::gpu {

using namespace gles_detail;

namespace {

// Line numbers that a compiler's info log points at in source string 0. Mesa writes
// "0:12(5): error: ...", NVIDIA "0(12) : error C1008: ...", ANGLE and glslang
// "ERROR: 0:12: ...".
std::vector<int> log_lines(const std::string& log) {
    static const std::regex patterns[] = {
        std::regex(R"(^\s*(?:ERROR|WARNING|error|warning)?:?\s*0:(\d+)\(\d+\))"),
        std::regex(R"(^\s*(?:ERROR|WARNING):\s*0:(\d+):)"),
        std::regex(R"(^\s*0\((\d+)\)\s*:)"),
    };
    std::set<int> lines;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        for (const auto& re : patterns)
            if (std::regex_search(line, m, re)) {
                lines.insert(std::stoi(m[1].str()));
                break;
            }
    }
    return {lines.begin(), lines.end()};
}

std::string quote_lines(const std::string& source, const std::vector<int>& lines) {
    std::vector<std::string> text;
    std::istringstream in(source);
    for (std::string line; std::getline(in, line);) text.push_back(line);
    std::string out;
    for (int n : lines) {
        out += "\n  " + std::to_string(n) + " | ";
        if (n >= 1 && std::size_t(n) <= text.size()) out += text[std::size_t(n) - 1];
    }
    return out;
}

}  // namespace

GLuint gles_context::impl::compile(GLenum stage, const std::string& source,
                                   const std::string& step) {
    GLuint s = l->glCreateShader(stage);
    if (!s) fail(error::kind::failed, step, "glCreateShader returned 0");
    const char* text = source.c_str();
    const GLint length = GLint(source.size());
    l->glShaderSource(s, 1, &text, &length);
    l->glCompileShader(s);
    GLint ok = GL_FALSE, log_length = 0;
    l->glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok) return s;
    l->glGetShaderiv(s, GL_INFO_LOG_LENGTH, &log_length);
    std::string log(std::size_t(std::max(log_length, 1)), '\0');
    l->glGetShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    l->glDeleteShader(s);
    auto lines = log_lines(log);
    std::string detail = "glCompileShader failed; the info log says:\n" + log;
    if (!lines.empty()) detail += "\nat line(s):" + quote_lines(source, lines);
    throw shader_error(api, step, detail, log, lines);
}

const gles_context::impl::program& gles_context::impl::get_program(const std::string& source) {
    if (auto it = programs.find(source); it != programs.end()) return it->second;
    GLuint fs = compile(GL_FRAGMENT_SHADER, source, "compile fragment shader");
    program p;
    p.handle = l->glCreateProgram();
    l->glAttachShader(p.handle, vertex_shader);
    l->glAttachShader(p.handle, fs);
    l->glLinkProgram(p.handle);
    l->glDetachShader(p.handle, vertex_shader);
    l->glDetachShader(p.handle, fs);
    l->glDeleteShader(fs);
    GLint ok = GL_FALSE;
    l->glGetProgramiv(p.handle, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint log_length = 0;
        l->glGetProgramiv(p.handle, GL_INFO_LOG_LENGTH, &log_length);
        std::string log(std::size_t(std::max(log_length, 1)), '\0');
        l->glGetProgramInfoLog(p.handle, GLsizei(log.size()), nullptr, log.data());
        log.resize(std::strlen(log.c_str()));
        l->glDeleteProgram(p.handle);
        auto lines = log_lines(log);
        std::string detail = "glLinkProgram failed; the info log says:\n" + log;
        if (!lines.empty()) detail += "\nat line(s):" + quote_lines(source, lines);
        throw shader_error(api, "link program", detail, log, lines);
    }
    GLint count = 0, max_name = 0;
    l->glGetProgramiv(p.handle, GL_ACTIVE_UNIFORMS, &count);
    l->glGetProgramiv(p.handle, GL_ACTIVE_UNIFORM_MAX_LENGTH, &max_name);
    std::vector<char> name(std::size_t(std::max(max_name, 1)) + 1);
    for (GLint i = 0; i < count; ++i) {
        GLsizei length = 0;
        uniform_slot u;
        l->glGetActiveUniform(p.handle, GLuint(i), GLsizei(name.size()), &length, &u.size, &u.type,
                              name.data());
        std::string n(name.data(), std::size_t(std::max(length, 0)));
        if (l->glGetUniformLocation(p.handle, n.c_str()) < 0) continue;  // block member
        if (n.size() > 3 && n.ends_with("[0]")) {
            n.resize(n.size() - 3);
            u.array = true;
        }
        p.uniforms[n] = u;
    }
    check_gl("link program");
    if (programs.size() >= max_cached_programs) {
        for (auto& [src, q] : programs) l->glDeleteProgram(q.handle);
        programs.clear();
    }
    return programs.emplace(source, std::move(p)).first->second;
}

}  // namespace brume::gpu
