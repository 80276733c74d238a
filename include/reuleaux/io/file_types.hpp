// The one table of file extensions: which reader takes a file, and whether it holds a mesh, a
// point cloud or either (PLY). The loader, `batch`'s folder walk and the help text all read it.
#pragma once

#include <reuleaux/io/formats.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace reuleaux::io {

/// The strict byte readers of formats.hpp, assimp's scene reader (mesh_file.hpp) and
/// OpenCASCADE's STEP and IGES readers (cad.hpp), the last two run in the reader sandbox.
enum class Reader { stl, ply, off, obj, pcd, text, scene, cad };

struct FileType {
  const char* extension;  ///< lower case, no dot
  Reader reader;
  bool mesh;   ///< may hold triangles
  bool cloud;  ///< may hold points only (PLY: either, by whether it has faces)
};

/// Every extension Reuleaux reads, meshes first.
const std::vector<FileType>& file_types();
/// The file's type by its extension (case-insensitive); null when unknown.
const FileType* file_type(const std::string& path);
/// The lower-case extension of a path without its dot ("" when none).
std::string extension_of(const std::string& path);
/// Runs a byte reader (precondition: reader is neither scene nor cad). Throws FormatError.
RawGeometry read_bytes_as(Reader reader, std::string_view bytes, const LoadLimits& limits = {});

}  // namespace reuleaux::io
