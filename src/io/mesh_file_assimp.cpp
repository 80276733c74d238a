// The assimp adapter. assimp's JoinIdenticalVertices compares every attribute, so the STL's
// per-face normals would keep corners apart; only positions are taken, and they are welded by
// reuleaux::weld_vertices instead.
#include <reuleaux/io/mesh_file.hpp>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <new>

namespace reuleaux::io {

MeshFile read_mesh(const std::string& path, const LoadLimits& limits) {
  MeshFile out;
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  out.format = ext;

  Assimp::Importer imp;
  const aiScene* scene = nullptr;
  try {
    // Only positions are read, so no component removal is needed; polygons are triangulated,
    // points and lines skipped below. (Each further post-process step costs a pass over the scene.)
    scene = imp.ReadFile(path, aiProcess_Triangulate);
  } catch (const std::bad_alloc&) {
    throw LoadError(path, "out of memory while reading (the file declares more data than it holds?)");
  }
  if (!scene) {
    std::string why = imp.GetErrorString();
    if (why.empty()) why = "assimp could not read it";
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw LoadError(path, "not a readable mesh (" + why + ")");
  }
  if (scene->mMetaData) {
    double f = 0;
    if (scene->mMetaData->Get("UnitScaleFactor", f) && f > 0) out.unit_in_metres = f / 100.0;  // FBX: cm
  }

  // Count first, so that the limits hold before anything large is allocated.
  std::uint64_t nv = 0, nf = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    nv += scene->mMeshes[i]->mNumVertices;
    nf += scene->mMeshes[i]->mNumFaces;
  }
  if (nv > limits.max_elements || nf > limits.max_elements)
    throw LoadError(path, "more than " + std::to_string(limits.max_elements) + " elements (option max_elements)");

  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> faces;
  verts.reserve(nv);  // exact unless nodes instance a mesh more than once
  faces.reserve(nf);
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 T = parent * node->mTransformation;
    const int node_index = int(out.node_names.size());
    if (node->mNumMeshes > 0) out.node_names.emplace_back(node->mName.C_Str());
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
      const int base = int(verts.size());
      for (unsigned v = 0; v < m->mNumVertices; ++v) {
        const aiVector3D p = T * m->mVertices[v];
        verts.emplace_back(p.x, p.y, p.z);
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) {
          ++out.non_triangles;
          continue;
        }
        faces.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]), base + int(face.mIndices[2]));
        out.face_node.push_back(node_index);
      }
      ++out.meshes;
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], T);
  };
  if (scene->mRootNode) walk(scene->mRootNode, aiMatrix4x4());
  if (faces.empty()) throw LoadError(path, "the file holds no triangles (empty scene, or points and lines only)");

  out.mesh.vertices.resize(3, Eigen::Index(verts.size()));
  for (std::size_t i = 0; i < verts.size(); ++i) out.mesh.vertices.col(Eigen::Index(i)) = verts[i];
  out.mesh.faces.resize(3, Eigen::Index(faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) out.mesh.faces.col(Eigen::Index(i)) = faces[i];
  return out;
}

void write_mesh(const std::string& path, const TriangleMesh& mesh, const std::string& format_id) {
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  aiMesh* m = scene.mMeshes[0];
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = unsigned(mesh.vertices.cols());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i)
    m->mVertices[i] = aiVector3D(ai_real(mesh.vertices(0, i)), ai_real(mesh.vertices(1, i)), ai_real(mesh.vertices(2, i)));
  m->mNumFaces = unsigned(mesh.faces.cols());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3]{unsigned(mesh.faces(0, f)), unsigned(mesh.faces(1, f)), unsigned(mesh.faces(2, f))};
  }
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format_id, path) != AI_SUCCESS)
    throw std::runtime_error(path + ": assimp could not export " + format_id + " (" + exporter.GetErrorString() + ")");
}

}  // namespace reuleaux::io
