// image.cpp - comparison, tonemapping, PNG and PFM files (image.hpp).
#include "brume/render/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <brume/io/file.hpp>

namespace brume::render {

// stb_image_write, compiled in its own translation unit (stb_write.cpp).
std::string encode_png_rgb8(int width, int height, const std::vector<unsigned char>& rgb);

comparison compare(const image& reference, const image& test) {
    if (reference.width != test.width || reference.height != test.height ||
        reference.rgba.size() != test.rgba.size())
        throw std::invalid_argument("compare: images of different sizes");
    comparison c;
    double sum = 0;
    double peak = 0;
    for (std::size_t k = 0; k < reference.rgba.size(); ++k) {
        const double r = reference.rgba[k], t = test.rgba[k];
        peak = std::max(peak, r);
        if (!std::isfinite(t)) {
            ++c.non_finite;
            c.max_abs = std::numeric_limits<double>::infinity();
            sum = std::numeric_limits<double>::infinity();
            continue;
        }
        const double d = t - r;
        sum += d * d;
        c.max_abs = std::max(c.max_abs, std::abs(d));
    }
    const double n = static_cast<double>(std::max<std::size_t>(reference.rgba.size(), 1));
    c.rmse = std::sqrt(sum / n);
    c.peak = peak;
    c.psnr =
        c.rmse == 0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(peak / c.rmse);
    return c;
}

bool passes(const comparison& c, const thresholds& t) {
    return c.non_finite == 0 && c.rmse <= t.max_rmse && c.psnr >= t.min_psnr_db;
}

namespace {

float srgb_oetf(float c) {
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

unsigned char to_byte(float v) {
    const float q = std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f;
    return static_cast<unsigned char>(q);
}

void put_float_le(std::string& out, float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    for (int k = 0; k < 4; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xffu);
}

std::string pfm(const image& img, bool radiance) {
    std::string out = std::string(radiance ? "PF" : "Pf") + "\n" + std::to_string(img.width) + " " +
                      std::to_string(img.height) + "\n-1.0\n";
    for (int y = img.height - 1; y >= 0; --y)  // PFM scanlines run bottom to top
        for (int x = 0; x < img.width; ++x) {
            const float* p = img.pixel(x, y);
            if (radiance)
                for (int c = 0; c < 3; ++c) put_float_le(out, p[c]);
            else
                put_float_le(out, p[3]);
        }
    return out;
}

}  // namespace

std::vector<unsigned char> tonemap_rgb8(const image& img, const tonemap& t) {
    std::vector<unsigned char> rgb(static_cast<std::size_t>(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float* p = img.pixel(x, y);
            for (int c = 0; c < 3; ++c) {
                const float v = (p[c] + p[3] * t.sky[c]) * t.exposure;
                const float mapped = std::isfinite(v) ? v / (1.0f + v) : 1.0f;
                rgb[(static_cast<std::size_t>(y) * img.width + x) * 3 + c] =
                    to_byte(srgb_oetf(std::max(mapped, 0.0f)));
            }
        }
    return rgb;
}

std::string encode_png(const image& img, const tonemap& t) {
    std::string png = encode_png_rgb8(img.width, img.height, tonemap_rgb8(img, t));
    if (png.empty()) throw std::runtime_error("stb_image_write could not encode the PNG");
    return png;
}

std::string encode_pfm_radiance(const image& img) { return pfm(img, true); }
std::string encode_pfm_transmittance(const image& img) { return pfm(img, false); }

std::vector<float> decode_pfm(const std::string& bytes, int& width, int& height, int& channels) {
    // Header: type, whitespace, width, whitespace, height, whitespace, scale, one whitespace.
    std::size_t pos = 0;
    auto token = [&]() {
        while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        const std::size_t start = pos;
        while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        if (start == pos) throw std::runtime_error("PFM: truncated header");
        return bytes.substr(start, pos - start);
    };
    const std::string type = token();
    if (type != "PF" && type != "Pf") throw std::runtime_error("PFM: bad type '" + type + "'");
    channels = type == "PF" ? 3 : 1;
    width = std::stoi(token());
    height = std::stoi(token());
    const double scale = std::stod(token());
    if (scale >= 0) throw std::runtime_error("PFM: big-endian files are not supported");
    ++pos;  // the single whitespace character after the scale
    const std::size_t n = static_cast<std::size_t>(width) * height * channels;
    if (width <= 0 || height <= 0 || bytes.size() != pos + 4 * n)
        throw std::runtime_error("PFM: size does not match the header");
    std::vector<float> out(n);
    for (int row = 0; row < height; ++row) {
        const int y = height - 1 - row;  // stored bottom row first
        for (std::size_t k = 0; k < static_cast<std::size_t>(width) * channels; ++k) {
            std::uint32_t bits = 0;
            for (int b = 0; b < 4; ++b)
                bits |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[pos++]))
                        << (8 * b);
            std::memcpy(&out[static_cast<std::size_t>(y) * width * channels + k], &bits, 4);
        }
    }
    return out;
}

std::vector<std::filesystem::path> write_image_files(const std::filesystem::path& dir,
                                                     const std::string& name, const image& img,
                                                     const tonemap& t) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
    const std::vector<std::filesystem::path> paths = {dir / (name + ".png"), dir / (name + ".pfm"),
                                                      dir / (name + "_transmittance.pfm")};
    io::write_file(paths[0], encode_png(img, t));
    io::write_file(paths[1], encode_pfm_radiance(img));
    io::write_file(paths[2], encode_pfm_transmittance(img));
    return paths;
}

}  // namespace brume::render
