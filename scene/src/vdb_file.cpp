// OpenVDB density grids: the one source file that includes OpenVDB's headers (they are slow to
// compile, and the header-only library stays free of them). Built without OpenVDB
// (BRUME_HAVE_OPENVDB unset), every entry point refuses the file with a message naming the
// package.
#include <brume/scene_io/load.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#if BRUME_HAVE_OPENVDB
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#endif

namespace brume::scene_io {

namespace {

std::string quoted(const std::filesystem::path& p) { return quote_path(p); }

}  // namespace

#if BRUME_HAVE_OPENVDB

namespace {

/// What the child that reads `file` may add to its data segment (RLIMIT_DATA, above what it held
/// when it was forked): the file twice (brume's copy and OpenVDB's stream), three grids of the
/// largest size brume densifies (the tree, the dense copy, the answer), and 16 MiB for each
/// hardware thread (OpenVDB densifies with TBB; a thread's stack is private, writable memory).
/// OpenVDB asks new[] for what a file's length fields claim before it reads them (a blosc
/// chunk's size), and a zip-compressed leaf can unpack to hundreds of times its bytes: without
/// the bound, a small file could make the reader take all the memory there is.
std::uint64_t vdb_child_memory_bytes(const std::filesystem::path& file) {
    std::error_code ec;
    const std::uint64_t size = std::min<std::uint64_t>(std::filesystem::file_size(file, ec),
                                                       max_grid_file_bytes);  // ec: the limit
    const std::uint64_t largest_grid = std::uint64_t(scenes::max_grid_voxels) * sizeof(float);
    const std::uint64_t threads = std::max(1u, std::thread::hardware_concurrency());
    return 2 * size + 3 * largest_grid + (256u << 20) + threads * (16u << 20);
}

std::string gib(std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f GiB", double(bytes) / double(1u << 30));
    return text;
}

std::string out_of_memory(const std::filesystem::path& file) {
    return "reading it needs more than the " + gib(vdb_child_memory_bytes(file)) +
           " its reader may use (a length in it claims more than the file holds: it is damaged)";
}

/// Holds the calling (child) process to `bytes` of data segment beyond what it has now (VmData,
/// which counts the sanitizers' shadow memory as well). Without /proc there is no bound.
void limit_data_segment(std::uint64_t bytes) {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmData:", 0) == 0) {
            const std::uint64_t now = std::stoull(line.substr(7)) * 1024;  // "VmData:   1234 kB"
            const rlimit limit{rlim_t(now + bytes), rlim_t(now + bytes)};
            ::setrlimit(RLIMIT_DATA, &limit);
            return;
        }
}

/// The grids of `file`, read whole. The stream throws at the first short read: OpenVDB itself
/// reads on past the end of a truncated file, taking garbage for lengths.
openvdb::GridPtrVecPtr read_grids(const std::filesystem::path& file) {
    // A regular file of bounded size, read whole before OpenVDB sees it (input_file: never a
    // FIFO, device or directory).
    std::istringstream in(input_file(file, max_grid_file_bytes).read_all(), std::ios::binary);
    unsigned char bytes[8] = {};
    in.read(reinterpret_cast<char*>(bytes), 8);
    std::uint64_t magic = 0;  // OPENVDB_MAGIC, written as a little-endian 64-bit integer
    for (int k = 7; k >= 0; --k) magic = (magic << 8) | bytes[k];
    if (in.gcount() != 8 || magic != std::uint64_t(openvdb::OPENVDB_MAGIC))
        throw grid_error(quoted(file) +
                         ": not an OpenVDB file (it does not begin with OpenVDB's magic number)");
    in.seekg(0);
    static const bool initialised = [] {
        openvdb::initialize();  // registers the grid types; once per process
        return true;
    }();
    (void)initialised;
    try {
        in.exceptions(std::ios::failbit | std::ios::badbit | std::ios::eofbit);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        return stream.getGrids();
    } catch (const std::ios_base::failure&) {
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: it ends early");
    } catch (const std::bad_alloc&) {  // a length field asked for more than the child may use
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: " + out_of_memory(file));
    } catch (const std::exception& e) {  // openvdb::Exception and what it lets through
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: " + e.what());
    }
}

std::vector<vdb_grid_info> infos(const openvdb::GridPtrVec& grids) {
    std::vector<vdb_grid_info> out;
    for (const openvdb::GridBase::Ptr& g : grids)
        out.push_back({g->getName(), g->valueType(), g->getGridClass() == openvdb::GRID_LEVEL_SET});
    return out;
}

std::string coord(const openvdb::Coord& c) {
    return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
           std::to_string(c.z()) + ")";
}

grid_data to_dense(const std::filesystem::path& file, const openvdb::GridBase& base) {
    const std::string where = quoted(file) + ": grid " + quote(base.getName()) + " ";
    const openvdb::FloatGrid* grid = dynamic_cast<const openvdb::FloatGrid*>(&base);
    if (!grid)
        throw grid_error(where + "holds " + base.valueType() +
                         " values; densities come from a float grid");
    if (grid->getGridClass() == openvdb::GRID_LEVEL_SET)
        throw grid_error(where +
                         "is a level set (signed distances, not densities); convert it to a fog "
                         "volume first");
    if (grid->tree().activeVoxelCount() == 0)
        throw grid_error(where + "has no active voxels; a density grid needs at least one");

    // Active tiles count with their whole extent. The extent is computed in 64 bits: a grid's
    // coordinates may span more than an int.
    const openvdb::CoordBBox bbox = grid->evalActiveVoxelBoundingBox();
    grid_data g;
    std::int64_t count = 1;
    std::string size;
    bool too_wide = false;
    for (int a = 0; a < 3; ++a) {
        const std::int64_t n = std::int64_t(bbox.max()[a]) - bbox.min()[a] + 1;
        too_wide = too_wide || n > scenes::max_grid_dimension;
        count = too_wide ? count : count * n;
        size += (a ? " x " : "") + std::to_string(n);
        g.dimensions[std::size_t(a)] = int(std::min<std::int64_t>(n, INT32_MAX));
    }
    if (too_wide)
        throw grid_error(where + "spans " + size + " voxels (its active bounding box " +
                         coord(bbox.min()) + " to " + coord(bbox.max()) +
                         "); each dimension may be at most " +
                         std::to_string(scenes::max_grid_dimension));
    if (count > scenes::max_grid_voxels)
        throw grid_error(where + "spans " + size + " = " + std::to_string(count) +
                         " voxels; at most " + std::to_string(scenes::max_grid_voxels));

    // Every voxel of the box, active or not (an inactive one holds the background or its
    // tile's value), x fastest: OpenVDB's LayoutXYZ.
    g.densities.assign(std::size_t(count), 0.0f);
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(bbox, g.densities.data());
    openvdb::tools::copyToDense(*grid, dense);
    for (std::size_t k = 0; k < g.densities.size(); ++k) {
        float& v = g.densities[k];
        if (!std::isfinite(v))
            throw grid_error(where + "holds " + (std::isnan(v) ? "NaN" : "an infinity") +
                             " at voxel " + coord(bbox.min() + dense.offsetToLocalCoord(k)) +
                             "; densities must be finite");
        v = std::max(v, 0.0f);  // a negative density (a simulation's undershoot) is none
    }
    return g;
}

// ---- OpenVDB in a child process ------------------------------------------------------------
//
// OpenVDB 10's reader is not safe on damaged input: a blosc chunk that claims more bytes than
// its buffer holds overflows the heap (io::bloscFromStream, found by fuzz/ within seconds), and
// a length field can ask new[] for terabytes. So a .vdb file is parsed in a child process
// (fork), which sends back what was asked (the grid list, or one grid densified) or the error
// it threw, through a pipe. A child that dies (a signal), exits without an answer, takes
// longer than vdb_child_seconds(file) or asks for more memory than vdb_child_memory_bytes(file)
// is reported as an unreadable file; the parent's memory is never touched by OpenVDB.

/// How long the child may take: 2 s and 1 s per 4 MiB of file (OpenVDB reads and decompresses
/// far faster than 4 MiB/s, and densifying the largest grid takes a few seconds); a damaged
/// file can make it loop, or deadlock after it corrupted its heap.
long long vdb_child_seconds(const std::filesystem::path& file) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    return 2 + (ec ? 0 : (long long)(size >> 22));
}

/// The child's answer: bytes appended, read back in the same order.
struct message {
    std::string bytes;
    void put(const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); }
    void put_u64(std::uint64_t v) { put(&v, sizeof v); }
    void put_string(const std::string& s) {
        put_u64(s.size());
        put(s.data(), s.size());
    }
};

struct reader_of {
    const std::string& bytes;
    std::size_t at = 0;
    bool take(void* p, std::size_t n) {
        if (n > bytes.size() - at) return false;
        std::memcpy(p, bytes.data() + at, n);
        at += n;
        return true;
    }
    bool u64(std::uint64_t& v) { return take(&v, sizeof v); }
    bool string(std::string& s) {
        std::uint64_t n = 0;
        if (!u64(n) || n > bytes.size() - at) return false;
        s.assign(bytes.data() + at, std::size_t(n));
        at += std::size_t(n);
        return true;
    }
};

/// Runs `work` in a child process and returns its message; `work` fills the message, or
/// throws grid_error, whose text is sent instead. Throws grid_error for a child that fails.
std::string in_child(const std::filesystem::path& file, const std::function<void(message&)>& work) {
    int fds[2];
    if (::pipe(fds) != 0)
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: no pipe (" +
                         std::strerror(errno) + ")");
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw grid_error(quoted(file) + ": cannot read the OpenVDB file: cannot fork (" +
                         std::strerror(errno) + ")");
    }
    if (pid == 0) {
        ::close(fds[0]);
        // What a crashing reader prints (glibc's "corrupted size", a sanitizer's report) is
        // not the user's business: the parent says what happened.
        if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) ::dup2(null, 2);
        // A crash ends the child by the signal's default action, which the parent reports: the
        // host's handlers (a crash reporter, a fuzzer's or a sanitizer's) belong to the parent.
        for (const int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGTRAP})
            ::signal(sig, SIG_DFL);
        limit_data_segment(vdb_child_memory_bytes(file));
        message m;
        char status = 0;
        try {
            work(m);
        } catch (const grid_error& e) {
            status = 1;
            m.bytes = e.what();
        } catch (const std::bad_alloc&) {
            status = 1;
            m.bytes = quoted(file) + ": cannot read the OpenVDB file: " + out_of_memory(file);
        } catch (const std::exception& e) {
            status = 1;
            m.bytes = quoted(file) + ": cannot read the OpenVDB file: " + e.what();
        }
        const auto send = [&](const char* p, std::size_t size) {
            std::size_t done = 0;
            while (done < size) {
                const ssize_t n = ::write(fds[1], p + done, size - done);
                if (n < 0 && errno == EINTR) continue;
                if (n <= 0) ::_exit(3);
                done += std::size_t(n);
            }
        };
        send(&status, 1);
        send(m.bytes.data(), m.bytes.size());
        ::_exit(0);  // no atexit handlers, no destructors of the parent's objects
    }
    ::close(fds[1]);
    std::string answer;
    bool timed_out = false;
    const long long limit_s = vdb_child_seconds(file);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(limit_s);
    char buf[1 << 16];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            timed_out = true;
            break;
        }
        pollfd pfd{fds[0], POLLIN, 0};
        const int r = ::poll(&pfd, 1, int(std::min<long long>(left.count(), 1000)));
        if (r < 0 && errno == EINTR) continue;
        if (r == 0) continue;
        const ssize_t n = ::read(fds[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;  // the child closed its end
        answer.append(buf, std::size_t(n));
    }
    ::close(fds[0]);
    if (timed_out) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const std::string cannot = quoted(file) + ": cannot read the OpenVDB file: ";
    if (timed_out)
        throw grid_error(cannot + "OpenVDB's reader took longer than " + std::to_string(limit_s) +
                         " s on it (the file is damaged)");
    if (WIFSIGNALED(status))
        throw grid_error(cannot + "OpenVDB's reader crashed on it (signal " +
                         std::to_string(WTERMSIG(status)) + ", " + ::strsignal(WTERMSIG(status)) +
                         "): the file is damaged or not what it claims");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || answer.empty())
        throw grid_error(cannot + "OpenVDB's reader ended without an answer (exit status " +
                         std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    if (answer[0] != 0) throw grid_error(answer.substr(1));
    return answer.substr(1);
}

std::vector<vdb_grid_info> decode_infos(const std::filesystem::path& file,
                                        const std::string& bytes) {
    reader_of r{bytes};
    std::uint64_t n = 0;
    std::vector<vdb_grid_info> out;
    bool ok = r.u64(n);
    for (std::uint64_t k = 0; ok && k < n; ++k) {
        vdb_grid_info g;
        char level = 0;
        ok = r.string(g.name) && r.string(g.value_type) && r.take(&level, 1);
        g.level_set = level != 0;
        out.push_back(std::move(g));
    }
    if (!ok)
        throw grid_error(quoted(file) +
                         ": cannot read the OpenVDB file: its reader's answer is cut short");
    return out;
}

}  // namespace

bool vdb_supported() noexcept { return true; }

std::vector<vdb_grid_info> list_vdb_grids(const std::filesystem::path& file) {
    return decode_infos(file, in_child(file, [&](message& m) {
                            const std::vector<vdb_grid_info> grids = infos(*read_grids(file));
                            m.put_u64(grids.size());
                            for (const vdb_grid_info& g : grids) {
                                m.put_string(g.name);
                                m.put_string(g.value_type);
                                const char level = g.level_set ? 1 : 0;
                                m.put(&level, 1);
                            }
                        }));
}

grid_data read_vdb_grid(const std::filesystem::path& file, const vdb_grid_chooser& choose) {
    // The list first, the choice made here (it may throw the loader's errors), then the grid.
    const std::string name = choose(list_vdb_grids(file));
    const std::string bytes = in_child(file, [&](message& m) {
        const openvdb::GridPtrVecPtr grids = read_grids(file);
        for (const openvdb::GridBase::Ptr& g : *grids)
            if (g->getName() == name) {
                const grid_data d = to_dense(file, *g);
                for (int a = 0; a < 3; ++a) m.put_u64(std::uint64_t(d.dimensions[std::size_t(a)]));
                m.put_u64(d.densities.size());
                m.put(d.densities.data(), d.densities.size() * sizeof(float));
                return;
            }
        throw grid_error(quoted(file) + ": holds no grid named " + quote(name));
    });
    reader_of r{bytes};
    grid_data g;
    std::uint64_t dims[3] = {0, 0, 0}, count = 0;
    bool ok = r.u64(dims[0]) && r.u64(dims[1]) && r.u64(dims[2]) && r.u64(count) &&
              count == dims[0] * dims[1] * dims[2] &&
              count <= std::uint64_t(scenes::max_grid_voxels) &&
              count * sizeof(float) == bytes.size() - r.at;
    if (!ok)
        throw grid_error(quoted(file) +
                         ": cannot read the OpenVDB file: its reader's answer is malformed");
    for (int a = 0; a < 3; ++a) g.dimensions[std::size_t(a)] = int(dims[a]);
    g.densities.resize(std::size_t(count));
    std::memcpy(g.densities.data(), bytes.data() + r.at, std::size_t(count) * sizeof(float));
    return g;
}

grid_data read_vdb_grid(const std::filesystem::path& file, const std::string& grid_name) {
    return read_vdb_grid(file, [&](const std::vector<vdb_grid_info>&) { return grid_name; });
}

#else

namespace {

[[noreturn]] void unsupported(const std::filesystem::path& file) {
    throw grid_error(quoted(file) +
                     ": this build reads no OpenVDB files (it was configured without OpenVDB, "
                     "Debian's libopenvdb-dev); convert the grid to NRRD or raw");
}

}  // namespace

bool vdb_supported() noexcept { return false; }

std::vector<vdb_grid_info> list_vdb_grids(const std::filesystem::path& file) { unsupported(file); }

grid_data read_vdb_grid(const std::filesystem::path& file, const vdb_grid_chooser&) {
    unsupported(file);
}

grid_data read_vdb_grid(const std::filesystem::path& file, const std::string&) {
    unsupported(file);
}

#endif

}  // namespace brume::scene_io
