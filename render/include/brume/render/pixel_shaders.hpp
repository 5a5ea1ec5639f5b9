// brume/render/pixel_shaders.hpp - a traced pixel entry as the two GPU shaders, and the runners
// that draw one over an image: a Vulkan compute shader with one invocation per pixel, or a
// GLSL ES 3.00 fragment shader drawn over an RGBA32F target (the pixel entry layout of
// codegen/include/brume/codegen/emit.hpp). The scene renderer (scene_renderer.hpp) builds its
// shaders with compile_pixel_shaders; the integer-hash probe (probe.hpp) checks that a GPU
// computes brume's integer hashes bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <brume/gpu/gles.hpp>
#include <brume/gpu/vulkan.hpp>

#include <brume/codegen/emit.hpp>
#include "image.hpp"

namespace brume::render {

/// The hash probe (probe.hpp) evaluated natively.
image hash_probe_native(int width, int height);

/// A pixel kernel as the two GPU shaders, each with the interface the runners bind.
struct pixel_shaders {
    codegen::EmittedShader compute;      ///< Vulkan GLSL 450 (emit_pixel_compute_shader)
    std::vector<std::uint32_t> spirv;    ///< compiled by glslang, validated by SPIRV-Tools
    codegen::EmittedShader es_fragment;  ///< GLSL ES 3.00 (emit_pixel_es_fragment_shader)
};
/// Emits both shaders of the pixel entry `entry` of `m`, compiles the compute one with glslang
/// and validates both; throws codegen::Error (with glslang's or spirv-val's log) on failure.
pixel_shaders compile_pixel_shaders(const codegen::Module& m, const codegen::Function& entry,
                                    const char* name, const codegen::PixelComputeLayout& layout);
/// The comment lines heading a shader the renderer generates for `what`.
std::vector<std::string> shader_header(const char* what);

/// Traces the hash probe (probe.hpp), emits and compiles both shaders; throws codegen::Error.
pixel_shaders hash_probe_shaders(const codegen::PixelComputeLayout& layout = {});

/// Runs the compute shader over width x height pixels; `seconds` receives the dispatch time
/// (vkQueueSubmit to fence) when not null. Throws gpu::error.
image run_vulkan(gpu::vulkan_context& vk, const pixel_shaders& s, int width, int height,
                 double* seconds = nullptr);
/// Draws the fragment shader over a width x height RGBA32F target. Throws gpu::error.
image run_gles(gpu::gles_context& gl, const pixel_shaders& s, int width, int height);

/// Pixels whose decoded hashes (decode_hash_probe) differ from the native probe, of
/// width * height; every integer operation must match bit for bit, so this must be 0.
std::size_t hash_mismatches(const image& native, const image& gpu);

}  // namespace brume::render
