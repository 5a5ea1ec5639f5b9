// web_stb.cpp - stb_image_write and stb_image for web_browser.cpp's pictures of the pages
// (the canvases it writes, Chromium's screenshots it reads), compiled without our warnings
// (third-party code) and static, apart from brume_render's stb_write.cpp.
#include <string>
#include <vector>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

namespace web_test {

/// Writes 8-bit RGB as a PNG file; false when it cannot.
bool write_png_rgb(const std::string& path, const unsigned char* rgb, int w, int h, int stride) {
    return stbi_write_png(path.c_str(), w, h, 3, rgb, stride) != 0;
}

/// Reads a PNG file as 8-bit RGB; false (with `why`) when it is missing or not a PNG.
bool read_png_rgb(const std::string& path, std::vector<unsigned char>& rgb, int& w, int& h,
                  std::string& why) {
    int channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
    if (!data) {
        why = stbi_failure_reason() ? stbi_failure_reason() : "unknown error";
        return false;
    }
    rgb.assign(data, data + std::size_t(w) * std::size_t(h) * 3);
    stbi_image_free(data);
    return true;
}

}  // namespace web_test
