// The EGL side of brume::gpu's GLES backend: which display (the platform that
// gles_options::platform or BRUME_EGL_PLATFORM asks for, or the first that works) and the
// OpenGL ES 3 context on it.
#include "gles_impl.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string_view>

namespace brume::gpu {

using namespace gles_detail;

namespace {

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

}  // namespace

void gles_context::impl::open_display(const std::string& platform_option) {
    // The platform asked for.
    std::string request = lower(platform_option);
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

    // The first display that initialises.
    const char* client = l->eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    l->eglGetError();  // without EGL_EXT_client_extensions the query fails: not an error here
    display_attempt a;
    std::string tried;
    auto attempt = [&](display_attempt next) {
        if (a.display != EGL_NO_DISPLAY) return;  // already have one
        if (next.display != EGL_NO_DISPLAY)
            a = next;
        else
            tried += "\n  " + next.why;
    };
    if (request == "surfaceless") attempt(try_surfaceless(*l, client));
    if (request == "device") attempt(try_device(*l, client, false));
    if (request == "default") attempt(try_default(*l));
    if (request == "auto") {
        attempt(try_device(*l, client, true));
        if (a.display == EGL_NO_DISPLAY) attempt(try_surfaceless(*l, client));
        // Software EGL devices come after surfaceless, and only when there are some.
        if (a.display == EGL_NO_DISPLAY && tried.find("device: no hardware") != std::string::npos)
            attempt(try_device(*l, client, false));
        if (a.display == EGL_NO_DISPLAY) attempt(try_default(*l));
    }
    if (a.display == EGL_NO_DISPLAY)
        fail(request == "auto" ? error::kind::unavailable : error::kind::not_found,
             "open an EGL display",
             (request == "auto" ? std::string("no EGL platform worked")
                                : source + "=\"" + request + "\" could not be used") +
                 ":" + tried);
    display = a.display;
    info.platform = a.platform;
    info.egl_device = a.device;
    info.egl_vendor = str(l->eglQueryString(display, EGL_VENDOR));
    info.egl_version = str(l->eglQueryString(display, EGL_VERSION));
}

void gles_context::impl::create_context() {
    const std::string cstep = context_step;
    if (!l->eglBindAPI(EGL_OPENGL_ES_API))
        fail(error::kind::unavailable, cstep,
             "eglBindAPI(EGL_OPENGL_ES_API) failed with " + egl_error_name(l->eglGetError()));
    const char* dext = l->eglQueryString(display, EGL_EXTENSIONS);
    const bool surfaceless = has_word(dext, "EGL_KHR_surfaceless_context");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!(surfaceless && has_word(dext, "EGL_KHR_no_config_context"))) {
        const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                                  surfaceless ? 0 : EGL_PBUFFER_BIT, EGL_NONE};
        EGLint n = 0;
        if (!l->eglChooseConfig(display, attribs, &config, 1, &n) || n < 1)
            fail(error::kind::unavailable, cstep,
                 "eglChooseConfig found no OpenGL ES 3 config (" +
                     egl_error_name(l->eglGetError()) + ")");
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
    context = l->eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
    if (context == EGL_NO_CONTEXT) {
        const EGLint e = l->eglGetError();
        fail(e == EGL_BAD_ALLOC ? error::kind::out_of_memory : error::kind::unavailable, cstep,
             "eglCreateContext failed with " + egl_error_name(e), e);
    }
    if (!surfaceless) {
        const EGLint pbuffer[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        surface = l->eglCreatePbufferSurface(display, config, pbuffer);
        if (surface == EGL_NO_SURFACE)
            fail(error::kind::failed, cstep,
                 "eglCreatePbufferSurface failed with " + egl_error_name(l->eglGetError()));
    }
    make_current(cstep);
}

}  // namespace brume::gpu
