// brume/render/image.hpp - float images of a render, their comparison and their files.
//
// An image holds four floats per pixel, row by row from the top (pixel (x, y) at
// rgba[(y * width + x) * 4], y = 0 the top row, as brume::camera_ray numbers pixels): the
// radiance toward the eye (premultiplied, linear, in the scene's radiance unit) and the
// transmittance T of the pixel's view ray (1 where it misses the cloud).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace brume::render {

struct image {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  ///< width * height * 4: radiance r, g, b, transmittance

    image() = default;
    image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0.0f) {}
    float* pixel(int x, int y) {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
    const float* pixel(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
};

/// How `test` differs from `reference` over all four channels of every pixel:
///   rmse = sqrt(Σ (test − reference)² / (4·W·H)),
///   psnr = 20·log10(peak / rmse) [dB] with peak = the largest value of the reference (any
///          channel; the transmittance 1 of a missed pixel when the radiance stays below 1),
///          +inf for identical images,
///   max_abs = the largest |test − reference|; non-finite test values count as +inf error.
struct comparison {
    double rmse = 0;
    double psnr = 0;
    double peak = 0;
    double max_abs = 0;
    std::size_t non_finite = 0;  ///< NaN or infinite values in `test`
};
/// Throws std::invalid_argument when the sizes differ.
comparison compare(const image& reference, const image& test);

/// Acceptance thresholds of a GPU render against the native float render (see docs/render.md
/// for the measurements they come from).
struct thresholds {
    double min_psnr_db = 90.0;
    double max_rmse = 3e-5;
};
bool passes(const comparison& c, const thresholds& t = {});

/// Display mapping for the PNG files (host-side presentation only; the physics is linear):
/// composite over a sky colour, c = radiance + T·sky, scale by `exposure`, Reinhard
/// c / (1 + c) per channel, then the sRGB OETF (IEC 61966-2-1) and 8-bit quantisation.
struct tonemap {
    glm::vec3 sky{0.32f, 0.48f, 0.80f};
    float exposure = 1.6f;
};

/// The tonemapped image as 8-bit sRGB, 3 bytes per pixel, top row first.
std::vector<unsigned char> tonemap_rgb8(const image& img, const tonemap& t = {});

/// PNG (8-bit sRGB RGB, top row first) of the tonemapped image, as file bytes (stb_image_write).
std::string encode_png(const image& img, const tonemap& t = {});

/// PFM of the linear radiance: "PF" (3 floats per pixel, little-endian: scale -1.0), rows from
/// the bottom as the format requires; the transmittance is dropped (see encode_pfm_transmittance).
std::string encode_pfm_radiance(const image& img);
/// PFM "Pf" (1 float per pixel, little-endian) of the transmittance.
std::string encode_pfm_transmittance(const image& img);

/// Parses a little-endian PFM ("PF" or "Pf") back into channels-per-pixel floats, top row first.
/// Throws std::runtime_error on malformed input.
std::vector<float> decode_pfm(const std::string& bytes, int& width, int& height, int& channels);

/// Writes <dir>/<name>.png, <dir>/<name>.pfm and <dir>/<name>_transmittance.pfm, each through a
/// temporary file in `dir` and a rename (never half-written); creates `dir`. Returns the paths.
/// Throws std::runtime_error when a file cannot be written.
std::vector<std::filesystem::path> write_image_files(const std::filesystem::path& dir,
                                                     const std::string& name, const image& img,
                                                     const tonemap& t = {});

}  // namespace brume::render
