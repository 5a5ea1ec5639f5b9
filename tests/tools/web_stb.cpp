// web_stb.cpp - stb_image_write for web_browser.cpp's pictures of the pages' canvases, compiled
// without our warnings (third-party code) and static, apart from brume_render's stb_write.cpp.
#include <string>
#include <vector>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace web_test {

/// Writes 8-bit RGB as a PNG file; false when it cannot.
bool write_png_rgb(const std::string& path, const unsigned char* rgb, int w, int h, int stride) {
    return stbi_write_png(path.c_str(), w, h, 3, rgb, stride) != 0;
}

}  // namespace web_test
