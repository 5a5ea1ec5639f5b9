// backends.cpp - the backends: native float, Vulkan and GLES runs bound as the shader interfaces say (check.hpp).
#include "brume/conformance/check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <brume/gpu/error.hpp>
#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/library.hpp"
#include "brume/conformance/tolerances.hpp"
#include "check_detail.hpp"

namespace brume::conformance {

using namespace check_detail;

// ---- Backends ------------------------------------------------------------------------------

std::vector<double> run_native_double(const prepared_kernel& k) { return k.reference; }

std::vector<double> run_native_float(const prepared_kernel& k) {
    std::vector<double> out;
    out.reserve(k.inputs.records * k.n_out);
    for (std::size_t r = 0; r < k.inputs.records; ++r) {
        args<float> f(k.inputs.record(r), k.inputs.n_in);
        k.source->f32(f);
        if (f.outputs.size() != k.n_out)
            throw std::runtime_error("native float evaluation of " + k.source->kernel +
                                     " wrote the wrong number of outputs");
        out.insert(out.end(), f.outputs.begin(), f.outputs.end());
    }
    return out;
}

std::vector<double> run_vulkan(gpu::vulkan_context& vk, const prepared_kernel& k,
                               const std::vector<std::uint32_t>* spirv, const std::string& entry,
                               gpu::compute_stats* stats) {
    using Buffer = codegen::ShaderInterface::Buffer;
    const codegen::ShaderInterface& iface = k.module.compute.interface;
    const std::size_t n = k.inputs.records;
    std::vector<float> in = k.inputs.inputs;
    std::vector<float> out(n * k.n_out);
    std::vector<float> unused(1, 0.0f);  // a binding below the last that the shader lacks
    gpu::compute_job job;
    job.spirv = spirv ? *spirv : k.module.spirv;
    job.entry_point = entry.empty() ? iface.entry_point : entry;
    std::uint32_t bindings = 0;
    for (const Buffer& b : iface.buffers) bindings = std::max(bindings, b.binding + 1);
    for (std::uint32_t b = 0; b < bindings; ++b) {
        const Buffer* buf = iface.buffer_at(b);
        if (buf == nullptr || (buf->holds == Buffer::Holds::inputs && in.empty()))
            job.buffers.push_back(gpu::in(unused));
        else if (buf->holds == Buffer::Holds::inputs)
            job.buffers.push_back(gpu::in(in));
        else
            job.buffers.push_back(gpu::out(out));
    }
    job.groups = {iface.groups_for(n), 1, 1};
    const gpu::compute_stats st = vk.run(job);
    if (stats) *stats = st;
    return std::vector<double>(out.begin(), out.end());
}

std::vector<double> run_gles(gpu::gles_context& gl, const prepared_kernel& k,
                             const std::string* source, gpu::fragment_stats* stats) {
    const codegen::ShaderInterface& iface = k.module.es_fragment.interface;
    const std::size_t n = k.inputs.records, n_in = k.inputs.n_in;
    const int width = static_cast<int>(std::min<std::size_t>(n, 64));
    const int height = static_cast<int>((n + static_cast<std::size_t>(width) - 1) / width);
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    // Texture t holds input slots first_slot .. first_slot + 3 of each record, one per pixel.
    std::vector<std::vector<float>> texels(iface.textures.size(),
                                           std::vector<float>(pixels * 4, 0.0f));
    for (std::size_t p = 0; p < pixels; ++p) {
        const float* rec = k.inputs.record(p < n ? p : 0);  // padding pixels repeat record 0
        for (std::size_t t = 0; t < iface.textures.size(); ++t)
            for (std::size_t c = 0; c < 4; ++c) {
                const std::size_t slot = iface.textures[t].first_slot + c;
                if (slot < n_in) texels[t][p * 4 + c] = rec[slot];
            }
    }
    gpu::fragment_job job;
    job.source = source ? *source : k.module.es_fragment.glsl;
    job.width = width;
    job.height = height;
    job.targets = static_cast<int>(iface.targets.size());
    job.strict = false;  // the compiler may drop a sampler whose inputs the kernel ignores
    for (std::size_t t = 0; t < iface.textures.size(); ++t)
        job.textures.push_back({iface.textures[t].sampler, width, height, texels[t]});
    std::vector<float> rgba(pixels * 4 * iface.targets.size());
    const gpu::fragment_stats st = gl.run(job, rgba);
    if (stats) *stats = st;
    // Target t (location t, the t-th block of the read-back) holds output slots
    // first_slot .. first_slot + 3.
    std::vector<double> out(n * k.n_out);
    for (std::size_t t = 0; t < iface.targets.size(); ++t) {
        const float* block = rgba.data() + t * pixels * 4;
        const std::size_t first = iface.targets[t].first_slot;
        for (std::size_t r = 0; r < n; ++r)
            for (std::size_t c = first; c < std::min(k.n_out, first + 4); ++c)
                out[r * k.n_out + c] = block[r * 4 + (c - first)];
    }
    return out;
}

}  // namespace brume::conformance
