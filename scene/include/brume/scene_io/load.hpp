// brume/scene_io/load.hpp - scene files: the JSON form of brume::scene and its grid files.
//
// The schema, every key with its unit, default and range, is docs/scenes.md. Reading a file
// checks everything the header's brume::scenes::validate() checks and more (unknown keys,
// wrong types, the version, grid files), and every error names the file, the JSON path and
// what is allowed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <brume/scene.hpp>

namespace brume::scene_io {

/// The version of the JSON form this build reads (the "brume_scene" key).
inline constexpr int scene_version = 1;

/// A scene file that cannot be read: what() is "<source>: <json path>: <problem>" (the path
/// left out where the problem is the whole text, such as a JSON syntax error).
class load_error : public std::runtime_error {
public:
    load_error(std::string source, std::string json_path, const std::string& problem);
    const std::string& source() const noexcept { return source_; }
    const std::string& json_path() const noexcept { return json_path_; }

private:
    std::string source_;
    std::string json_path_;
};

// ---- What a scene file can make brume read (docs/security.md) -----------------------------

/// An input file (a grid file, or a scene file's own bytes) that cannot be read: what() names
/// the file and the problem.
class grid_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A scene file's size limit: a grid this large belongs in a grid file.
inline constexpr std::uintmax_t max_scene_file_bytes = std::uintmax_t(64) << 20;
/// How deep a scene's JSON may nest (the schema itself is 3 deep; a grid's data 4).
inline constexpr int max_json_depth = 32;
/// A grid file's size limit: the largest raw grid (scenes::max_grid_voxels f32 voxels) and a
/// NRRD header; an OpenVDB file is compressed and smaller.
inline constexpr std::uintmax_t max_grid_file_bytes =
    std::uintmax_t(scenes::max_grid_voxels) * 4 + (std::uintmax_t(1) << 20);

struct load_options {
    /// A grid file must lie in the scene's folder or below it (its path resolved, symbolic
    /// links followed), so that a scene from elsewhere cannot make brume read, or `brume web`
    /// publish, a file outside it. true: any readable path (`--allow-any-grid-path`).
    bool allow_any_grid_path = false;
};

/// Reads and validates the scene file at `file` (a regular file of at most
/// max_scene_file_bytes); grid files are found relative to its folder.
scenes::scene load_scene(const std::filesystem::path& file, const load_options& options = {});

/// Parses and validates the JSON text of a scene; relative grid file paths are taken from
/// `base_dir`, and confined to it unless options.allow_any_grid_path; `source` names the text
/// in errors.
scenes::scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir,
                          const std::string& source = "<scene>", const load_options& options = {});

/// `text` as an error message quotes input: in single quotes (unless `quotes` is false), at
/// most `max_chars` characters of it, then "..." and its size in bytes; a NUL, a control
/// character and a byte that is not part of valid UTF-8 escaped (\0, \n, \t, \xNN). Input is
/// never echoed whole: a message stays short whatever the input holds.
std::string quote(std::string_view text, std::size_t max_chars = 48, bool quotes = true);
/// A path quoted the same way, at most 160 characters.
std::string quote_path(const std::filesystem::path& p);

/// An input file opened for reading: a regular file (not a directory, FIFO, device or socket:
/// it is opened without blocking and checked before anything is read) of at most max_bytes.
/// Every error (grid_error) names the file and what was wrong.
class input_file {
public:
    input_file(const std::filesystem::path& file, std::uintmax_t max_bytes);
    ~input_file();
    input_file(const input_file&) = delete;
    input_file& operator=(const input_file&) = delete;
    /// Its size when opened.
    std::uintmax_t size() const noexcept { return size_; }
    /// `n` bytes from `offset`, which must lie within size(); the file must not have shrunk.
    std::string read(std::uintmax_t offset, std::size_t n) const;
    /// The whole file, which must still be size() bytes.
    std::string read_all() const;

private:
    std::string name_;
    int fd_ = -1;
    std::uintmax_t size_ = 0;
};

/// Every key the loader reads, as its path with the section's variant left out
/// ("brume_scene", "medium.scale_height", "light.sun.shadow_steps", "medium.box.min"), sorted.
std::vector<std::string> schema_keys();

// ---- Grid files -----------------------------------------------------------------------------

/// A voxel's storage. Integers are normalised: u8 v -> v/255, u16 v -> v/65535; f32 as stored.
enum class voxel_type { u8, u16, f32 };
enum class byte_order { little, big };

/// Bytes per voxel of `t`.
std::size_t voxel_bytes(voxel_type t);

/// A grid read from a file, x fastest.
struct grid_data {
    std::array<int, 3> dimensions{};
    std::vector<float> densities;
};

/// The densities of a headerless file of nx·ny·nz voxels, x fastest; its size must be exactly
/// nx·ny·nz·voxel_bytes(type).
std::vector<float> read_raw_grid(const std::filesystem::path& file,
                                 const std::array<int, 3>& dimensions, voxel_type type,
                                 byte_order order);

/// A NRRD file (http://teem.sourceforge.net/nrrd/format.html) with its data attached: dimension
/// 3, type uint8 / uint16 / float, encoding raw; the first axis is x. Other types, encodings,
/// dimensions and detached data files are rejected by name.
grid_data read_nrrd_grid(const std::filesystem::path& file);

/// One grid of an OpenVDB file, as its metadata describes it.
struct vdb_grid_info {
    std::string name;
    std::string value_type;  ///< OpenVDB's name of the voxel type: "float", "double", "vec3s", ...
    bool level_set = false;  ///< grid class level set: signed distances, not densities
};

/// Whether this build reads OpenVDB files (it was configured with Debian's libopenvdb-dev);
/// without, the two functions below throw grid_error saying so.
bool vdb_supported() noexcept;

/// The grids of an OpenVDB file, in file order.
std::vector<vdb_grid_info> list_vdb_grids(const std::filesystem::path& file);

/// Picks a grid of an OpenVDB file by name, given its grids in file order.
using vdb_grid_chooser = std::function<std::string(const std::vector<vdb_grid_info>&)>;

/// The float grid `choose` names (or `grid_name`) of an OpenVDB file, read once, as a dense
/// grid over the bounding box of its active voxels (active tiles included), x fastest: voxel
/// (i, j, k) is index-space voxel bbox.min + (i, j, k); the grid's transform is ignored.
/// Inactive voxels inside the box read as the value OpenVDB stores there (the background, or
/// an inactive tile's value); negative values become 0. Refused: a file that does not open, is
/// not OpenVDB's or ends early; a grid that is absent, not float, a level set, without active
/// voxels, larger than scenes::max_grid_dimension per axis or scenes::max_grid_voxels, or
/// holding NaN or infinity. load_scene's chooser is in docs/scenes.md. OpenVDB parses the file
/// in a child process (OpenVDB 10's reader overflows the heap on some damaged files), so a
/// file that crashes or hangs it is refused as damaged; the chooser runs in the caller.
grid_data read_vdb_grid(const std::filesystem::path& file, const vdb_grid_chooser& choose);
grid_data read_vdb_grid(const std::filesystem::path& file, const std::string& grid_name);

}  // namespace brume::scene_io
