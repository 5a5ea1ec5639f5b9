// EGL + OpenGL ES 3 for brume::gpu: the context and its runs. A run checks the job, takes the
// program, makes the colour targets, gives the program its textures and uniforms, draws one
// triangle over the viewport and reads the targets back. gles_impl.hpp lists the other files.
#include "gles_impl.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string_view>

namespace brume::gpu {

using namespace gles_detail;

namespace {

// The runtime's vertex shader: one triangle that covers the viewport, vertices
// (-1,-1), (3,-1), (-1,3) from gl_VertexID, no attributes and no varyings.
constexpr const char* vertex_source = R"(#version 300 es
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

}  // namespace

// ---------------------------------------------------------------------------------------------
// The context
// ---------------------------------------------------------------------------------------------
gles_context::impl::~impl() {
    if (!l) return;
    if (context != EGL_NO_CONTEXT) {
        if (l->eglMakeCurrent(display, surface, surface, context)) {
            for (auto& [src, p] : programs) l->glDeleteProgram(p.handle);
            if (vertex_shader) l->glDeleteShader(vertex_shader);
            if (vao) l->glDeleteVertexArrays(1, &vao);
            if (fbo) l->glDeleteFramebuffers(1, &fbo);
            if (timer) l->glDeleteQueries(1, &timer);
            if (!targets.empty()) l->glDeleteTextures(GLsizei(targets.size()), targets.data());
        }
        l->eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        l->eglDestroyContext(display, context);
    }
    if (surface != EGL_NO_SURFACE) l->eglDestroySurface(display, surface);
    l->eglReleaseThread();
}

void gles_context::impl::make_current(const std::string& step) {
    if (!l->eglMakeCurrent(display, surface, surface, context)) {
        const EGLint e = l->eglGetError();
        fail(e == EGL_CONTEXT_LOST ? error::kind::device_lost : error::kind::failed, step,
             "eglMakeCurrent failed with " + egl_error_name(e), e);
    }
}

void gles_context::impl::drain_gl_errors() {
    for (int i = 0; i < 32 && l->glGetError() != GL_NO_ERROR; ++i) {
    }
}

void gles_context::impl::check_gl(const std::string& step) {
    const GLenum e = l->glGetError();
    if (e == GL_NO_ERROR) return;
    drain_gl_errors();
    const error::kind k = e == GL_OUT_OF_MEMORY ? error::kind::out_of_memory
                          : e == 0x0507         ? error::kind::device_lost
                                                : error::kind::failed;
    fail(k, step, "glGetError returned " + gl_error_name(e), int(e));
}

// The limits and strings of the current context; refuses one older than OpenGL ES 3.0.
void gles_context::impl::read_capabilities(bool timer_queries) {
    const std::string cstep = context_step;
    info.vendor = str(reinterpret_cast<const char*>(l->glGetString(GL_VENDOR)));
    info.renderer = str(reinterpret_cast<const char*>(l->glGetString(GL_RENDERER)));
    info.version = str(reinterpret_cast<const char*>(l->glGetString(GL_VERSION)));
    info.glsl_version =
        str(reinterpret_cast<const char*>(l->glGetString(GL_SHADING_LANGUAGE_VERSION)));
    int major = 0, minor = 0;
    if (std::sscanf(info.version.c_str(), "OpenGL ES %d.%d", &major, &minor) != 2 || major < 3)
        fail(error::kind::unavailable, cstep,
             "the context is \"" + info.version + "\", not OpenGL ES 3.0 or later");
    GLint extensions = 0;
    l->glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
    bool cbf = major > 3 || (major == 3 && minor >= 2);  // core in ES 3.2
    bool float_linear = false;                           // an extension in every ES version
    bool has_timer = false;
    for (GLint i = 0; i < extensions; ++i)
        if (const GLubyte* e = l->glGetStringi(GL_EXTENSIONS, GLuint(i))) {
            const std::string_view name(reinterpret_cast<const char*>(e));
            cbf = cbf || name == "GL_EXT_color_buffer_float";
            float_linear = float_linear || name == "GL_OES_texture_float_linear";
            has_timer = has_timer || name == "GL_EXT_disjoint_timer_query";
        }
    info.color_buffer_float = cbf;
    info.float_linear = float_linear;
    info.timer_query = has_timer && timer_queries && l->glGetQueryObjectui64vEXT;
    if (info.timer_query) l->glGenQueries(1, &timer);

    GLint texture_size = 0, renderbuffer_size = 0, viewport[2] = {0, 0};
    l->glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texture_size);
    l->glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer_size);
    l->glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    max_size = std::min({texture_size, renderbuffer_size, viewport[0], viewport[1]});
    max_texture_2d = texture_size;
    l->glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max_texture_3d);
    l->glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &max_units);
    GLint draw_buffers = 1, attachments = 1;
    l->glGetIntegerv(GL_MAX_DRAW_BUFFERS, &draw_buffers);
    l->glGetIntegerv(GL_MAX_COLOR_ATTACHMENTS, &attachments);
    max_targets = std::max(1, std::min(draw_buffers, attachments));
}

// ---------------------------------------------------------------------------------------------
// One run: check the job, program, targets, textures, uniforms, draw, read back.
// ---------------------------------------------------------------------------------------------
fragment_stats gles_context::impl::run(const fragment_job& job, std::span<float> out) {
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
    const fragment_stats stats = draw(job);
    read_back(job, out);
    return stats;
}

void gles_context::impl::check_job(const fragment_job& job, std::size_t out_floats) const {
    const std::string step = "check the job";
    const auto invalid = [&](std::string why) { fail(error::kind::invalid_argument, step, why); };
    if (job.width < 1 || job.height < 1 || job.width > max_size || job.height > max_size)
        invalid("the target is " + std::to_string(job.width) + "x" + std::to_string(job.height) +
                "; each side must be in 1.." + std::to_string(max_size));
    if (job.targets < 1 || job.targets > max_targets)
        invalid(std::to_string(job.targets) + " render targets; " + info.renderer + " draws 1.." +
                std::to_string(max_targets));
    const std::size_t floats =
        std::size_t(job.width) * std::size_t(job.height) * 4 * std::size_t(job.targets);
    if (out_floats != floats)
        invalid("the output span has " + std::to_string(out_floats) + " floats; " +
                std::to_string(job.targets) + " x " + std::to_string(job.width) + "x" +
                std::to_string(job.height) + " RGBA needs " + std::to_string(floats));
    const std::size_t units = job.textures.size() + job.sampled.size();
    if (units > std::size_t(max_units))
        invalid(std::to_string(job.textures.size()) + " textures and " +
                std::to_string(job.sampled.size()) + " sampled textures; " + info.renderer +
                " has " + std::to_string(max_units) + " fragment texture units");
    std::set<std::string> samplers;
    auto once = [&](const std::string& sampler) {
        if (!samplers.insert(sampler).second)
            invalid("two textures are bound to the sampler \"" + sampler + "\"");
    };
    for (const auto& t : job.textures) {
        if (t.width < 1 || t.height < 1 || t.width > max_texture_2d || t.height > max_texture_2d)
            invalid("texture \"" + t.sampler + "\" is " + std::to_string(t.width) + "x" +
                    std::to_string(t.height) + "; each side must be in 1.." +
                    std::to_string(max_texture_2d));
        const std::size_t n = std::size_t(t.width) * std::size_t(t.height) * 4;
        if (t.rgba.size() != n)
            invalid("texture \"" + t.sampler + "\" has " + std::to_string(t.rgba.size()) +
                    " floats; " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                    " RGBA needs " + std::to_string(n));
        once(t.sampler);
    }
    for (const auto& s : job.sampled) {
        const texture_image& t = s.image;
        const std::string what = "sampled texture \"" + s.sampler + "\"";
        if (auto why = texture_image_problem(t, what, max_texture_2d, max_texture_3d); !why.empty())
            invalid(why);
        once(s.sampler);
        if (t.filter == texel_filter::linear && is_float32(t.format) &&
            !(info.float_linear && allow_float_linear))
            fail(error::kind::unsupported, step,
                 what + " asks for linear filtering of " + to_string(t.format) + ", which " +
                     (info.float_linear
                          ? std::string("gles_options::allow_float_linear = false "
                                        "forbids (core GLSL ES 3.00 has no "
                                        "OES_texture_float_linear)")
                          : info.renderer + " cannot do: OES_texture_float_linear is missing") +
                     "; use nearest and interpolate texelFetch results, or r16f or r8");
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

// EXT_disjoint_timer_query's values (core ES 3 has the query calls, not these targets).
constexpr GLenum time_elapsed = 0x88BF;  // GL_TIME_ELAPSED_EXT
constexpr GLenum gpu_disjoint = 0x8FBB;  // GL_GPU_DISJOINT_EXT

fragment_stats gles_context::impl::draw(const fragment_job& job) {
    l->glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    l->glViewport(0, 0, job.width, job.height);
    l->glDisable(GL_BLEND);
    l->glDisable(GL_DEPTH_TEST);
    l->glDisable(GL_STENCIL_TEST);
    l->glDisable(GL_SCISSOR_TEST);
    l->glDisable(GL_DITHER);
    l->glDisable(GL_CULL_FACE);
    l->glBindVertexArray(vao);
    fragment_stats stats;
    GLint disjoint = 0;
    if (timer) {
        // llvmpipe binds a new framebuffer at the next clear or draw, and the query must begin
        // after that: begun first, its begin goes into a scene with no tiles, no thread records
        // it, and the answer is the end timestamp itself (the monotonic clock since boot, seen
        // as 841 s for a 0.1 s draw on a machine 14 minutes up). The clear binds it first; the
        // draw covers every pixel, so it changes no result.
        l->glClearColor(0, 0, 0, 0);
        l->glClear(GL_COLOR_BUFFER_BIT);
        l->glGetIntegerv(gpu_disjoint, &disjoint);  // reading it clears it
        l->glBeginQuery(time_elapsed, timer);
    }
    const auto t0 = std::chrono::steady_clock::now();
    l->glDrawArrays(GL_TRIANGLES, 0, 3);
    if (timer) l->glEndQuery(time_elapsed);
    l->glFinish();
    stats.finish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    check_gl("draw");
    if (timer) {
        GLuint64 ns = 0;
        l->glGetQueryObjectui64vEXT(timer, GL_QUERY_RESULT, &ns);  // waits for the result
        l->glGetIntegerv(gpu_disjoint, &disjoint);
        check_gl("read the draw's timer query");
        if (!disjoint) stats.gpu_query_s = double(ns) * 1e-9;
        stats.gpu_verdict = judge_device_time(stats.gpu_query_s, stats.finish_s);
        if (stats.gpu_verdict == device_time_verdict::plausible) stats.gpu_s = stats.gpu_query_s;
    }
    return stats;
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
    s.allow_float_linear = options.allow_float_linear;
    s.open_display(options.platform);
    s.create_context();
    s.read_capabilities(options.timer_queries);
    s.vertex_shader = s.compile(GL_VERTEX_SHADER, vertex_source, "compile the vertex shader");
    l.glGenVertexArrays(1, &s.vao);
    s.check_gl(context_step);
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

fragment_stats gles_context::run(const fragment_job& job, std::span<float> rgba) {
    if (!impl_) fail(error::kind::invalid_argument, "run", "the context was moved from");
    return impl_->run(job, rgba);
}

}  // namespace brume::gpu
