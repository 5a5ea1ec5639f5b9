// libFuzzer target: brume_fuzz::vdb_input (fuzz_targets.hpp).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    brume_fuzz::vdb_input(data, size);
    return 0;
}
