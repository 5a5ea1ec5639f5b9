// file.cpp - brume/io/file.hpp.
#include "brume/io/file.hpp"

#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

namespace brume::io {

namespace fs = std::filesystem;

void write_file(const fs::path& path, std::string_view bytes) {
    fs::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    const fs::path tmp =
        dir / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw error("cannot write '" + path.string() + "': cannot create a file in '" +
                        dir.string() + "'");
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw error("cannot write '" + path.string() + "'");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ec2;
        fs::remove(tmp, ec2);
        throw error("cannot write '" + path.string() + "': " + ec.message());
    }
}

}  // namespace brume::io
