// The shader interface the generator returns (codegen::ShaderInterface) is what the SPIR-V
// declares, read back by the runtime's own reader (brume/gpu/spirv_interface.hpp); and a
// different workgroup size chosen in the generator reaches the dispatch with no other edit.
#include <doctest/doctest.h>

#include "gpu_test.hpp"  // tests/runtime

#include <cstdio>
#include <cstdlib>
#include <string>

#include <brume/gpu/error.hpp>
#include <brume/gpu/spirv_interface.hpp>
#include <brume/gpu/vulkan.hpp>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/generate.hpp"
#include "brume/codegen/library.hpp"
#include "brume/codegen/shader_tools.hpp"
#include "brume/codegen/symbolic.hpp"
#include "brume/conformance/check.hpp"

namespace cg = brume::codegen;
using brume::gpu::read_spirv_interface;
using brume::gpu::spirv_interface;

namespace {

spirv_interface reflect(const std::vector<std::uint32_t>& words) {
    spirv_interface s;
    const auto why = read_spirv_interface(words, s);
    REQUIRE_MESSAGE(!why, *why);
    return s;
}

/// Every buffer, the workgroup size and the push constants of `i` are as `s` declares them.
void check_matches(const cg::ShaderInterface& i, const spirv_interface& s) {
    REQUIRE(s.entry_points.size() == 1);
    CHECK(s.entry_points[0].name == i.entry_point);
    CHECK(s.entry_points[0].execution_model == 5);  // GLCompute
    CHECK(s.entry_points[0].local_size == i.workgroup_size);
    CHECK(s.has_push_constants == !i.push_constants.empty());
    if (s.has_push_constants) CHECK(s.push_constant_bytes == i.push_constant_bytes);
    std::size_t buffers = 0;
    for (const brume::gpu::spirv_binding& b : s.bindings) {
        CAPTURE(b.binding);
        if (!b.storage_buffer) continue;
        ++buffers;
        const cg::ShaderInterface::Buffer* d = i.buffer_at(b.binding);
        REQUIRE(d != nullptr);
        CHECK(b.set == d->set);
        CHECK(b.runtime_array_stride == 4u * d->element.width);
        CHECK(b.non_writable == !d->write);
        CHECK(b.non_readable == !d->read);
    }
    CHECK(buffers == i.buffers.size());
}

}  // namespace

TEST_CASE("every kernel module's interface is what its SPIR-V declares") {
    for (const cg::KernelInfo& k : cg::kernels()) {
        CAPTURE(k.name);
        const cg::KernelModule km = cg::build_kernel_module(k.name);
        const cg::ShaderInterface& i = km.compute.interface;
        check_matches(i, reflect(km.spirv));
        // Record strides are the sums of the fields.
        std::uint32_t in = 0, out = 0;
        for (const auto& f : i.inputs) in += f.shape.width;
        for (const auto& f : i.outputs) out += f.shape.width;
        CHECK(in == i.input_floats);
        CHECK(out == i.output_floats);
        for (const auto& b : i.buffers)
            CHECK(b.stride == (b.holds == cg::ShaderInterface::Buffer::Holds::inputs ? in : out));
        // The ES shader has one texture per 4 inputs and one target per 4 outputs.
        CHECK(km.es_fragment.interface.textures.size() == (in + 3) / 4);
        CHECK(km.es_fragment.interface.targets.size() == (out + 3) / 4);
    }
}

TEST_CASE("uniform block offsets are the std140 offsets the SPIR-V declares") {
    cg::Module m;
    cg::Entry e(m, "scene");
    cg::Float x = e.input<cg::Float>("x");
    cg::Float g = cg::uniform<cg::Float>("anisotropy");
    cg::Vec3 tint = cg::uniform<cg::Vec3>("tint");
    cg::Vec2 shift = cg::uniform<cg::Vec2>("shift");
    e.output("value", (x + g) * tint.y + shift.x * tint.z + shift.y);
    e.finish();
    const cg::EmittedShader sh = cg::emit_compute_shader(m, e.function(), {32, 3, 4, 7});
    std::vector<std::uint32_t> words;
    std::string log;
    REQUIRE_MESSAGE(cg::shader_tools::compile_spirv(sh.glsl, cg::shader_tools::Stage::Compute,
                                                    "main", words, log),
                    log);
    const spirv_interface s = reflect(words);
    check_matches(sh.interface, s);
    REQUIRE(sh.interface.uniform_block);
    CHECK(sh.interface.uniform_block_binding == 7);
    const brume::gpu::spirv_binding* block = nullptr;
    for (const auto& b : s.bindings)
        if (b.binding == sh.interface.uniform_block_binding) block = &b;
    REQUIRE(block != nullptr);
    CHECK_FALSE(block->storage_buffer);
    std::vector<std::uint32_t> offsets;
    for (const auto& u : sh.interface.uniforms) offsets.push_back(u.offset);
    CHECK(offsets == std::vector<std::uint32_t>{0, 16, 32});  // float, vec3 (16-aligned), vec2
    CHECK(block->member_offsets == offsets);
    CHECK(sh.interface.buffer_at(3)->holds == cg::ShaderInterface::Buffer::Holds::inputs);
    CHECK(sh.interface.buffer_at(4)->holds == cg::ShaderInterface::Buffer::Holds::outputs);
}

TEST_CASE("a workgroup size changed in the generator reaches the dispatch without other edits") {
    brume::gpu::vulkan_context* vk = &brume::gpu::test::vulkan();  // skips (77) without a device
    using namespace brume::conformance;
    const adapter* a = find_adapter(adapters(), "hg_phase");
    REQUIRE(a != nullptr);
    prepared_kernel k = prepare_kernel(*a, 300, 1);  // 300: no multiple of 64, 16 or 7
    for (std::uint32_t size : {7u, 16u, 256u}) {
        CAPTURE(size);
        cg::ComputeLayout layout;
        layout.local_size_x = size;
        k.module = cg::build_kernel_module("hg_phase", layout);
        CHECK(reflect(k.module.spirv).entry_points.at(0).local_size[0] == size);
        const judgement j = judge(k, run_vulkan(*vk, k));
        CHECK(j.pass());
    }
    // The check can fail: a dispatch sized for 64-wide groups leaves 7-wide groups short.
    cg::ComputeLayout seven;
    seven.local_size_x = 7;
    k.module = cg::build_kernel_module("hg_phase", seven);
    cg::KernelModule wide = cg::build_kernel_module("hg_phase");
    k.module.compute.interface = wide.compute.interface;  // claims 64, runs 7
    CHECK_FALSE(judge(k, run_vulkan(*vk, k)).pass());
}
