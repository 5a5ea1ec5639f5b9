// libFuzzer target: brume_fuzz::grid_input (fuzz_targets.hpp).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    brume_fuzz::grid_input(data, size);
    return 0;
}
