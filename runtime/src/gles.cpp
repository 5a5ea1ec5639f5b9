// EGL + OpenGL ES 3 for brume::gpu. libEGL and libGLESv2 are opened with dlopen and every
// entry point fetched by name, so nothing here links against them and a machine without them
// gets error::kind::unavailable.
#define EGL_EGL_PROTOTYPES 0
#define GL_GLES_PROTOTYPES 0
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <brume/gpu/gles.hpp>

#include "dynlib.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

namespace brume::gpu {

namespace {

constexpr const char* api = "gles";

[[noreturn]] void fail(error::kind k, std::string step, std::string detail, int code = 0) {
    throw error(k, api, std::move(step), std::move(detail), code);
}

std::string hex(unsigned v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04X", v);
    return buf;
}

std::string egl_error_name(EGLint e) {
    switch (e) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE:
            return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP:
            return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW:
            return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST:
            return "EGL_CONTEXT_LOST";
        default:
            return "EGL error " + hex(unsigned(e));
    }
}

std::string gl_error_name(GLenum e) {
    switch (e) {
        case GL_NO_ERROR:
            return "GL_NO_ERROR";
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case 0x0507:
            return "GL_CONTEXT_LOST";
        default:
            return "GL error " + hex(e);
    }
}

std::string framebuffer_status_name(GLenum s) {
    switch (s) {
        case GL_FRAMEBUFFER_COMPLETE:
            return "GL_FRAMEBUFFER_COMPLETE";
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS:
            return "GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS";
        case GL_FRAMEBUFFER_UNSUPPORTED:
            return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
            return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        default:
            return "framebuffer status " + hex(s);
    }
}

bool has_word(const char* list, std::string_view word) {
    if (!list) return false;
    std::string_view s(list);
    for (std::size_t p = 0; (p = s.find(word, p)) != std::string_view::npos; p += word.size()) {
        const bool start = p == 0 || s[p - 1] == ' ';
        const bool end = p + word.size() == s.size() || s[p + word.size()] == ' ';
        if (start && end) return true;
    }
    return false;
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

// ---------------------------------------------------------------------------------------------
// Libraries and entry points, loaded once per process, never unloaded (see dynlib.hpp).
// ---------------------------------------------------------------------------------------------
#define BRUME_EGL_FUNCTIONS(X)                                 \
    X(PFNEGLGETERRORPROC, eglGetError)                         \
    X(PFNEGLQUERYSTRINGPROC, eglQueryString)                   \
    X(PFNEGLGETDISPLAYPROC, eglGetDisplay)                     \
    X(PFNEGLINITIALIZEPROC, eglInitialize)                     \
    X(PFNEGLTERMINATEPROC, eglTerminate)                       \
    X(PFNEGLBINDAPIPROC, eglBindAPI)                           \
    X(PFNEGLCHOOSECONFIGPROC, eglChooseConfig)                 \
    X(PFNEGLCREATECONTEXTPROC, eglCreateContext)               \
    X(PFNEGLDESTROYCONTEXTPROC, eglDestroyContext)             \
    X(PFNEGLMAKECURRENTPROC, eglMakeCurrent)                   \
    X(PFNEGLCREATEPBUFFERSURFACEPROC, eglCreatePbufferSurface) \
    X(PFNEGLDESTROYSURFACEPROC, eglDestroySurface)             \
    X(PFNEGLRELEASETHREADPROC, eglReleaseThread)

#define BRUME_GL_FUNCTIONS(X)                                    \
    X(PFNGLGETSTRINGPROC, glGetString)                           \
    X(PFNGLGETSTRINGIPROC, glGetStringi)                         \
    X(PFNGLGETINTEGERVPROC, glGetIntegerv)                       \
    X(PFNGLGETERRORPROC, glGetError)                             \
    X(PFNGLCREATESHADERPROC, glCreateShader)                     \
    X(PFNGLSHADERSOURCEPROC, glShaderSource)                     \
    X(PFNGLCOMPILESHADERPROC, glCompileShader)                   \
    X(PFNGLGETSHADERIVPROC, glGetShaderiv)                       \
    X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)             \
    X(PFNGLDELETESHADERPROC, glDeleteShader)                     \
    X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                   \
    X(PFNGLATTACHSHADERPROC, glAttachShader)                     \
    X(PFNGLDETACHSHADERPROC, glDetachShader)                     \
    X(PFNGLLINKPROGRAMPROC, glLinkProgram)                       \
    X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                     \
    X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)           \
    X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                   \
    X(PFNGLUSEPROGRAMPROC, glUseProgram)                         \
    X(PFNGLGETACTIVEUNIFORMPROC, glGetActiveUniform)             \
    X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)         \
    X(PFNGLUNIFORM1FVPROC, glUniform1fv)                         \
    X(PFNGLUNIFORM2FVPROC, glUniform2fv)                         \
    X(PFNGLUNIFORM3FVPROC, glUniform3fv)                         \
    X(PFNGLUNIFORM4FVPROC, glUniform4fv)                         \
    X(PFNGLUNIFORM1IVPROC, glUniform1iv)                         \
    X(PFNGLUNIFORM2IVPROC, glUniform2iv)                         \
    X(PFNGLUNIFORM3IVPROC, glUniform3iv)                         \
    X(PFNGLUNIFORM4IVPROC, glUniform4iv)                         \
    X(PFNGLUNIFORM1UIVPROC, glUniform1uiv)                       \
    X(PFNGLUNIFORM2UIVPROC, glUniform2uiv)                       \
    X(PFNGLUNIFORM3UIVPROC, glUniform3uiv)                       \
    X(PFNGLUNIFORM4UIVPROC, glUniform4uiv)                       \
    X(PFNGLUNIFORM1IPROC, glUniform1i)                           \
    X(PFNGLGENTEXTURESPROC, glGenTextures)                       \
    X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                 \
    X(PFNGLBINDTEXTUREPROC, glBindTexture)                       \
    X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                   \
    X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                   \
    X(PFNGLTEXSTORAGE2DPROC, glTexStorage2D)                     \
    X(PFNGLTEXSUBIMAGE2DPROC, glTexSubImage2D)                   \
    X(PFNGLPIXELSTOREIPROC, glPixelStorei)                       \
    X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)               \
    X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)         \
    X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)               \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)     \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus) \
    X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)               \
    X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)         \
    X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)               \
    X(PFNGLVIEWPORTPROC, glViewport)                             \
    X(PFNGLDISABLEPROC, glDisable)                               \
    X(PFNGLDRAWARRAYSPROC, glDrawArrays)                         \
    X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                       \
    X(PFNGLREADBUFFERPROC, glReadBuffer)                         \
    X(PFNGLREADPIXELSPROC, glReadPixels)

#define BRUME_DECLARE(type, name) type name = nullptr;

struct libraries {
    BRUME_EGL_FUNCTIONS(BRUME_DECLARE)
    PFNEGLGETPROCADDRESSPROC eglGetProcAddress = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC eglGetPlatformDisplayEXT = nullptr;
    PFNEGLQUERYDEVICESEXTPROC eglQueryDevicesEXT = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC eglQueryDeviceStringEXT = nullptr;
    BRUME_GL_FUNCTIONS(BRUME_DECLARE)
    std::string why;  // empty when everything loaded
};

const libraries& gl_libraries() {
    static const libraries l = [] {
        libraries r;
        std::string why;
        void* egl = detail::open_library({"libEGL.so.1", "libEGL.so"}, why);
        if (!egl) {
            r.why = "libEGL.so.1 could not be opened (" + why + ")";
            return r;
        }
        r.eglGetProcAddress = detail::symbol<PFNEGLGETPROCADDRESSPROC>(egl, "eglGetProcAddress");
        if (!r.eglGetProcAddress) {
            r.why = "libEGL has no eglGetProcAddress";
            return r;
        }
        auto egl_fn = [&](const char* name) -> void* {
            if (void* p = ::dlsym(egl, name)) return p;
            return reinterpret_cast<void*>(r.eglGetProcAddress(name));
        };
#define BRUME_LOAD_EGL(type, name) r.name = reinterpret_cast<type>(egl_fn(#name));
        BRUME_EGL_FUNCTIONS(BRUME_LOAD_EGL)
#undef BRUME_LOAD_EGL
#define BRUME_REQUIRE(type, name) \
    if (!r.name) r.why += std::string(r.why.empty() ? "missing: " : ", ") + #name;
        BRUME_EGL_FUNCTIONS(BRUME_REQUIRE)
        r.eglGetPlatformDisplayEXT =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl_fn("eglGetPlatformDisplayEXT"));
        r.eglQueryDevicesEXT =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(egl_fn("eglQueryDevicesEXT"));
        r.eglQueryDeviceStringEXT =
            reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(egl_fn("eglQueryDeviceStringEXT"));

        why.clear();
        void* gles = detail::open_library({"libGLESv2.so.2", "libGLESv2.so"}, why);
        auto gl_fn = [&](const char* name) -> void* {
            if (gles)
                if (void* p = ::dlsym(gles, name)) return p;
            return reinterpret_cast<void*>(r.eglGetProcAddress(name));
        };
#define BRUME_LOAD_GL(type, name) r.name = reinterpret_cast<type>(gl_fn(#name));
        BRUME_GL_FUNCTIONS(BRUME_LOAD_GL)
#undef BRUME_LOAD_GL
        BRUME_GL_FUNCTIONS(BRUME_REQUIRE)
#undef BRUME_REQUIRE
        if (!r.why.empty() && !gles) r.why += " (libGLESv2.so.2: " + why + ")";
        return r;
    }();
    return l;
}

// EGL displays are per-process singletons, shared by every context on them, and this runtime
// initialises each one once and never calls eglTerminate. Mesa 22's eglTerminate unloads the
// DRI driver (dlclose) and loses a few allocations on the way, which LeakSanitizer then reports
// with stacks into unmapped code that no suppression can name; keeping the display also saves
// re-initialising the driver (tens of ms) for each new context. Contexts and surfaces are still
// destroyed with their gles_context.
std::mutex display_mutex;
// A display, initialised, or the reason it could not be.
struct display_attempt {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
    std::string device;
    std::string why;
};

display_attempt initialise(const libraries& l, EGLDisplay d, display_attempt a, const char* how) {
    if (d == EGL_NO_DISPLAY) {
        a.why = a.platform + ": " + how + " gave EGL_NO_DISPLAY (" +
                egl_error_name(l.eglGetError()) + ")";
        return a;
    }
    std::lock_guard lock(display_mutex);
    EGLint major = 0, minor = 0;  // initialising an initialised display does nothing
    if (!l.eglInitialize(d, &major, &minor)) {
        a.why = a.platform + ": eglInitialize failed with " + egl_error_name(l.eglGetError());
        return a;
    }
    a.display = d;
    return a;
}

EGLDisplay platform_display(const libraries& l, EGLenum platform, void* native) {
    if (!l.eglGetPlatformDisplayEXT) return EGL_NO_DISPLAY;
    return l.eglGetPlatformDisplayEXT(platform, native, nullptr);
}

display_attempt try_surfaceless(const libraries& l, const char* client) {
    display_attempt a{EGL_NO_DISPLAY, "surfaceless", "", ""};
    if (!has_word(client, "EGL_MESA_platform_surfaceless")) {
        a.why = "surfaceless: EGL_MESA_platform_surfaceless is not offered";
        return a;
    }
    return initialise(l, platform_display(l, EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY), a,
                      "eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
}

// hardware_only: skip EGL devices that are software renderers (EGL_MESA_device_software).
display_attempt try_device(const libraries& l, const char* client, bool hardware_only) {
    display_attempt a{EGL_NO_DISPLAY, "device", "", ""};
    if (!has_word(client, "EGL_EXT_platform_device") || !l.eglQueryDevicesEXT ||
        !l.eglQueryDeviceStringEXT) {
        a.why = "device: EGL_EXT_platform_device / EGL_EXT_device_enumeration is not offered";
        return a;
    }
    EGLint n = 0;
    if (!l.eglQueryDevicesEXT(0, nullptr, &n) || n <= 0) {
        a.why = "device: eglQueryDevicesEXT found no EGL device";
        return a;
    }
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
    l.eglQueryDevicesEXT(n, devices.data(), &n);
    devices.resize(std::size_t(std::max(n, 0)));
    std::string whys;
    for (EGLDeviceEXT dev : devices) {
        const char* ext = l.eglQueryDeviceStringEXT(dev, EGL_EXTENSIONS);
        const bool software = has_word(ext, "EGL_MESA_device_software");
        if (hardware_only && software) continue;
        display_attempt b = a;
        b.device = software ? "software" : "hardware";
        if (has_word(ext, "EGL_EXT_device_drm"))
            if (const char* file = l.eglQueryDeviceStringEXT(dev, EGL_DRM_DEVICE_FILE_EXT))
                b.device = file;
        b = initialise(l, platform_display(l, EGL_PLATFORM_DEVICE_EXT, dev), b,
                       "eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT)");
        if (b.display != EGL_NO_DISPLAY) return b;
        whys += (whys.empty() ? "" : "; ") + b.why;
    }
    a.why = whys.empty() ? std::string("device: no ") + (hardware_only ? "hardware " : "") +
                               "EGL device among " + std::to_string(devices.size())
                         : whys;
    return a;
}

display_attempt try_default(const libraries& l) {
    display_attempt a{EGL_NO_DISPLAY, "default", "", ""};
    return initialise(l, l.eglGetDisplay(EGL_DEFAULT_DISPLAY), a,
                      "eglGetDisplay(EGL_DEFAULT_DISPLAY)");
}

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

// The runtime's vertex shader: one triangle that covers the viewport, vertices
// (-1,-1), (3,-1), (-1,3) from gl_VertexID, no attributes and no varyings.
constexpr const char* vertex_source = R"(#version 300 es
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

struct uniform_slot {
    GLenum type = 0;
    GLint size = 1;      // array length
    bool array = false;  // declared as an array
};

// Components and scalar kind of a GL uniform type: 'f', 'i', 'u', 'b', or 's' for sampler2D,
// 'x' for anything this runtime does not set.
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
            return {'s', 1};
        default:
            return {'x', 0};
    }
}

std::string glsl_type(char kind, int n) {
    if (kind == 's') return "sampler2D";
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

}  // namespace

// ---------------------------------------------------------------------------------------------
// The context
// ---------------------------------------------------------------------------------------------
struct gles_context::impl {
    const libraries* l = nullptr;
    gles_info info;
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
    GLint max_size = 0;
    GLint max_units = 0;
    GLint max_targets = 1;  // min(GL_MAX_DRAW_BUFFERS, GL_MAX_COLOR_ATTACHMENTS)

    GLuint vertex_shader = 0;
    GLuint vao = 0;
    GLuint fbo = 0;
    std::vector<GLuint> targets;  // the RGBA32F colour textures, attachment i = targets[i]
    int target_width = 0, target_height = 0;

    struct program {
        GLuint handle = 0;
        std::map<std::string, uniform_slot> uniforms;  // by base name (no "[0]")
    };
    std::map<std::string, program> programs;  // by source text
    static constexpr std::size_t max_cached_programs = 64;
    std::mutex mutex;

    impl() = default;
    impl(const impl&) = delete;
    impl& operator=(const impl&) = delete;
    ~impl() {
        if (!l) return;
        if (context != EGL_NO_CONTEXT) {
            if (l->eglMakeCurrent(display, surface, surface, context)) {
                for (auto& [src, p] : programs) l->glDeleteProgram(p.handle);
                if (vertex_shader) l->glDeleteShader(vertex_shader);
                if (vao) l->glDeleteVertexArrays(1, &vao);
                if (fbo) l->glDeleteFramebuffers(1, &fbo);
                if (!targets.empty()) l->glDeleteTextures(GLsizei(targets.size()), targets.data());
            }
            l->eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            l->eglDestroyContext(display, context);
        }
        if (surface != EGL_NO_SURFACE) l->eglDestroySurface(display, surface);
        l->eglReleaseThread();
    }

    void make_current(const std::string& step) {
        if (!l->eglMakeCurrent(display, surface, surface, context)) {
            const EGLint e = l->eglGetError();
            fail(e == EGL_CONTEXT_LOST ? error::kind::device_lost : error::kind::failed, step,
                 "eglMakeCurrent failed with " + egl_error_name(e), e);
        }
    }

    void drain_gl_errors() {
        for (int i = 0; i < 32 && l->glGetError() != GL_NO_ERROR; ++i) {
        }
    }
    void check_gl(const std::string& step) {
        const GLenum e = l->glGetError();
        if (e == GL_NO_ERROR) return;
        drain_gl_errors();
        const error::kind k = e == GL_OUT_OF_MEMORY ? error::kind::out_of_memory
                              : e == 0x0507         ? error::kind::device_lost
                                                    : error::kind::failed;
        fail(k, step, "glGetError returned " + gl_error_name(e), int(e));
    }

    GLuint compile(GLenum stage, const std::string& source, const std::string& step) {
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

    const program& get_program(const std::string& source) {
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
            l->glGetActiveUniform(p.handle, GLuint(i), GLsizei(name.size()), &length, &u.size,
                                  &u.type, name.data());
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

    // Steps of run(), in order.
    void check_job(const fragment_job& job, std::size_t out_floats) const;
    void ensure_targets(int w, int h, int n);
    using name_set = std::set<std::string>;  // "name" or "name[i]" given a value or a texture
    struct texture_list {
        const libraries* l;
        std::vector<GLuint> names;
        ~texture_list() {
            if (!names.empty()) l->glDeleteTextures(GLsizei(names.size()), names.data());
        }
    };
    void bind_textures(const fragment_job& job, const program& prog, texture_list& inputs,
                       name_set& set_names);
    void set_uniforms(const fragment_job& job, const program& prog, name_set& set_names);
    void check_all_set(const program& prog, const name_set& set_names) const;
    void reset_unset_uniforms(const fragment_job& job, const program& prog,
                              const name_set& set_names);
    void draw(const fragment_job& job);
    void read_back(const fragment_job& job, std::span<float> out);

    void run(const fragment_job& job, std::span<float> out);
};

// ---------------------------------------------------------------------------------------------
// One run: check the job, program, targets, textures, uniforms, draw, read back.
// ---------------------------------------------------------------------------------------------
void gles_context::impl::run(const fragment_job& job, std::span<float> out) {
    std::lock_guard lock(mutex);
    check_job(job, out.size());
    make_current("make the context current");
    drain_gl_errors();
    if (!info.color_buffer_float)
        fail(error::kind::unsupported, "check the device",
             info.renderer + " (" + info.version +
                 ") cannot render to RGBA32F: EXT_color_buffer_float is missing");

    const program& prog = get_program(job.source);
    l->glUseProgram(prog.handle);
    // The colour buffers first: creating them binds a texture, which must not displace inputs.
    ensure_targets(job.width, job.height, job.targets);
    texture_list inputs{l, {}};  // deleted when this run ends
    name_set set_names;
    bind_textures(job, prog, inputs, set_names);
    set_uniforms(job, prog, set_names);
    if (job.strict)
        check_all_set(prog, set_names);
    else
        reset_unset_uniforms(job, prog, set_names);
    draw(job);
    read_back(job, out);
}

void gles_context::impl::check_job(const fragment_job& job, std::size_t out_floats) const {
    const std::string step = "check the job";
    const auto invalid = [&](std::string why) { fail(error::kind::invalid_argument, step, why); };
    if (job.width < 1 || job.height < 1 || job.width > max_size || job.height > max_size)
        invalid("the target is " + std::to_string(job.width) + "x" + std::to_string(job.height) +
                "; each side must be in 1.." + std::to_string(max_size));
    if (job.targets < 1 || job.targets > max_targets)
        invalid(std::to_string(job.targets) + " render targets; " + info.renderer +
                " draws 1.." + std::to_string(max_targets));
    const std::size_t floats = std::size_t(job.width) * std::size_t(job.height) * 4 *
                               std::size_t(job.targets);
    if (out_floats != floats)
        invalid("the output span has " + std::to_string(out_floats) + " floats; " +
                std::to_string(job.targets) + " x " + std::to_string(job.width) + "x" +
                std::to_string(job.height) + " RGBA needs " + std::to_string(floats));
    if (job.textures.size() > std::size_t(max_units))
        invalid(std::to_string(job.textures.size()) + " textures; " + info.renderer + " has " +
                std::to_string(max_units) + " fragment texture units");
    for (const auto& t : job.textures) {
        if (t.width < 1 || t.height < 1 || t.width > max_size || t.height > max_size)
            invalid("texture \"" + t.sampler + "\" is " + std::to_string(t.width) + "x" +
                    std::to_string(t.height) + "; each side must be in 1.." +
                    std::to_string(max_size));
        const std::size_t n = std::size_t(t.width) * std::size_t(t.height) * 4;
        if (t.rgba.size() != n)
            invalid("texture \"" + t.sampler + "\" has " + std::to_string(t.rgba.size()) +
                    " floats; " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                    " RGBA needs " + std::to_string(n));
        if (std::count_if(job.textures.begin(), job.textures.end(),
                          [&](const texture& o) { return o.sampler == t.sampler; }) > 1)
            invalid("two textures are bound to the sampler \"" + t.sampler + "\"");
    }
}

void gles_context::impl::ensure_targets(int w, int h, int n) {
    if (!targets.empty() && target_width == w && target_height == h && int(targets.size()) == n)
        return;
    if (!targets.empty()) l->glDeleteTextures(GLsizei(targets.size()), targets.data());
    targets.assign(std::size_t(n), 0);
    l->glGenTextures(GLsizei(n), targets.data());
    for (GLuint t : targets) {
        l->glBindTexture(GL_TEXTURE_2D, t);
        l->glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
    }
    l->glBindTexture(GL_TEXTURE_2D, 0);  // never left where a sampler could read it
    check_gl("create " + std::to_string(n) + " " + std::to_string(w) + "x" + std::to_string(h) +
             " RGBA32F colour buffer(s)");
    target_width = w;
    target_height = h;
    if (!fbo) l->glGenFramebuffers(1, &fbo);
    l->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    std::vector<GLenum> attachments;
    for (int i = 0; i < max_targets; ++i)  // detach what an earlier run with more left
        l->glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D,
                                  i < n ? targets[std::size_t(i)] : 0, 0);
    for (int i = 0; i < n; ++i) attachments.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
    l->glDrawBuffers(GLsizei(n), attachments.data());
    const GLenum status = l->glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        l->glDeleteTextures(GLsizei(targets.size()), targets.data());
        targets.clear();
        fail(error::kind::unsupported, "create the RGBA32F framebuffer",
             framebuffer_status_name(status) + " on " + info.renderer +
                 ": RGBA32F is not colour-renderable (needs EXT_color_buffer_float)");
    }
    check_gl("attach the colour buffers");
}

void gles_context::impl::bind_textures(const fragment_job& job, const program& prog,
                                       texture_list& inputs, name_set& set_names) {
    // Textures on units 0..N-1 in job order.
    const std::string tstep = "bind textures";
    for (std::size_t i = 0; i < job.textures.size(); ++i) {
        const texture& t = job.textures[i];
        auto it = prog.uniforms.find(t.sampler);
        if (it == prog.uniforms.end()) {
            if (job.strict)
                fail(error::kind::invalid_argument, tstep,
                     "the program has no active sampler named \"" + t.sampler + "\"");
            continue;
        }
        if (it->second.type != GL_SAMPLER_2D || it->second.array)
            fail(error::kind::invalid_argument, tstep,
                 "\"" + t.sampler + "\" is a " +
                     glsl_type(type_shape(it->second.type).first,
                               type_shape(it->second.type).second) +
                     (it->second.array ? " array" : "") + ", not a sampler2D");
        GLuint name = 0;
        l->glGenTextures(1, &name);
        inputs.names.push_back(name);
        l->glActiveTexture(GLenum(GL_TEXTURE0 + i));
        l->glBindTexture(GL_TEXTURE_2D, name);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        l->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        l->glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, t.width, t.height);
        l->glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        l->glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, t.width, t.height, GL_RGBA, GL_FLOAT,
                           t.rgba.data());
        l->glUniform1i(l->glGetUniformLocation(prog.handle, t.sampler.c_str()), GLint(i));
        check_gl(tstep + " (\"" + t.sampler + "\", " + std::to_string(t.width) + "x" +
                 std::to_string(t.height) + ")");
        set_names.insert(t.sampler);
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
        fail(error::kind::invalid_argument, ustep,
             "no value or texture for the active uniform(s) " + missing +
                 " (fragment_job::strict)");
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
            const std::string element =
                slot.array ? name + "[" + std::to_string(i) + "]" : name;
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
                case 's':
                    if (GLint(job.textures.size()) < max_units)
                        l->glUniform1i(loc, GLint(job.textures.size()));
                    break;
                default:
                    break;
            }
        }
    }
    check_gl(ustep + " (resetting unset uniforms)");
}

void gles_context::impl::draw(const fragment_job& job) {
    l->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    l->glViewport(0, 0, job.width, job.height);
    l->glDisable(GL_BLEND);
    l->glDisable(GL_DEPTH_TEST);
    l->glDisable(GL_STENCIL_TEST);
    l->glDisable(GL_SCISSOR_TEST);
    l->glDisable(GL_DITHER);
    l->glDisable(GL_CULL_FACE);
    l->glBindVertexArray(vao);
    l->glDrawArrays(GL_TRIANGLES, 0, 3);
    check_gl("draw");
}

void gles_context::impl::read_back(const fragment_job& job, std::span<float> out) {
    const std::size_t per_target = std::size_t(job.width) * std::size_t(job.height) * 4;
    l->glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (int t = 0; t < job.targets; ++t) {
        l->glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + t));
        l->glReadPixels(0, 0, job.width, job.height, GL_RGBA, GL_FLOAT,
                        out.data() + std::size_t(t) * per_target);
    }
    l->glReadBuffer(GL_COLOR_ATTACHMENT0);
    check_gl("read back pixels (glReadPixels GL_RGBA/GL_FLOAT)");
}

gles_context::gles_context(const gles_options& options) : impl_(std::make_unique<impl>()) {
    const libraries& l = gl_libraries();
    if (!l.why.empty()) fail(error::kind::unavailable, "load EGL and OpenGL ES", l.why);
    impl& s = *impl_;
    s.l = &l;

    // Platform.
    std::string request = lower(options.platform);
    std::string source = "gles_options::platform";
    if (request.empty()) {
        const char* e = std::getenv("BRUME_EGL_PLATFORM");
        request = lower(e ? e : "");
        source = "BRUME_EGL_PLATFORM";
    }
    if (request.empty()) request = "auto";
    if (request != "auto" && request != "surfaceless" && request != "device" &&
        request != "default")
        fail(error::kind::invalid_argument, "choose the EGL platform",
             source + "=\"" + request + "\" is not one of surfaceless, device, default, auto");

    const char* client = l.eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    l.eglGetError();  // without EGL_EXT_client_extensions the query fails: not an error here
    display_attempt a;
    std::string tried;
    auto attempt = [&](display_attempt next) {
        if (a.display != EGL_NO_DISPLAY) return;  // already have one
        if (next.display != EGL_NO_DISPLAY)
            a = next;
        else
            tried += "\n  " + next.why;
    };
    if (request == "surfaceless") attempt(try_surfaceless(l, client));
    if (request == "device") attempt(try_device(l, client, false));
    if (request == "default") attempt(try_default(l));
    if (request == "auto") {
        attempt(try_device(l, client, true));
        if (a.display == EGL_NO_DISPLAY) attempt(try_surfaceless(l, client));
        // Software EGL devices come after surfaceless, and only when there are some.
        if (a.display == EGL_NO_DISPLAY && tried.find("device: no hardware") != std::string::npos)
            attempt(try_device(l, client, false));
        if (a.display == EGL_NO_DISPLAY) attempt(try_default(l));
    }
    if (a.display == EGL_NO_DISPLAY)
        fail(request == "auto" ? error::kind::unavailable : error::kind::not_found,
             "open an EGL display",
             (request == "auto" ? std::string("no EGL platform worked")
                                : source + "=\"" + request + "\" could not be used") +
                 ":" + tried);
    s.display = a.display;
    s.info.platform = a.platform;
    s.info.egl_device = a.device;
    s.info.egl_vendor = str(l.eglQueryString(s.display, EGL_VENDOR));
    s.info.egl_version = str(l.eglQueryString(s.display, EGL_VERSION));

    // Context.
    const std::string cstep = "create an OpenGL ES 3 context";
    if (!l.eglBindAPI(EGL_OPENGL_ES_API))
        fail(error::kind::unavailable, cstep,
             "eglBindAPI(EGL_OPENGL_ES_API) failed with " + egl_error_name(l.eglGetError()));
    const char* dext = l.eglQueryString(s.display, EGL_EXTENSIONS);
    const bool surfaceless = has_word(dext, "EGL_KHR_surfaceless_context");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!(surfaceless && has_word(dext, "EGL_KHR_no_config_context"))) {
        const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                                  surfaceless ? 0 : EGL_PBUFFER_BIT, EGL_NONE};
        EGLint n = 0;
        if (!l.eglChooseConfig(s.display, attribs, &config, 1, &n) || n < 1)
            fail(error::kind::unavailable, cstep,
                 "eglChooseConfig found no OpenGL ES 3 config (" + egl_error_name(l.eglGetError()) +
                     ")");
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
    s.context = l.eglCreateContext(s.display, config, EGL_NO_CONTEXT, context_attribs);
    if (s.context == EGL_NO_CONTEXT) {
        const EGLint e = l.eglGetError();
        fail(e == EGL_BAD_ALLOC ? error::kind::out_of_memory : error::kind::unavailable, cstep,
             "eglCreateContext failed with " + egl_error_name(e), e);
    }
    if (!surfaceless) {
        const EGLint pbuffer[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        s.surface = l.eglCreatePbufferSurface(s.display, config, pbuffer);
        if (s.surface == EGL_NO_SURFACE)
            fail(error::kind::failed, cstep,
                 "eglCreatePbufferSurface failed with " + egl_error_name(l.eglGetError()));
    }
    s.make_current(cstep);

    s.info.vendor = str(reinterpret_cast<const char*>(l.glGetString(GL_VENDOR)));
    s.info.renderer = str(reinterpret_cast<const char*>(l.glGetString(GL_RENDERER)));
    s.info.version = str(reinterpret_cast<const char*>(l.glGetString(GL_VERSION)));
    s.info.glsl_version =
        str(reinterpret_cast<const char*>(l.glGetString(GL_SHADING_LANGUAGE_VERSION)));
    int major = 0, minor = 0;
    if (std::sscanf(s.info.version.c_str(), "OpenGL ES %d.%d", &major, &minor) != 2 || major < 3)
        fail(error::kind::unavailable, cstep,
             "the context is \"" + s.info.version + "\", not OpenGL ES 3.0 or later");
    GLint extensions = 0;
    l.glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
    bool cbf = major > 3 || (major == 3 && minor >= 2);  // core in ES 3.2
    for (GLint i = 0; i < extensions && !cbf; ++i)
        if (const GLubyte* e = l.glGetStringi(GL_EXTENSIONS, GLuint(i)))
            cbf = std::string_view(reinterpret_cast<const char*>(e)) == "GL_EXT_color_buffer_float";
    s.info.color_buffer_float = cbf;

    GLint texture_size = 0, renderbuffer_size = 0, viewport[2] = {0, 0};
    l.glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texture_size);
    l.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer_size);
    l.glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    s.max_size = std::min({texture_size, renderbuffer_size, viewport[0], viewport[1]});
    l.glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &s.max_units);
    GLint draw_buffers = 1, attachments = 1;
    l.glGetIntegerv(GL_MAX_DRAW_BUFFERS, &draw_buffers);
    l.glGetIntegerv(GL_MAX_COLOR_ATTACHMENTS, &attachments);
    s.max_targets = std::max(1, std::min(draw_buffers, attachments));

    s.vertex_shader = s.compile(GL_VERTEX_SHADER, vertex_source, "compile the vertex shader");
    l.glGenVertexArrays(1, &s.vao);
    s.check_gl(cstep);
}

gles_context::~gles_context() = default;
gles_context::gles_context(gles_context&&) noexcept = default;
gles_context& gles_context::operator=(gles_context&&) noexcept = default;

const gles_info& gles_context::info() const noexcept { return impl_->info; }

std::vector<float> gles_context::run(const fragment_job& job) {
    std::vector<float> out(std::size_t(std::max(job.width, 0)) *
                           std::size_t(std::max(job.height, 0)) * 4 *
                           std::size_t(std::max(job.targets, 0)));
    run(job, out);
    return out;
}

void gles_context::run(const fragment_job& job, std::span<float> rgba) {
    if (!impl_) fail(error::kind::invalid_argument, "run", "the context was moved from");
    impl_->run(job, rgba);
}

}  // namespace brume::gpu
