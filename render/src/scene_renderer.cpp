// scene_renderer.cpp - a scene rendered natively, on Vulkan and on GLES (scene_renderer.hpp).
#include "brume/render/scene_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include <brume/codegen/emit.hpp>
#include <brume/codegen/ir.hpp>
#include <brume/codegen/shader_tools.hpp>
#include <brume/codegen/symbolic.hpp>

namespace brume::render {

namespace {

using Role = codegen::ShaderInterface::Role;

/// The uniform value of `name` among the scene's tweakables; throws when it is missing.
const codegen::scene_uniform_value& value_of(const scene_program& p, const std::string& name) {
    for (const codegen::scene_uniform_value& v : p.uniforms)
        if (v.uniform == name) return v;
    throw codegen::Error("scene shader uniform '" + name + "' is not a tweakable of the scene");
}

const char* scene_shader_name(const scenes::scene& s) {
    return std::visit(
        [](const auto& m) -> const char* {
            using M = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<M, scenes::homogeneous_box>)
                return "scene_homogeneous";
            else if constexpr (std::is_same_v<M, scenes::height_fog>)
                return "scene_height_fog";
            else if constexpr (std::is_same_v<M, scenes::density_grid>)
                return "scene_grid";
            else
                return "scene_noise";
        },
        s.medium);
}

}  // namespace

namespace {

/// Fills img with pixel(x, y) -> vec4-like, rows handed out to `threads` threads (0 = all
/// cores) one at a time; `progress` (when set) gets the fraction of rows done, serialised.
template <class Pixel>
void fill_rows(image& img, unsigned threads, const progress_callback& progress, Pixel&& pixel) {
    const int width = img.width, height = img.height;
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max(height, 1)));
    std::atomic<int> next_row{0};
    std::atomic<int> rows_done{0};
    std::mutex report;
    auto work = [&]() {
        for (int y = next_row++; y < height; y = next_row++) {
            for (int x = 0; x < width; ++x) {
                const auto c = pixel(x, y);
                for (int k = 0; k < 4; ++k) img.pixel(x, y)[k] = float(c[k]);
            }
            const int done = ++rows_done;
            if (progress) {
                std::lock_guard<std::mutex> lock(report);
                progress(double(done) / double(height));
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
}

}  // namespace

std::vector<gpu::texture_image> scene_textures(const codegen::ShaderInterface& iface,
                                               const scenes::scene& s,
                                               std::vector<std::uint8_t>& bytes,
                                               std::vector<float>& table) {
    std::vector<gpu::texture_image> out;
    for (const codegen::ShaderInterface::Sampler& smp : iface.samplers) {
        if (smp.name == codegen::scene_emission_sampler && smp.dimension == 2) {
            const std::vector<glm::vec3> lut = scenes::emission_table(s);
            if (lut.empty())
                throw codegen::Error("scene shader reads an emission table the scene lacks");
            table.clear();
            for (const glm::vec3& c : lut) table.insert(table.end(), {c.x, c.y, c.z, 1.0f});
            gpu::texture_image t;
            t.dimensions = 2;
            t.width = int(lut.size());
            t.format = gpu::texel_format::rgba32f;
            t.filter = gpu::texel_filter::nearest;
            t.floats = table;
            out.push_back(t);
            continue;
        }
        const auto* g = std::get_if<scenes::density_grid>(&s.medium);
        if (smp.name != codegen::scene_grid_sampler || !g || smp.dimension != 3)
            throw codegen::Error("scene shader declares a sampler '" + smp.name +
                                 "' that the scene does not provide");
        gpu::texture_image t;
        t.dimensions = 3;
        t.width = g->dimensions[0];
        t.height = g->dimensions[1];
        t.depth = g->dimensions[2];
        switch (g->filter) {
            case scenes::grid_filter::exact:
                t.format = gpu::texel_format::r32f;
                t.filter = gpu::texel_filter::nearest;
                t.floats = g->densities;
                break;
            case scenes::grid_filter::linear_r16f:
                t.format = gpu::texel_format::r16f;
                t.filter = gpu::texel_filter::linear;
                t.floats = g->densities;
                break;
            case scenes::grid_filter::linear_r8: {
                const float scale = codegen::r8_grid_scale(*g);
                bytes.resize(g->densities.size());
                for (std::size_t k = 0; k < bytes.size(); ++k)
                    bytes[k] = unorm8_density(g->densities[k], scale);
                t.format = gpu::texel_format::r8;
                t.filter = gpu::texel_filter::linear;
                t.unorm8 = bytes;
                break;
            }
        }
        out.push_back(t);
    }
    return out;
}

image render_scene_native(const scenes::scene& s, unsigned threads,
                          const progress_callback& progress, scenes::form f) {
    const scenes::scene_values<float> v =
        scenes::bind_values<float>(s, scenes::literal_source<float>{});
    const std::vector<glm::vec3> table = scenes::emission_table(s);
    image img(s.image.width, s.image.height);
    fill_rows(img, threads, progress, [&](int x, int y) {
        return scenes::render_scene_pixel_native(s, v, table, x, y, f);
    });
    return img;
}

std::optional<image> render_scene_exact(const scenes::scene& s, unsigned threads) {
    if (!std::holds_alternative<scenes::homogeneous_box>(s.medium)) return std::nullopt;
    const auto v = scenes::bind_values<double>(s, scenes::literal_source<double>{});
    const std::vector<glm::vec3> table = scenes::emission_table(s);
    auto lut = [&](int k) { return glm::dvec3(table[std::size_t(k)]); };
    auto no_grid = [](const glm::dvec3&, const glm::dvec3&, const glm::dvec3&) { return 0.0; };
    image img(s.image.width, s.image.height);
    fill_rows(img, threads, {}, [&](int x, int y) {
        return scenes::render_scene_pixel<double>(s, v, x, y, img.width, img.height, no_grid, lut,
                                                  scenes::form::closed);
    });
    return img;
}

double_pixels::double_pixels(const scenes::scene& s)
    : s_(s),
      v_(scenes::bind_values<double>(s, scenes::literal_source<double>{})),
      table_(scenes::emission_table(s)) {
    const auto* g = std::get_if<scenes::density_grid>(&s.medium);
    voxels_ = g ? std::vector<double>(g->densities.begin(), g->densities.end())
                : std::vector<double>{0.0};
    view_ = {voxels_.data(), g ? g->dimensions[0] : 1, g ? g->dimensions[1] : 1,
             g ? g->dimensions[2] : 1};
}

glm::dvec4 double_pixels::operator()(int x, int y, scenes::form f) const {
    auto lut = [&](int k) { return glm::dvec3(table_[std::size_t(k)]); };
    auto grid = [&](const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) {
        return sample_grid_exact<double>(view_, p, lo, hi, view_.nx, view_.ny, view_.nz);
    };
    return scenes::render_scene_pixel<double>(s_, v_, x, y, s_.image.width, s_.image.height, grid,
                                              lut, f);
}

image render_scene_double(const scenes::scene& s, unsigned threads, scenes::form f,
                          const progress_callback& progress) {
    const double_pixels pixel(s);
    image img(s.image.width, s.image.height);
    fill_rows(img, threads, progress, [&](int x, int y) { return pixel(x, y, f); });
    return img;
}

scene_program scene_shaders(const scenes::scene& s, scenes::form f,
                            const codegen::PixelComputeLayout& layout) {
    codegen::Module m;
    codegen::Function& entry = codegen::trace_scene(m, s, f);
    scene_program p;
    p.shaders = compile_pixel_shaders(m, entry, scene_shader_name(s), layout);
    p.uniforms = codegen::scene_uniform_values(s);
    return p;
}

scene_program general_scene_shaders(const scenes::scene& s,
                                    const codegen::PixelComputeLayout& layout) {
    codegen::Module m;
    codegen::Function& entry = codegen::trace_general_scene(m, s);
    scene_program p;
    p.shaders = compile_pixel_shaders(m, entry, "scene_general", layout);
    p.uniforms = codegen::general_uniform_values(s);
    p.strict_uniforms = false;
    return p;
}

image run_scene_vulkan(gpu::vulkan_context& vk, const scene_program& p, const scenes::scene& s,
                       double* seconds, const char** method) {
    const codegen::ShaderInterface& iface = p.shaders.compute.interface;
    const int width = s.image.width, height = s.image.height;
    image img(width, height);
    gpu::compute_job job;
    job.spirv = p.shaders.spirv;
    job.entry_point = iface.entry_point;
    const auto* out = iface.buffer_at(0);
    if (!out || out->holds != codegen::ShaderInterface::Buffer::Holds::outputs)
        throw codegen::Error("scene compute interface: expected the pixel buffer at binding 0");
    job.buffers = {gpu::out(img.rgba)};
    // The tweakables: a readonly storage buffer at the interface's offsets.
    std::vector<std::byte> uniforms;
    for (const codegen::ShaderInterface::Buffer& b : iface.buffers) {
        if (b.holds != codegen::ShaderInterface::Buffer::Holds::uniforms) continue;
        if (b.binding != 1)
            throw codegen::Error("scene compute interface: uniforms expected at binding 1");
        uniforms.assign(std::size_t(b.stride) * 4, std::byte{0});
        for (const codegen::ShaderInterface::Uniform& u : iface.uniforms) {
            const codegen::scene_uniform_value& v = value_of(p, u.name);
            if (v.integer)
                std::memcpy(uniforms.data() + u.offset, &v.int_value, sizeof v.int_value);
            else
                std::memcpy(uniforms.data() + u.offset, v.floats.data(), v.floats.size() * 4);
        }
        job.buffers.push_back(gpu::in(uniforms));
    }
    std::vector<std::uint8_t> bytes;
    std::vector<float> table;
    const std::vector<gpu::texture_image> textures = scene_textures(iface, s, bytes, table);
    for (std::size_t k = 0; k < textures.size(); ++k)
        job.images.push_back({iface.samplers[k].binding, textures[k]});
    job.push_constants.assign(iface.push_constant_bytes, std::byte{0});
    auto put = [&](Role r, std::int32_t value) {
        const auto* pc = iface.push_constant(r);
        if (!pc) throw codegen::Error("scene compute interface: no image size push constant");
        std::memcpy(job.push_constants.data() + pc->offset, &value, sizeof value);
    };
    put(Role::image_width, width);
    put(Role::image_height, height);
    job.groups = {iface.groups_for(std::uint64_t(width), 0),
                  iface.groups_for(std::uint64_t(height), 1), 1};
    const gpu::compute_stats stats = vk.run(job);
    const bool timed = stats.dispatch_verdict == gpu::device_time_verdict::plausible;
    if (seconds) *seconds = timed ? stats.dispatch_s : stats.execute_s;
    if (method)
        *method = gpu::timing_method(stats.dispatch_verdict, gpu::device_clock::vulkan_timestamp);
    return img;
}

image run_scene_gles(gpu::gles_context& gl, const scene_program& p, const scenes::scene& s,
                     double* seconds, const char** method) {
    const codegen::ShaderInterface& iface = p.shaders.es_fragment.interface;
    const int width = s.image.width, height = s.image.height;
    image img(width, height);
    gpu::fragment_job job;
    job.source = p.shaders.es_fragment.glsl;
    job.width = width;
    job.height = height;
    job.targets = static_cast<int>(iface.targets.size());
    job.strict = p.strict_uniforms;
    for (const codegen::ShaderInterface::Uniform& u : iface.uniforms) {
        if (u.role == Role::image_width) {
            job.uniforms.push_back({u.name, width});
        } else if (u.role == Role::image_height) {
            job.uniforms.push_back({u.name, height});
        } else {
            const codegen::scene_uniform_value& v = value_of(p, u.name);
            if (v.integer)
                job.uniforms.push_back({u.name, v.int_value});
            else if (v.floats.size() == 3)
                job.uniforms.push_back({u.name, std::array{v.floats[0], v.floats[1], v.floats[2]}});
            else
                job.uniforms.push_back({u.name, v.floats.at(0)});
        }
    }
    std::vector<std::uint8_t> bytes;
    std::vector<float> table;
    const std::vector<gpu::texture_image> textures = scene_textures(iface, s, bytes, table);
    for (std::size_t k = 0; k < textures.size(); ++k)
        job.sampled.push_back({iface.samplers[k].name, textures[k]});
    const gpu::fragment_stats stats = gl.run(job, img.rgba);
    const bool timed = stats.gpu_verdict == gpu::device_time_verdict::plausible;
    if (seconds) *seconds = timed ? stats.gpu_s : stats.finish_s;
    if (method)
        *method = gpu::timing_method(stats.gpu_verdict, gpu::device_clock::gles_timer_query);
    return img;
}

webgl2_program scene_webgl2(const scenes::scene& s) {
    codegen::Module m;
    codegen::Function& entry = codegen::trace_scene(m, s);
    webgl2_program p;
    codegen::EmittedShader fragment =
        codegen::emit_pixel_es_fragment_shader(m, entry, shader_header(scene_shader_name(s)), true);
    p.fragment = std::move(fragment.glsl);
    p.interface = std::move(fragment.interface);
    const codegen::shader_tools::Check es =
        codegen::shader_tools::check_glsl_es(p.fragment, codegen::shader_tools::Stage::Fragment);
    if (!es.ok) throw codegen::Error("glslang (GLSL ES 3.00) failed for the scene:\n" + es.log);
    // One triangle covering clip space; no attributes, so the draw needs no buffers:
    // gl.drawArrays(gl.TRIANGLES, 0, 3) with any (empty) vertex array bound.
    p.vertex =
        "#version 300 es\n"
        "// Full-screen triangle for the brume fragment shader: draw 3 vertices, no attributes.\n"
        "void main() {\n"
        "    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
        "    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);\n"
        "}\n";
    const codegen::shader_tools::Check vs =
        codegen::shader_tools::check_glsl_es(p.vertex, codegen::shader_tools::Stage::Vertex);
    if (!vs.ok)
        throw codegen::Error("glslang (GLSL ES 3.00) failed for the vertex shader:\n" + vs.log);
    p.uniforms = codegen::scene_uniform_values(s);
    return p;
}

}  // namespace brume::render
