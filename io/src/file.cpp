// file.cpp - brume/io/file.hpp.
#include "brume/io/file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace brume::io {

namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

[[noreturn]] void fail(const fs::path& path, const std::string& why) {
    throw error("cannot write " + quoted(path) + ": " + why);
}

std::string errno_text(int e) { return std::strerror(e); }

std::string mode_text(mode_t m) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(m & 07777));
    return buf;
}

/// What a path names once its symbolic links are followed.
struct target {
    enum class kind { absent, regular, direct, descriptor } what = kind::absent;
    fs::path path;  ///< the final path (the file the links lead to)
    int fd = -1;    ///< kind::descriptor: this process's descriptor
    struct stat st {};
};

/// N when `p` names this process's descriptor N (/proc/self/fd/N, /proc/<pid>/fd/N,
/// /dev/fd/N): its link text is no path to open (e.g. "pipe:[1234]"), the descriptor is.
int own_descriptor(const fs::path& p) {
    std::error_code ec;
    const fs::path dir =
        fs::canonical(p.parent_path().empty() ? fs::path(".") : p.parent_path(), ec);
    if (ec) return -1;
    const fs::path own = fs::path("/proc") / std::to_string(::getpid()) / "fd";
    if (dir != own) return -1;
    const std::string name = p.filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) return -1;
    try {
        return std::stoi(name);
    } catch (const std::exception&) {
        return -1;
    }
}

target resolve(const fs::path& path) {
    if (path.empty()) throw error("cannot write '': the output path is empty");
    fs::path p = path;
    for (int links = 0;; ++links) {
        if (links > 40) fail(path, "too many levels of symbolic links");
        target t;
        t.path = p;
        t.fd = own_descriptor(p);
        if (t.fd >= 0) {
            t.what = target::kind::descriptor;
            const int flags = ::fcntl(t.fd, F_GETFL);
            if (flags < 0) fail(path, "descriptor " + std::to_string(t.fd) + " is not open");
            if ((flags & O_ACCMODE) == O_RDONLY)
                fail(path, "descriptor " + std::to_string(t.fd) + " is open for reading only");
            return t;
        }
        if (::lstat(p.c_str(), &t.st) != 0) {
            const int e = errno;
            if (e != ENOENT) fail(path, errno_text(e));
            t.what = target::kind::absent;
            return t;
        }
        if (S_ISLNK(t.st.st_mode)) {
            std::error_code ec;
            const fs::path to = fs::read_symlink(p, ec);
            if (ec) fail(path, ec.message());
            p = to.is_absolute() ? to : p.parent_path() / to;
            continue;
        }
        if (S_ISDIR(t.st.st_mode)) fail(path, quoted(p) + " is a directory");
        t.what = S_ISREG(t.st.st_mode) ? target::kind::regular : target::kind::direct;
        return t;
    }
}

/// The checks shared by check_writable and write_file.
void check(const fs::path& path, const target& t) {
    using kind = target::kind;
    if (t.what == kind::descriptor) return;
    const std::string via = t.path == path ? "" : " (" + quoted(t.path) + ")";
    if (t.what == kind::regular) {
        if ((t.st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0)
            fail(path, "the file" + via + " is read-only (mode " + mode_text(t.st.st_mode) +
                           "); make it writable or choose another path");
    }
    if (t.what != kind::absent) {
        if (::access(t.path.c_str(), W_OK) != 0) fail(path, errno_text(errno) + via);
        if (t.what == kind::direct) return;
    }
    // A new file, or the temporary file of a replacement, is created in the directory.
    fs::path dir = t.path.parent_path();
    if (dir.empty()) dir = ".";
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) != 0)
        fail(path, "the directory " + quoted(dir) + ": " + errno_text(errno));
    if (!S_ISDIR(ds.st_mode)) fail(path, quoted(dir) + " is not a directory");
    // As a read-only file: refused for root too, who could write there (brume web does the same).
    if ((ds.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0)
        fail(path, "the directory " + quoted(dir) + " is read-only (mode " + mode_text(ds.st_mode) +
                       "); make it writable or choose another place");
    if (::access(dir.c_str(), W_OK) != 0)
        fail(path, "cannot create a file in " + quoted(dir) + ": " + errno_text(errno));
}

void write_all(const fs::path& path, int fd, std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail(path, errno_text(errno));
        done += static_cast<std::size_t>(n);
    }
}

/// A new file next to `final_path`, opened for writing, with a name no one else uses.
int create_temporary(const fs::path& path, const fs::path& final_path, fs::path& tmp) {
    fs::path dir = final_path.parent_path();
    if (dir.empty()) dir = ".";
    static std::atomic<unsigned> counter{0};
    for (int attempt = 0; attempt < 100; ++attempt) {
        tmp = dir / ("." + final_path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                     "-" + std::to_string(counter++));
        // 0666 less the umask, as a plain open() would create the file.
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) return fd;
        if (errno != EEXIST)
            fail(path, "cannot create a file in " + quoted(dir) + ": " + errno_text(errno));
    }
    fail(path, "cannot create a temporary file in " + quoted(dir));
}

void replace(const fs::path& path, const target& t, std::string_view bytes) {
    fs::path tmp;
    const int fd = create_temporary(path, t.path, tmp);
    try {
        if (t.what == target::kind::regular) {
            // The replacement is the same file to its users: same permissions, same owner.
            if (::fchmod(fd, t.st.st_mode & 07777) != 0) fail(path, errno_text(errno));
            if (::fchown(fd, t.st.st_uid, t.st.st_gid) != 0 && errno != EPERM)
                fail(path, errno_text(errno));
        }
        write_all(path, fd, bytes);
        if (::close(fd) != 0) fail(path, errno_text(errno));
    } catch (...) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw;
    }
    if (::rename(tmp.c_str(), t.path.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        fail(path, errno_text(e));
    }
}

}  // namespace

void check_writable(const fs::path& path) { check(path, resolve(path)); }

void write_file(const fs::path& path, std::string_view bytes) {
    const target t = resolve(path);
    check(path, t);
    switch (t.what) {
        case target::kind::descriptor:
            std::fflush(nullptr);  // what the process printed before comes first
            write_all(path, t.fd, bytes);
            return;
        case target::kind::direct: {
            const int fd = ::open(t.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
            if (fd < 0) fail(path, errno_text(errno));
            try {
                write_all(path, fd, bytes);
            } catch (...) {
                ::close(fd);
                throw;
            }
            if (::close(fd) != 0) fail(path, errno_text(errno));
            return;
        }
        case target::kind::absent:
        case target::kind::regular:
            replace(path, t, bytes);
            return;
    }
}

}  // namespace brume::io
