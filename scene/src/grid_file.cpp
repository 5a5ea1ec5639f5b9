// Raw and NRRD density grids: exact sizes, explicit byte order, every unsupported header
// value rejected by name (a grid read wrongly renders plausible nonsense).
#include <brume/scene_io/load.hpp>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace brume::scene_io {

namespace {

std::string quoted(const std::filesystem::path& p) { return quote_path(p); }

/// A NRRD header is text lines before a blank line; more than this is not a header.
constexpr std::size_t max_nrrd_header_bytes = std::size_t(1) << 20;

std::string type_name(voxel_type t) {
    switch (t) {
        case voxel_type::u8:
            return "u8";
        case voxel_type::u16:
            return "u16";
        case voxel_type::f32:
            return "f32";
    }
    return "?";
}

std::uint32_t assemble(const unsigned char* b, std::size_t n, byte_order order) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t at = order == byte_order::little ? n - 1 - k : k;
        v = (v << 8) | b[at];
    }
    return v;
}

std::vector<float> decode(const std::string& bytes, std::size_t offset, std::int64_t count,
                          voxel_type type, byte_order order) {
    const std::size_t n = voxel_bytes(type);
    std::vector<float> out(static_cast<std::size_t>(count));
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    for (std::size_t k = 0; k < out.size(); ++k) {
        const std::uint32_t v = assemble(data + offset + k * n, n, order);
        switch (type) {
            case voxel_type::u8:
                out[k] = float(v) / 255.0f;
                break;
            case voxel_type::u16:
                out[k] = float(v) / 65535.0f;
                break;
            case voxel_type::f32:
                out[k] = std::bit_cast<float>(v);
                break;
        }
    }
    return out;
}

std::int64_t voxel_count(const std::array<int, 3>& d) { return std::int64_t(d[0]) * d[1] * d[2]; }

std::string trim(const std::string& s) {
    const std::size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

std::size_t voxel_bytes(voxel_type t) {
    return t == voxel_type::u8 ? 1 : t == voxel_type::u16 ? 2 : 4;
}

std::vector<float> read_raw_grid(const std::filesystem::path& file,
                                 const std::array<int, 3>& dimensions, voxel_type type,
                                 byte_order order) {
    for (int d : dimensions)
        if (d < 1)
            throw grid_error(quoted(file) + ": dimensions must be >= 1, got " + std::to_string(d));
    const std::int64_t count = voxel_count(dimensions);
    if (count > scenes::max_grid_voxels)
        throw grid_error(quoted(file) + ": at most " + std::to_string(scenes::max_grid_voxels) +
                         " voxels, got " + std::to_string(count));
    const std::uint64_t expected = std::uint64_t(count) * voxel_bytes(type);
    // The size is checked before a byte is read: a file of another size (a device, a FIFO,
    // a wrong file) costs nothing.
    const input_file in(file, max_grid_file_bytes);
    if (in.size() != expected)
        throw grid_error(quoted(file) + ": holds " + std::to_string(in.size()) + " bytes, but " +
                         std::to_string(dimensions[0]) + " x " + std::to_string(dimensions[1]) +
                         " x " + std::to_string(dimensions[2]) + " voxels of " + type_name(type) +
                         " need " + std::to_string(expected));
    return decode(in.read_all(), 0, count, type, order);
}

grid_data read_nrrd_grid(const std::filesystem::path& file) {
    const input_file file_in(file, max_grid_file_bytes);
    const std::string where = quoted(file) + ": ";
    // The header first, at most max_nrrd_header_bytes of it; the data's size is checked
    // against the header's before the data is read.
    std::istringstream in(file_in.read(
        0, std::size_t(std::min<std::uintmax_t>(file_in.size(), max_nrrd_header_bytes))));
    std::string line;
    if (!std::getline(in, line) || line.size() != 8 || line.rfind("NRRD000", 0) != 0 ||
        line[7] < '1' || line[7] > '5')
        throw grid_error(where + "not a NRRD file (the first line must be NRRD0001 to NRRD0005)");

    std::map<std::string, std::string> fields;
    bool ended = false;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) {
            ended = true;
            break;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue;  // key/value pairs: free text
        const std::size_t colon = line.find(": ");
        if (colon == std::string::npos)
            throw grid_error(where + "malformed header line " + quote(line));
        fields[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 2));
    }
    if (!ended)
        throw grid_error(where + "the header has no blank line before the data (within its first " +
                         std::to_string(max_nrrd_header_bytes) + " bytes)");
    const std::uintmax_t data_offset = std::uintmax_t(in.tellg());

    auto field = [&](const std::string& name) -> const std::string& {
        const auto it = fields.find(name);
        if (it == fields.end()) throw grid_error(where + "the header has no '" + name + "' field");
        return it->second;
    };
    for (const char* detached : {"data file", "datafile"})
        if (fields.count(detached))
            throw grid_error(where + "detached data files ('" + std::string(detached) +
                             "') are not supported; attach the data to the header");
    for (const char* skip : {"line skip", "lineskip", "byte skip", "byteskip"})
        if (fields.count(skip) && fields.at(skip) != "0")
            throw grid_error(where + "'" + std::string(skip) + ": " +
                             quote(fields.at(skip), 48, false) + "' is not supported; only 0");

    const std::string type = lower(field("type"));
    voxel_type vt;
    if (type == "uchar" || type == "unsigned char" || type == "uint8" || type == "uint8_t")
        vt = voxel_type::u8;
    else if (type == "ushort" || type == "unsigned short" || type == "unsigned short int" ||
             type == "uint16" || type == "uint16_t")
        vt = voxel_type::u16;
    else if (type == "float")
        vt = voxel_type::f32;
    else
        throw grid_error(where + "type " + quote(type) +
                         " is not supported; allowed: uint8 (uchar), uint16 (ushort), float");

    if (field("dimension") != "3")
        throw grid_error(where + "dimension " + quote(field("dimension"), 48, false) +
                         " is not supported; only 3");

    grid_data g;
    {
        std::istringstream sizes(field("sizes"));
        std::string extra;
        for (int& d : g.dimensions) {
            long long v = 0;
            if (!(sizes >> v) || v < 1 || v > scenes::max_grid_dimension)
                throw grid_error(where + "sizes " + quote(field("sizes")) +
                                 " must be 3 integers in [1, " +
                                 std::to_string(scenes::max_grid_dimension) + "]");
            d = int(v);
        }
        if (sizes >> extra)
            throw grid_error(where + "sizes " + quote(field("sizes")) + " must be 3 integers");
    }

    const std::string encoding = lower(field("encoding"));
    if (encoding != "raw")
        throw grid_error(where + "encoding " + quote(encoding) + " is not supported; only raw");

    byte_order order = byte_order::little;
    if (vt != voxel_type::u8) {
        const std::string endian = lower(field("endian"));
        if (endian == "little")
            order = byte_order::little;
        else if (endian == "big")
            order = byte_order::big;
        else
            throw grid_error(where + "endian " + quote(endian) + " must be little or big");
    }

    const std::int64_t count = voxel_count(g.dimensions);
    if (count > scenes::max_grid_voxels)
        throw grid_error(where + "at most " + std::to_string(scenes::max_grid_voxels) +
                         " voxels, got " + std::to_string(count));
    const std::uint64_t expected = std::uint64_t(count) * voxel_bytes(vt);
    if (file_in.size() - data_offset != expected)
        throw grid_error(where + "holds " + std::to_string(file_in.size() - data_offset) +
                         " bytes of data, but sizes " + quote(field("sizes"), 48, false) + " of " +
                         type_name(vt) + " need " + std::to_string(expected));
    g.densities = decode(file_in.read(data_offset, std::size_t(expected)), 0, count, vt, order);
    return g;
}

}  // namespace brume::scene_io
