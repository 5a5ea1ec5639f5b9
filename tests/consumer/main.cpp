// Uses brume through its installed package, as another project would: the headers natively,
// and the shaders brume_add_shaders generated at this project's build time (CMakeLists.txt),
// run on GLES with this file's own EGL + GLES 3 code, the embedded interface telling it what
// to bind.
//
// Checks (exit 1 on failure, 77 when no EGL/GLES 3 context with float render targets opens):
//   1. brume::hg_phase against its closed form;
//   2. the consumer's own kernel (ring_media.hpp: its density and pixel) natively and through
//      the embedded ring_pixel.frag agree: PSNR >= 90 dB, and a render of a density 2 % denser
//      fails that bound (the comparison can tell them apart);
//   3. the example scene's embedded noise.frag agrees with `brume render --backend native`
//      of the same scene file (written at build time): PSNR >= 90 dB.
// 90 dB is the bound brume's own GPU-versus-native scene tests use (docs/scenes.md): float
// renders of the same template on llvmpipe agree to 140-150 dB, while any change of a formula
// or a constant costs far more than the 10^-4.5 relative RMS error it allows.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <brume/brume.hpp>

#include "consumer_shaders.hpp"
#include "ring_media.hpp"

namespace {

constexpr double psnr_bound_db = 90.0;

struct image {
    int width = 0, height = 0;
    std::vector<float> rgba;  // row 0 first
};

/// PSNR of the RGB channels of `got` against `ref`, peak the largest reference value.
double psnr_rgb(const image& ref, const image& got, double* max_abs = nullptr,
                double* ref_peak = nullptr) {
    double peak = 0, se = 0, worst = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < ref.rgba.size(); ++k) {
        if (k % 4 == 3) continue;
        peak = std::max(peak, double(ref.rgba[k]));
        const double d = double(got.rgba[k]) - double(ref.rgba[k]);
        se += d * d;
        worst = std::max(worst, std::fabs(d));
        ++n;
    }
    if (max_abs) *max_abs = worst;
    if (ref_peak) *ref_peak = peak;
    if (se == 0) return INFINITY;
    return 10.0 * std::log10(peak * peak / (se / double(n)));
}

// ---- A minimal EGL surfaceless + GLES 3 context ----------------------------------------------

struct gles {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string why;  // empty when open

    gles() {
        auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!get_platform_display) {
            why = "no eglGetPlatformDisplayEXT";
            return;
        }
        display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
            why = "no surfaceless EGL display";
            return;
        }
        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                         EGL_OPENGL_ES3_BIT, EGL_NONE};
        EGLConfig config;
        EGLint count = 0;
        if (!eglBindAPI(EGL_OPENGL_ES_API) ||
            !eglChooseConfig(display, config_attribs, &config, 1, &count) || count < 1) {
            why = "no EGL config for OpenGL ES 3";
            return;
        }
        const EGLint context_attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
        context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
        if (context == EGL_NO_CONTEXT ||
            !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            why = "cannot create or bind an OpenGL ES 3 context";
            return;
        }
        const char* ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
        if (!ext || !std::strstr(ext, "GL_EXT_color_buffer_float")) why = "no EXT_color_buffer_float";
    }
    ~gles() {
        if (display != EGL_NO_DISPLAY) {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
            eglTerminate(display);
        }
    }
};

GLuint compile(GLenum stage, const char* text, const char* what) {
    GLuint s = glCreateShader(stage);
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        std::fprintf(stderr, "%s does not compile:\n%s\n", what, log);
        return 0;
    }
    return s;
}

/// Draws the embedded pixel fragment shader `sh` over a width x height RGBA32F target with a
/// full-screen triangle, every uniform set from the interface: the image size by its role,
/// the others from the values the header carries. Returns false (with a message) on failure.
bool run_fragment(const brume::embedded::shader& sh, int width, int height, image& out) {
    if (sh.kind != brume::embedded::kind::es_fragment || sh.sampler_count != 0) {
        std::fprintf(stderr, "%s: expected a GLSL ES fragment shader without textures\n", sh.file);
        return false;
    }
    static const char* vertex =
        "#version 300 es\n"
        "void main() {\n"
        "    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
        "    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);\n"
        "}\n";
    const std::string fragment(sh.text);
    GLuint vs = compile(GL_VERTEX_SHADER, vertex, "the vertex shader");
    GLuint fs = compile(GL_FRAGMENT_SHADER, fragment.c_str(), sh.file);
    if (!vs || !fs) return false;
    GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetProgramInfoLog(prog, sizeof log, nullptr, log);
        std::fprintf(stderr, "%s does not link:\n%s\n", sh.file, log);
        return false;
    }
    glUseProgram(prog);
    for (std::size_t k = 0; k < sh.uniform_count; ++k) {
        const brume::embedded::uniform& u = sh.uniforms[k];
        const GLint at = glGetUniformLocation(prog, u.name);
        if (at < 0) {
            std::fprintf(stderr, "%s: uniform %s of the interface is not active\n", sh.file, u.name);
            return false;
        }
        const std::string role = u.role, type = u.type;
        if (role == "image_width") glUniform1i(at, width);
        else if (role == "image_height") glUniform1i(at, height);
        else if (type == "int") glUniform1i(at, int(u.value[0]));
        else if (type == "float") glUniform1f(at, u.value[0]);
        else if (type == "vec3") glUniform3fv(at, 1, u.value);
        else {
            std::fprintf(stderr, "%s: uniform %s of type %s is not handled here\n", sh.file, u.name,
                         u.type);
            return false;
        }
    }
    GLuint tex = 0, fbo = 0, vao = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, width, height);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        std::fprintf(stderr, "RGBA32F framebuffer incomplete\n");
        return false;
    }
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glViewport(0, 0, width, height);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    out.width = width;
    out.height = height;
    out.rgba.assign(std::size_t(width) * height * 4, 0.0f);
    // Row gl_FragCoord.y = 0.5 first: the kernel's row 0 (emit_pixel_es_fragment_shader).
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out.rgba.data());
    const GLenum err = glGetError();
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
    glDeleteProgram(prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    if (err != GL_NO_ERROR) {
        std::fprintf(stderr, "%s: GL error 0x%x\n", sh.file, unsigned(err));
        return false;
    }
    return true;
}

/// The radiance of a little-endian PFM (bottom row first) as an image, row 0 first.
bool read_pfm(const char* path, image& img) {
    std::ifstream in(path, std::ios::binary);
    std::string type;
    double scale = 0;
    if (!(in >> type >> img.width >> img.height >> scale) || type != "PF" || scale >= 0) return false;
    in.get();
    img.rgba.assign(std::size_t(img.width) * img.height * 4, 0.0f);
    for (int row = img.height - 1; row >= 0; --row)
        for (int x = 0; x < img.width; ++x) {
            float rgb[3];
            if (!in.read(reinterpret_cast<char*>(rgb), sizeof rgb)) return false;
            std::copy(rgb, rgb + 3, &img.rgba[(std::size_t(row) * img.width + x) * 4]);
        }
    return true;
}

template <class Density>
image ring_native(int width, int height, Density density) {
    image img{width, height, std::vector<float>(std::size_t(width) * height * 4)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec4 v = consumer::ring_pixel<float>(x, y, width, height, density);
            std::copy(&v.x, &v.x + 4, &img.rgba[(std::size_t(y) * width + x) * 4]);
        }
    return img;
}

}  // namespace

int main() {
    int failures = 0;
    const float p = brume::hg_phase(0.5f, 0.8f);  // cos_theta = 0.5, g = 0.8
    const double expected = 0.0372112027522959;   // (1 - g²) / (4π (1 + g² - 2g cosθ)^1.5)
    std::printf("brume::hg_phase(0.5f, 0.8f) = %.9g (expected %.9g)\n", double(p), expected);
    if (!(std::fabs(double(p) - expected) <= 1e-6 * expected)) ++failures;

    // The embedded interface is the generator's: the ring's SPIR-V module is a pixel compute
    // module writing one vec4 per pixel at binding 0.
    const brume::embedded::shader& spv = consumer_shaders::ring_pixel_spv;
    const bool spv_ok = spv.word_count > 5 && spv.words[0] == 0x07230203u && spv.buffer_count == 1 &&
                        std::string(spv.buffers[0].holds) == "outputs" && spv.push_constant_bytes == 8;
    std::printf("ring_pixel.spv: %zu words, %s\n", spv.word_count, spv_ok ? "ok" : "UNEXPECTED");
    if (!spv_ok) ++failures;

    gles gl;
    if (!gl.why.empty()) {
        std::printf("SKIPPED: the GLES checks need EGL surfaceless + GLES 3 (%s)\n", gl.why.c_str());
        return failures ? 1 : 77;
    }

    // The consumer's own density, natively and through the generated shader.
    const int w = 64, h = 48;
    const image native = ring_native(w, h, [](const glm::vec3& q) { return consumer::ring_density<float>(q); });
    const image denser = ring_native(w, h, [](const glm::vec3& q) {
        return 1.02f * consumer::ring_density<float>(q);
    });
    image gpu;
    if (!run_fragment(consumer_shaders::ring_pixel_frag, w, h, gpu)) return 1;
    double max_abs = 0, peak = 0;
    const double ring_db = psnr_rgb(native, gpu, &max_abs, &peak);
    const double denser_db = psnr_rgb(denser, gpu);
    std::printf("ring_pixel (own density): GLES vs native %.1f dB (max abs %.3g, peak %.3g), "
                "vs a 2%% denser native render %.1f dB; bound %.0f dB\n",
                ring_db, max_abs, peak, denser_db, psnr_bound_db);
    if (!(ring_db >= psnr_bound_db)) ++failures;
    if (!(denser_db < psnr_bound_db)) ++failures;
    if (!(peak > 0.05)) ++failures;  // an empty image would agree trivially

    // The example scene: its embedded shader against brume's native render of the same file.
    image scene_native, scene_gpu;
    if (!read_pfm(CONSUMER_SCENE_NATIVE_PFM, scene_native)) {
        std::fprintf(stderr, "cannot read %s\n", CONSUMER_SCENE_NATIVE_PFM);
        return 1;
    }
    const brume::embedded::shader& scene = consumer_shaders::noise_frag;
    const brume::embedded::uniform* sw = scene.find_uniform("brume_width");
    if (!sw || int(sw->value[0]) != scene_native.width) {
        std::fprintf(stderr, "noise.frag: the header's image width differs from the render's\n");
        return 1;
    }
    if (!run_fragment(scene, scene_native.width, scene_native.height, scene_gpu)) return 1;
    const double scene_db = psnr_rgb(scene_native, scene_gpu, &max_abs);
    std::printf("noise scene: embedded GLES shader vs brume render --backend native %.1f dB "
                "(max abs %.3g); bound %.0f dB\n", scene_db, max_abs, psnr_bound_db);
    if (!(scene_db >= psnr_bound_db)) ++failures;

    std::printf("%s\n", failures ? "FAILED" : "passed");
    return failures ? 1 : 0;
}
