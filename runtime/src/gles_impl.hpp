// What the files of the EGL + OpenGL ES 3 backend share: the entry points, the error helpers
// and gles_context::impl, whose steps they define.
//   gles_loader.cpp    opens libEGL and libGLESv2, fetches the entry points, names their codes
//   gles_display.cpp   the EGL display (the platform choice) and the ES 3 context on it
//   gles_program.cpp   compiles and links programs, quotes the info log, caches the programs
//   gles_uniforms.cpp  checks a job's textures and uniforms against the program, uploads the
//                      textures (RGBA32F and sampled 1D/2D/3D) and sets the uniforms
//   gles.cpp           the context: its limits, a job's checks, targets, draw, read back, run
// libEGL and libGLESv2 are opened with dlopen and every entry point fetched by name, so nothing
// here links against them and a machine without them gets error::kind::unavailable.
#pragma once

#define EGL_EGL_PROTOTYPES 0
#define GL_GLES_PROTOTYPES 0
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <brume/gpu/gles.hpp>

#include <cstddef>
#include <map>
#include <mutex>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace brume::gpu::gles_detail {

inline constexpr const char* api = "gles";

[[noreturn]] inline void fail(error::kind k, std::string step, std::string detail, int code = 0) {
    throw error(k, api, std::move(step), std::move(detail), code);
}

inline std::string str(const char* s) { return s ? std::string(s) : std::string(); }

// "EGL_BAD_ALLOC", "GL_INVALID_VALUE", "GL_FRAMEBUFFER_UNSUPPORTED"; a hex code when unknown.
std::string egl_error_name(EGLint e);
std::string gl_error_name(GLenum e);
std::string framebuffer_status_name(GLenum s);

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
    X(PFNGLCLEARCOLORPROC, glClearColor)                         \
    X(PFNGLCLEARPROC, glClear)                                   \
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
    X(PFNGLTEXSTORAGE3DPROC, glTexStorage3D)                     \
    X(PFNGLTEXSUBIMAGE3DPROC, glTexSubImage3D)                   \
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
    X(PFNGLREADPIXELSPROC, glReadPixels)                         \
    X(PFNGLFINISHPROC, glFinish)                                 \
    X(PFNGLGENQUERIESPROC, glGenQueries)                         \
    X(PFNGLDELETEQUERIESPROC, glDeleteQueries)                   \
    X(PFNGLBEGINQUERYPROC, glBeginQuery)                         \
    X(PFNGLENDQUERYPROC, glEndQuery)

#define BRUME_DECLARE(type, name) type name = nullptr;

struct libraries {
    BRUME_EGL_FUNCTIONS(BRUME_DECLARE)
    PFNEGLGETPROCADDRESSPROC eglGetProcAddress = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC eglGetPlatformDisplayEXT = nullptr;
    PFNEGLQUERYDEVICESEXTPROC eglQueryDevicesEXT = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC eglQueryDeviceStringEXT = nullptr;
    BRUME_GL_FUNCTIONS(BRUME_DECLARE)
    // EXT_disjoint_timer_query's 64-bit result; null where the library lacks it.
    void(GL_APIENTRYP glGetQueryObjectui64vEXT)(GLuint, GLenum, GLuint64*) = nullptr;
    std::string why;  // empty when everything loaded
};
#undef BRUME_DECLARE

// The process's libraries; `why` says what is missing when they cannot be used.
const libraries& gl_libraries();

// The step whose failures creating and checking the context report.
inline constexpr const char* context_step = "create an OpenGL ES 3 context";

// An active uniform of a linked program: gles_program.cpp reads them, gles_uniforms.cpp sets them.
struct uniform_slot {
    GLenum type = 0;
    GLint size = 1;      // array length
    bool array = false;  // declared as an array
};

}  // namespace brume::gpu::gles_detail

namespace brume::gpu {

// The context's state. Each step is defined in the file of its job (see the top of this file).
struct gles_context::impl {
    const gles_detail::libraries* l = nullptr;
    gles_info info;
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
    GLint max_size = 0;        // of the render targets
    GLint max_texture_2d = 0;  // GL_MAX_TEXTURE_SIZE
    GLint max_texture_3d = 0;  // GL_MAX_3D_TEXTURE_SIZE
    bool allow_float_linear = true;
    GLint max_units = 0;
    GLint max_targets = 1;  // min(GL_MAX_DRAW_BUFFERS, GL_MAX_COLOR_ATTACHMENTS)

    GLuint vertex_shader = 0;
    GLuint vao = 0;
    GLuint fbo = 0;
    GLuint timer = 0;             // the GL_TIME_ELAPSED_EXT query, when info.timer_query
    std::vector<GLuint> targets;  // the RGBA32F colour textures, attachment i = targets[i]
    int target_width = 0, target_height = 0;

    struct program {
        GLuint handle = 0;
        std::map<std::string, gles_detail::uniform_slot> uniforms;  // by base name (no "[0]")
    };
    std::map<std::string, program> programs;  // by source text
    static constexpr std::size_t max_cached_programs = 64;
    std::mutex mutex;

    impl() = default;
    impl(const impl&) = delete;
    impl& operator=(const impl&) = delete;
    ~impl();

    // gles.cpp: errors and the current context.
    void make_current(const std::string& step);
    void drain_gl_errors();
    void check_gl(const std::string& step);

    // Steps of the constructor, in order. gles_display.cpp:
    void open_display(const std::string& platform_option);
    void create_context();
    // gles.cpp:
    void read_capabilities(bool timer_queries);

    // gles_program.cpp: a compiled shader, a linked program with its active uniforms.
    GLuint compile(GLenum stage, const std::string& source, const std::string& step);
    const program& get_program(const std::string& source);

    // Steps of run(), in order (gles.cpp, except textures and uniforms: gles_uniforms.cpp).
    void check_job(const fragment_job& job, std::size_t out_floats) const;
    void ensure_targets(int w, int h, int n);
    using name_set = std::set<std::string>;  // "name" or "name[i]" given a value or a texture
    struct texture_list {
        const gles_detail::libraries* l;
        std::vector<GLuint> names;
        ~texture_list() {
            if (!names.empty()) l->glDeleteTextures(GLsizei(names.size()), names.data());
        }
    };
    const gles_detail::uniform_slot* sampler_slot(const fragment_job& job, const program& prog,
                                                  const std::string& name, int dims,
                                                  const std::string& step) const;
    void bind_textures(const fragment_job& job, const program& prog, texture_list& inputs,
                       name_set& set_names);
    void set_uniforms(const fragment_job& job, const program& prog, name_set& set_names);
    void check_all_set(const program& prog, const name_set& set_names) const;
    void reset_unset_uniforms(const fragment_job& job, const program& prog,
                              const name_set& set_names);
    fragment_stats draw(const fragment_job& job);
    void read_back(const fragment_job& job, std::span<float> out);

    fragment_stats run(const fragment_job& job, std::span<float> out);
};

}  // namespace brume::gpu
