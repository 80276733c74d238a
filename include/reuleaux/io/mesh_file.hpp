// Meshes through assimp (the only file that includes assimp is src/adapters/assimp_mesh.cpp).
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/geometry/surface.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::io {

struct MeshFile {
  TriangleMesh mesh;                     ///< all meshes of the scene, node transforms applied, positions only
  std::string format;                    ///< lower-case extension, e.g. "stl"
  std::size_t meshes = 0;                ///< meshes merged
  std::size_t non_triangles = 0;         ///< point and line primitives skipped
  std::optional<double> unit_in_metres;  ///< when the file states its unit
  /// The scene nodes that hold meshes, in the order met, and the node of every face: the parts of
  /// an assembly stored in one file (glTF, COLLADA, 3MF objects).
  std::vector<std::string> node_names;
  std::vector<int> face_node;
};

/// Reads the scene formats assimp imports (glTF/GLB, 3MF, COLLADA, FBX, 3DS, AMF, …; the simple
/// formats have their own readers in formats.hpp).
/// Throws LoadError with the reason: missing or unreadable file, over the limits, unknown
/// format, truncated data, or no triangles in the scene.
MeshFile read_mesh(const std::string& path, const LoadLimits& limits = {});

/// Writes a mesh with assimp's exporter; `format_id` is assimp's (e.g. "gltf2", "glb2", "3mf",
/// "collada", "stl", "obj", "ply"). Throws std::runtime_error on failure.
void write_mesh(const std::string& path, const TriangleMesh& mesh, const std::string& format_id);

}  // namespace reuleaux::io
