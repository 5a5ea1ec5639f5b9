// brume::io::write_file: output files are replaced whole or not at all, and what the path
// names (a symbolic link, a FIFO, standard output, a read-only file) is respected.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <brume/io/file.hpp>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A scratch directory for one test case, removed afterwards.
struct Scratch {
    fs::path dir;
    explicit Scratch(const std::string& name)
        : dir(fs::temp_directory_path() /
              ("brume_io_test_" + std::to_string(::getpid()) + "_" + name)) {
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

mode_t mode_of(const fs::path& p) {
    struct stat st {};
    REQUIRE(::stat(p.c_str(), &st) == 0);
    return st.st_mode & 07777;
}

/// The message of the io::error that `f` throws ("" when it throws none).
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const brume::io::error& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

int entries(const fs::path& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace

TEST_CASE("write_file creates and replaces a file and leaves no temporary behind") {
    Scratch s("replace");
    brume::io::write_file(s.dir / "a.bin", "first");
    CHECK(slurp(s.dir / "a.bin") == "first");
    brume::io::write_file(s.dir / "a.bin", "second, longer");
    CHECK(slurp(s.dir / "a.bin") == "second, longer");
    brume::io::write_file(s.dir / "a.bin", "");
    CHECK(slurp(s.dir / "a.bin").empty());
    CHECK(entries(s.dir) == 1);
}

TEST_CASE("write_file names the path when the directory does not exist") {
    Scratch s("missing");
    const fs::path p = s.dir / "no-such-dir" / "b.bin";
    try {
        brume::io::write_file(p, "x");
        FAIL("no error");
    } catch (const brume::io::error& e) {
        CHECK(std::string(e.what()).find(p.string()) != std::string::npos);
    }
    CHECK(entries(s.dir) == 0);
}

TEST_CASE("write_file writes through a symbolic link to its target and keeps the link") {
    Scratch s("symlink");
    brume::io::write_file(s.dir / "target.txt", "old");
    fs::create_symlink("target.txt", s.dir / "link.txt");
    fs::create_directories(s.dir / "sub");
    fs::create_symlink("../link.txt", s.dir / "sub" / "chain.txt");  // a link to a link
    brume::io::write_file(s.dir / "link.txt", "through the link");
    CHECK(fs::is_symlink(s.dir / "link.txt"));
    CHECK(slurp(s.dir / "target.txt") == "through the link");
    brume::io::write_file(s.dir / "sub" / "chain.txt", "through two links");
    CHECK(fs::is_symlink(s.dir / "sub" / "chain.txt"));
    CHECK(fs::is_symlink(s.dir / "link.txt"));
    CHECK(slurp(s.dir / "target.txt") == "through two links");
    // A dangling link: the file it names is created.
    fs::create_symlink("new.txt", s.dir / "dangling.txt");
    brume::io::write_file(s.dir / "dangling.txt", "created");
    CHECK(fs::is_symlink(s.dir / "dangling.txt"));
    CHECK(slurp(s.dir / "new.txt") == "created");
    CHECK(entries(s.dir) == 5);  // target, link, sub/, dangling, new: no temporary left
}

TEST_CASE("write_file keeps the permission bits of the file it replaces") {
    Scratch s("mode");
    for (const mode_t m : {mode_t(0600), mode_t(0640), mode_t(0755), mode_t(0200)}) {
        const fs::path p = s.dir / "f.txt";
        brume::io::write_file(p, "a");
        REQUIRE(::chmod(p.c_str(), m) == 0);
        brume::io::write_file(p, "b");
        CHECK(mode_of(p) == m);
        if (m & S_IRUSR) CHECK(slurp(p) == "b");
    }
    // A new file gets 0666 less the umask, as open() would give it.
    const mode_t mask = ::umask(022);
    brume::io::write_file(s.dir / "new.txt", "n");
    ::umask(mask);
    CHECK(mode_of(s.dir / "new.txt") == 0644);
}

TEST_CASE("write_file refuses a read-only file, also for root, and leaves it as it was") {
    Scratch s("readonly");
    const fs::path p = s.dir / "ro.txt";
    brume::io::write_file(p, "keep me");
    REQUIRE(::chmod(p.c_str(), 0444) == 0);
    const std::string e = error_of([&] { brume::io::write_file(p, "overwritten"); });
    CHECK(contains(e, p.string()));
    CHECK(contains(e, "read-only (mode 0444)"));
    CHECK(slurp(p) == "keep me");
    CHECK(mode_of(p) == 0444);
    CHECK(error_of([&] { brume::io::check_writable(p); }) == e);
    // Through a link too.
    fs::create_symlink("ro.txt", s.dir / "link.txt");
    CHECK(contains(error_of([&] { brume::io::write_file(s.dir / "link.txt", "x"); }), "read-only"));
    CHECK(slurp(p) == "keep me");
    CHECK(entries(s.dir) == 2);
}

TEST_CASE("write_file refuses a read-only directory, also for root, and creates nothing there") {
    Scratch s("readonly_dir");
    const fs::path dir = s.dir / "ro";
    fs::create_directories(dir);
    REQUIRE(::chmod(dir.c_str(), 0555) == 0);
    const std::string e = error_of([&] { brume::io::write_file(dir / "new.txt", "x"); });
    CHECK(contains(e, "read-only (mode 0555)"));
    CHECK(error_of([&] { brume::io::check_writable(dir / "new.txt"); }) == e);
    CHECK(entries(dir) == 0);
    REQUIRE(::chmod(dir.c_str(), 0755) == 0);
    CHECK(error_of([&] { brume::io::write_file(dir / "new.txt", "x"); }).empty());
}

TEST_CASE("write_file refuses an empty path and a directory, naming them") {
    Scratch s("refuse");
    CHECK(contains(error_of([] { brume::io::write_file("", "x"); }), "the output path is empty"));
    CHECK(contains(error_of([] { brume::io::check_writable(""); }), "the output path is empty"));
    CHECK(contains(error_of([&] { brume::io::write_file(s.dir, "x"); }), "is a directory"));
    CHECK(fs::is_directory(s.dir));
    CHECK(entries(s.dir) == 0);
}

TEST_CASE("check_writable reports what write_file would refuse and creates nothing") {
    Scratch s("check");
    CHECK(error_of([&] { brume::io::check_writable(s.dir / "new.txt"); }).empty());
    CHECK_FALSE(fs::exists(s.dir / "new.txt"));
    CHECK(contains(error_of([&] { brume::io::check_writable(s.dir / "no" / "x.csv"); }),
                   "No such file or directory"));
    CHECK(entries(s.dir) == 0);
}

TEST_CASE("write_file writes a FIFO directly, for its reader") {
    Scratch s("fifo");
    const fs::path p = s.dir / "fifo";
    REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
    std::string got;
    std::thread reader([&] { got = slurp(p); });  // opening blocks until the writer opens
    brume::io::write_file(p, "through the pipe");
    reader.join();
    CHECK(got == "through the pipe");
    struct stat st {};
    REQUIRE(::lstat(p.c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));  // still a FIFO, not replaced by a file
    CHECK(entries(s.dir) == 1);
}

TEST_CASE("write_file writes /dev/fd/N and /proc/self/fd/N to this process's descriptor") {
    for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
        int fds[2];
        REQUIRE(::pipe(fds) == 0);
        // /proc/self/fd/N of a pipe is a link to "pipe:[inode]", which is no path to open.
        brume::io::write_file(prefix + std::to_string(fds[1]), "to the descriptor");
        ::close(fds[1]);
        std::string got;
        char buf[64];
        for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
            got.append(buf, static_cast<std::size_t>(n));
        ::close(fds[0]);
        CHECK_MESSAGE(got == "to the descriptor", prefix);
    }
    // A descriptor open for reading only is refused.
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    CHECK(
        contains(error_of([&] { brume::io::write_file("/dev/fd/" + std::to_string(fds[0]), "x"); }),
                 "open for reading only"));
    ::close(fds[0]);
    ::close(fds[1]);
}

TEST_CASE("write_file writes a character device directly and leaves it a device") {
    brume::io::write_file("/dev/null", "discarded");
    struct stat st {};
    REQUIRE(::stat("/dev/null", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
}
