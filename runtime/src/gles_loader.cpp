// libEGL and libGLESv2 for brume::gpu's GLES backend: opened with dlopen once per process,
// every entry point fetched by name, and the names of the error codes they return.
#include "gles_impl.hpp"

#include "dynlib.hpp"

#include <cstdio>

namespace brume::gpu::gles_detail {

namespace {

std::string hex(unsigned v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04X", v);
    return buf;
}

}  // namespace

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
        r.glGetQueryObjectui64vEXT = reinterpret_cast<decltype(r.glGetQueryObjectui64vEXT)>(
            gl_fn("glGetQueryObjectui64vEXT"));
        if (!r.why.empty() && !gles) r.why += " (libGLESv2.so.2: " + why + ")";
        return r;
    }();
    return l;
}

}  // namespace brume::gpu::gles_detail
