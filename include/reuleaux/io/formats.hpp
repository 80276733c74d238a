// Stage 1 of the pipeline, reading: strict parsers of the simple formats (STL, PLY, OFF, OBJ, PCD
// and plain-text points), written here so that no damaged file of these formats ever reaches a
// third-party reader that can crash or abort on it (Debian's assimp is built with assertions on).
// Each parser reads from bytes already in memory and checks every count a header declares
// against the bytes present before it allocates anything; each is a libFuzzer target
// (fuzz/, -DREULEAUX_FUZZ=ON). One implementation file per format: src/io/formats/<format>.cpp.
#pragma once

#include <reuleaux/io/errors.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>
#include <string_view>

namespace reuleaux::io {

/// A file's content does not follow its format. what() is the reason, without the file name
/// (the loader prefixes it, see LoadError); quoted file content is reduced to printable ASCII.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What a file holds, before any cleaning: positions, optional per-point normals, triangles.
/// Coordinates are as read (non-finite ones included: the loader drops and counts them).
struct RawGeometry {
  Eigen::Matrix3Xd vertices;  ///< one column per vertex or point
  Eigen::Matrix3Xd normals;   ///< empty, or one column per vertex (PLY nx/ny/nz, PCD normal_x…, text x y z nx ny nz)
  Eigen::Matrix3Xi faces;     ///< triangles, indices into vertices (checked in range); empty for clouds
  Eigen::VectorXd labels;     ///< empty, or one per point: a PCD's `label` field (segmentation ground truth)
  /// The bodies a file names (OBJ `o` and `g`), and the group of every face (−1: before any);
  /// empty when it names none.
  std::vector<std::string> groups;
  std::vector<int> face_group;
  /// Where the sensor stood (a PCD's VIEWPOINT translation), when the file says.
  std::optional<Eigen::Vector3d> viewpoint;
  /// An organised cloud's image size (PCD WIDTH × HEIGHT with HEIGHT > 1: a depth image, points
  /// row by row); 0 for an unorganised one.
  Eigen::Index image_width = 0, image_height = 0;
  std::size_t polygons_split = 0;  ///< polygons of more than three corners, split into triangle fans
  std::size_t faces_skipped = 0;   ///< faces of fewer than three corners (points, lines)
};

/// STL, ASCII or binary. A file that starts with "solid" is binary when its size is exactly that of
/// the triangle count at byte 80 (some exporters write "solid" into the binary header).
RawGeometry read_stl(std::string_view bytes, const LoadLimits& limits = {});

/// PLY 1.0: ascii, binary_little_endian and binary_big_endian; any scalar type; elements other than
/// vertex and face skipped; a file without faces is a point cloud.
RawGeometry read_ply(std::string_view bytes, const LoadLimits& limits = {});

/// OFF with its variants (COFF, NOFF, CNOFF…, counts on the magic line or the next); ascii only.
RawGeometry read_off(std::string_view bytes, const LoadLimits& limits = {});

/// Wavefront OBJ: `v` and `f` lines (v, v/t, v//n, v/t/n, negative indices counted from the end);
/// every other statement ignored. Groups and objects are merged.
RawGeometry read_obj(std::string_view bytes, const LoadLimits& limits = {});

/// PCD 0.7 (and 0.6 without VERSION): DATA ascii, binary or binary_compressed (LZF), fields x y z
/// of type F (4 or 8 bytes), normals from normal_x/normal_y/normal_z when present.
RawGeometry read_pcd(std::string_view bytes, const LoadLimits& limits = {});

/// One point per line, `x y z` or `x y z nx ny nz` (separated by blanks or commas); blank lines and
/// lines starting with '#' skipped (CGAL's .pwn, .xyz, .txt).
RawGeometry read_text_points(std::string_view bytes, const LoadLimits& limits = {});

/// The bytes of `s` fit to quote in a message: printable ASCII kept, everything else as '?', at
/// most `max_chars` characters.
std::string printable(std::string_view s, std::size_t max_chars = 60);

}  // namespace reuleaux::io
