// kernel_report.hpp - `brume report --kernels`: the float error and cost of every kernel and of
// its cheaper variants. Built when tools/kernel_report.cpp is present (tools/CMakeLists.txt).
#pragma once

#include <string>
#include <vector>

namespace brume::tools {

struct kernel_report_options {
    std::vector<std::string> backends;  ///< native, vulkan, gles (empty: all)
    std::string csv;                    ///< empty: none
};

/// Prints the kernel table; returns the exit status.
int run_kernel_report(const kernel_report_options& o);

}  // namespace brume::tools
