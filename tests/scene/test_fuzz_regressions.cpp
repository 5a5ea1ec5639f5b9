// Every input a fuzz target found (fuzz/regressions/<target>/) and every hand-made seed
// (fuzz/seeds/scene/) replayed through the targets' own bodies (fuzz/fuzz_targets.hpp), here
// under the test suite's sanitizers: each must be read or refused with the module's error.
#define BRUME_FUZZ_SCENE_IO 1
#include "fuzz_targets.hpp"  // fuzz/

#include <algorithm>
#include <sstream>

#include "scene_test.hpp"

namespace {

using namespace scene_test;

std::vector<fs::path> inputs(const std::string& folder) {
    std::vector<fs::path> out;
    const fs::path dir = fs::path(BRUME_SOURCE_DIR) / "fuzz" / folder;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void replay(const std::string& folder, void (*target)(const std::uint8_t*, std::size_t)) {
    for (const fs::path& p : inputs(folder)) {
        CAPTURE(p.string());
        const std::string b = bytes_of(p);
        CHECK_NOTHROW(target(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()));
    }
}

}  // namespace

TEST_CASE("the fuzz seeds and every input a fuzzer found load or are refused, never crash") {
    const auto seeds = inputs("seeds/scene");
    CHECK(seeds.size() >= 8);
    replay("seeds/scene", brume_fuzz::scene_input);
    replay("regressions/scene", brume_fuzz::scene_input);
    replay("regressions/grid", brume_fuzz::grid_input);
    replay("regressions/vdb", brume_fuzz::vdb_input);
    // The seeds are what the hostile-input tests refuse, and the target refuses them too: the
    // scene target's loader is the real one.
    const std::string dup =
        bytes_of(fs::path(BRUME_SOURCE_DIR) / "fuzz/seeds/scene/duplicate_key.json");
    CHECK(load_error_of(dup).find("duplicate key") != std::string::npos);
#if BRUME_HAVE_OPENVDB
    // A smoke.vdb whose blosc chunk claims more bytes than its buffer: OpenVDB's reader overflows
    // the heap, in its own process, and the loader refuses the file.
    const std::string overflow = bytes_of(
        fs::path(BRUME_SOURCE_DIR) / "fuzz/regressions/scene/vdb_blosc_chunk_overflows_buffer");
    const auto nul = overflow.find('\0');
    REQUIRE(nul != std::string::npos);
    const fs::path dir = scratch("vdb_overflow");
    write_text(dir / "g.vdb", overflow.substr(nul + 1));
    const std::string e = load_error_of(overflow.substr(0, nul), dir);
    CHECK(e.find("medium.file:") != std::string::npos);
    CHECK(e.find("cannot read the OpenVDB file: OpenVDB's reader") != std::string::npos);
#endif
}
