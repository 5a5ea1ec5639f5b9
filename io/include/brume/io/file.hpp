// brume/io/file.hpp - writing output files: never half-written.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace brume::io {

/// A file could not be written; the message names the path and the reason.
struct error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so
/// that the file is never left half-written. Throws io::error.
void write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace brume::io
