// kernel_report.hpp - `brume report --kernels`: the float error and cost of every kernel and of
// its cheaper variants. Built when tools/kernel_report.cpp is present (tools/CMakeLists.txt).
#pragma once

#include <string>
#include <vector>

namespace brume::tools {

struct kernel_report_options {
    bool native = true, vulkan = true, gles = true;  ///< the cost columns to measure
    bool quick = false;                ///< few samples and short timings (CI)
    std::string csv;                   ///< also write the CSV here; "" none
    std::vector<std::string> kernels;  ///< only these kernels (and their variants); empty: all
};

/// Prints the kernel table; returns the exit status.
int run_kernel_report(const kernel_report_options& o);

}  // namespace brume::tools
