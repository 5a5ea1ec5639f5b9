// The README's pictures (docs/images/, scripts/readme-images) are what `brume render` makes of
// the example scenes today: each re-rendered here and compared within a PSNR bound (not bytes:
// another compiler or CPU may round a few pixels differently).
#include "run_tool.hpp"

#if defined(BRUME_HAVE_SCENES)

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace web_test {
bool read_png_rgb(const std::string& path, std::vector<unsigned char>& rgb, int& w, int& h,
                  std::string& why);
}  // namespace web_test

namespace {

const fs::path source = BRUME_SOURCE_DIR;

/// PSNR of two 8-bit images of one size [dB]; infinity when equal.
double psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
    double sq = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) sq += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
    const double mse = sq / double(a.size());
    return mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : INFINITY;
}

}  // namespace

TEST_CASE("the README shows every example scene as brume render draws it now (PSNR >= 40 dB)") {
    std::string readme;
    {
        std::ifstream in(source / "README.md");
        readme.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t begin = readme.find("<!-- brume images: begin");
    const std::size_t end = readme.find("<!-- brume images: end -->");
    REQUIRE(begin != std::string::npos);
    REQUIRE(end > begin);
    const std::string block = readme.substr(begin, end - begin);
    int scenes = 0;
    for (const auto& e : fs::directory_iterator(source / "examples" / "scenes")) {
        if (e.path().extension() != ".json") continue;
        const std::string name = e.path().stem().string();
        CAPTURE(name);
        ++scenes;
        CHECK(block.find("](docs/images/" + name + ".png)") != std::string::npos);
        std::vector<unsigned char> shipped, now;
        int w = 0, h = 0, w2 = 0, h2 = 0;
        std::string why;
        const bool read = web_test::read_png_rgb(
            (source / "docs" / "images" / (name + ".png")).string(), shipped, w, h, why);
        CAPTURE(why);
        REQUIRE_MESSAGE(read, "run scripts/readme-images");
        const fs::path fresh = scratch() / (name + ".png");
        const Run r = run_cli("render " + q(e.path()) + " -o " + q(fresh));
        REQUIRE(r.status == 0);
        REQUIRE(web_test::read_png_rgb(fresh.string(), now, w2, h2, why));
        REQUIRE(w == w2);
        REQUIRE(h == h2);
        const double db = psnr(shipped, now);
        CAPTURE(db);
        CHECK_MESSAGE(db >= 40.0, "the picture is stale: run scripts/readme-images");
    }
    CHECK(scenes >= 6);
}

#endif
