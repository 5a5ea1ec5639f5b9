// brume/io/file.hpp - writing output files: never half-written, never replacing what the path
// names with something else.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace brume::io {

/// A file could not be written; the message names the path and the reason.
struct error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Writes `bytes` to what `path` names:
/// - a regular file, or a new one, through a temporary file in its directory and a rename, so
///   that it is never left half-written. A replaced file keeps its permission bits (and its
///   owner, where the process may set it); a hard link to it keeps the old contents.
/// - a symbolic link: the file it points to (followed to the end, as open() does); the link
///   stays a link.
/// - standard output or another descriptor of this process (/dev/stdout, /dev/fd/N,
///   /proc/self/fd/N): written to that descriptor, as `-` would be.
/// - a FIFO, a character device or a socket: opened and written directly (a FIFO waits for
///   its reader).
/// Refused with io::error, before anything is written: an empty path, a directory, a missing
/// directory, a read-only file (no write permission bit in its mode: refused for root too,
/// who could otherwise write it), a file or directory the process may not write.
void write_file(const std::filesystem::path& path, std::string_view bytes);

/// Throws the io::error that write_file(path, ...) would throw before writing, if any; for
/// checking an output path before long work. Creates nothing.
void check_writable(const std::filesystem::path& path);

}  // namespace brume::io
