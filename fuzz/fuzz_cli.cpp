// libFuzzer target: brume_fuzz::cli_input (fuzz_cli_target.hpp).
#include <iostream>
#include <sstream>

#include "fuzz_cli_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The parse errors' messages: written, but not to the fuzzer's log.
    static std::ostringstream sink;
    static std::streambuf* const quiet = [] { return std::cerr.rdbuf(sink.rdbuf()); }();
    (void)quiet;
    sink.str("");
    brume_fuzz::cli_input(data, size);
    return 0;
}
