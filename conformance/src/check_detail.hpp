// check_detail.hpp - number formatting and constants shared by the conformance check's files
// (internal to brume_conformance).
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace brume::conformance::check_detail {

inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr double flt_min = 1.1754943508222875e-38;
inline constexpr double flt_max = 3.4028234663852886e38;

inline std::string fmt(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}

inline std::string num(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (std::isnan(x)) return "nan";
    return fmt("%.9g", x);
}

/// Short number for the table: 0, 3.1e-07, 12, 1.5e+03.
inline std::string short_num(double x) {
    if (x == 0) return "0";
    if (std::isinf(x)) return "inf";
    if (std::isnan(x)) return "nan";
    if (std::fabs(x) >= 1 && std::fabs(x) < 1e4 && x == std::floor(x)) return fmt("%.0f", x);
    return fmt("%.2g", x);
}

/// "host CPU, g++ 12.2.0": the native backend and the reference.
inline std::string native_device() {
    std::string s = "host CPU, ";
#if defined(__clang__)
    s += "clang ";
#elif defined(__GNUC__)
    s += "g++ ";
#endif
    s += __VERSION__;
    return s;
}

}  // namespace brume::conformance::check_detail
