// What a scene file can make brume read, and how its errors quote it (docs/security.md):
// only regular files, each within a size limit checked before a byte is read, and never more
// than a short, escaped prefix of any input value in a message.
#include <brume/scene_io/load.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace brume::scene_io {

namespace {

/// The length of the valid UTF-8 sequence at text[i], or 0 where the byte starts none.
std::size_t utf8_length(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF)
        n = 2, cp = c & 0x1Fu;
    else if (c >= 0xE0 && c <= 0xEF)
        n = 3, cp = c & 0x0Fu;
    else if (c >= 0xF0 && c <= 0xF4)
        n = 4, cp = c & 0x07u;
    else
        return 0;
    if (i + n > text.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
        cp = (cp << 6) | (byte(i + k) & 0x3Fu);
    }
    // Overlong forms, surrogates and values beyond U+10FFFF are not UTF-8.
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return n;
}

std::string hex_byte(unsigned char c) {
    const char* digits = "0123456789abcdef";
    return std::string("\\x") + digits[c >> 4] + digits[c & 15];
}

const char* file_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO (named pipe)";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

}  // namespace

std::string quote(std::string_view text, std::size_t max_chars, bool quotes) {
    std::string out = quotes ? "'" : "";
    std::size_t shown = 0, i = 0;
    while (i < text.size() && shown < max_chars) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        const std::size_t n = utf8_length(text, i);
        if (n == 0) {
            out += hex_byte(c);
            i += 1;
        } else if (c == 0) {
            out += "\\0";
            i += 1;
        } else if (c == '\n') {
            out += "\\n";
            i += 1;
        } else if (c == '\t') {
            out += "\\t";
            i += 1;
        } else if (c < 0x20 || c == 0x7F) {
            out += hex_byte(c);
            i += 1;
        } else if (c == '\\') {
            out += "\\\\";
            i += 1;
        } else {
            out.append(text.substr(i, n));
            i += n;
        }
        ++shown;
    }
    if (quotes) out += "'";
    if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
    return out;
}

std::string quote_path(const std::filesystem::path& p) { return quote(p.native(), 160); }

input_file::input_file(const std::filesystem::path& file, std::uintmax_t max_bytes)
    : name_(quote_path(file)) {
    // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer for ever.
    fd_ = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) {
        const int e = errno;
        throw grid_error(name_ + ": cannot be opened (" + std::strerror(e) + ")");
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
        const int e = errno;
        ::close(fd_);
        throw grid_error(name_ + ": cannot be examined (" + std::strerror(e) + ")");
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd_);
        throw grid_error(name_ + ": is " + file_kind(st.st_mode) + "; only a regular file is read");
    }
    size_ = std::uintmax_t(st.st_size);
    if (size_ > max_bytes) {
        ::close(fd_);
        throw grid_error(name_ + ": holds " + std::to_string(size_) + " bytes, more than the " +
                         std::to_string(max_bytes) + " allowed");
    }
}

input_file::~input_file() { ::close(fd_); }

std::string input_file::read(std::uintmax_t offset, std::size_t n) const {
    if (offset > size_ || n > size_ - offset)
        throw grid_error(name_ + ": " + std::to_string(n) + " bytes from byte " +
                         std::to_string(offset) + " lie beyond its " + std::to_string(size_) +
                         " bytes");
    std::string out(n, '\0');
    std::size_t have = 0;
    while (have < n) {
        const ssize_t got = ::pread(fd_, out.data() + have, n - have, off_t(offset + have));
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) {
            const int e = errno;
            throw grid_error(name_ + ": cannot be read (" + std::strerror(e) + ")");
        }
        if (got == 0)
            throw grid_error(name_ + ": ended after " + std::to_string(offset + have) + " of its " +
                             std::to_string(size_) + " bytes (it changed while read)");
        have += std::size_t(got);
    }
    return out;
}

std::string input_file::read_all() const {
    std::string out = read(0, static_cast<std::size_t>(size_));
    char extra = 0;
    if (::pread(fd_, &extra, 1, off_t(size_)) > 0)
        throw grid_error(name_ + ": grew beyond its " + std::to_string(size_) +
                         " bytes while read");
    return out;
}

}  // namespace brume::scene_io
