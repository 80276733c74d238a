// Stage 2 for meshes: clean-up and normals. Pure Eigen; the loaders hand meshes to these.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <cstddef>
#include <random>
#include <vector>

namespace reuleaux {

/// Merges vertices whose positions agree to `relative_tolerance` × the bounding-box diagonal
/// (STL stores every corner separately; crease-aware normals need the shared vertices). Faces are
/// re-indexed; corner normals, if any, are dropped (they are per corner and stay valid, but
/// welding is meant to precede normal computation). Returns the number of vertices merged away.
std::size_t weld_vertices(TriangleMesh& mesh, double relative_tolerance = 1e-9);

/// True when every coordinate of p is finite and within ±bound (the loaders' test for usable points).
inline bool bounded_point(const Eigen::Vector3d& p, double bound) {
  return p.allFinite() && (p.array().abs() <= bound).all();  // not maxCoeff: it may skip a NaN
}

/// Drops faces with a repeated vertex, an index out of range, zero area, or a corner that is
/// non-finite or beyond ±max_coordinate (so that no later sum or grid overflows). Returns how many
/// were dropped.
std::size_t remove_degenerate_faces(TriangleMesh& mesh, double max_coordinate = 1e15);

/// Drops vertices that no face uses and re-indexes the faces. Returns how many were dropped.
std::size_t remove_unused_vertices(TriangleMesh& mesh);

/// Winds every face consistently with its neighbours and, on closed components, outward: the
/// normal (b − a) × (c − a) points out of the solid. Careless exporters wind faces at random, and
/// grasps, contacts and visibility need inside from outside (the symmetry itself does not: w and −w
/// give the same moment matrix). Faces are made consistent across manifold edges, component by
/// component (breadth first); a closed component then gets positive signed volume, or negative when it
/// lies inside an odd number of other closed components (the wall of a cavity). Open components
/// keep the winding most of their faces had. Call before normals are computed (corner normals are
/// dropped). Returns how many faces were flipped.
std::size_t orient_faces(TriangleMesh& mesh);

/// Closes cracks at T-junctions: an edge with one face whose interior passes within
/// `relative_tolerance` × the bounding-box diagonal of a boundary vertex is split there, as
/// generated unions of closed pieces need. Returns how many splits were made.
std::size_t split_t_junctions(TriangleMesh& mesh, double relative_tolerance = 1e-7);

/// What repair_mesh did.
struct MeshRepairs {
  std::size_t degenerate_faces = 0;  ///< dropped: zero area, or a non-finite or absurd corner
  std::size_t unused_vertices = 0;   ///< dropped with them
  std::size_t t_junctions_split = 0;
  std::size_t faces_flipped = 0;
};

/// The clean-up every loaded mesh gets, in this order: faces with unusable corners dropped (and the
/// vertices only they used, so that welding quantises over the part's own bounding box), vertices
/// welded, faces collapsed by welding dropped, T-junction cracks closed, faces oriented outward.
/// Leaves no corner normals. The mesh may end with no faces.
MeshRepairs repair_mesh(TriangleMesh& mesh, double max_coordinate = 1e15);

/// The boundary edges (used by one face only), as pairs of vertex indices; empty for a closed mesh.
std::vector<std::pair<int, int>> boundary_edges(const TriangleMesh& mesh);

/// The faces of their own among a mesh's flats (faces joined across edges within 0.25° of one
/// plane): a flat of at least 0.5 % of the area that turns smoothly (under `crease_angle_deg`) into
/// other flats, and is at least 1.5 × as wide across each such fold as the flat it turns into. A CAD
/// plane beside a tangent fillet or a shallow chamfer is one; the facets of a tessellated cylinder,
/// cone or sphere, each about as wide as the next, are not. Returns each face's flat id when the
/// flat is a face of its own, else −1.
std::vector<int> own_flats(const TriangleMesh& mesh, double crease_angle_deg = 40.0);

/// Crease-aware smooth normals: the corners around a vertex share one normal within each wedge of
/// faces joined across edges whose dihedral angle (between face normals) is below
/// `crease_angle_deg`; sharp edges split the fan. The shared normal is the angle-weighted mean of
/// the wedge's face normals (Thürmer & Wüthrich 1998), so tessellated cylinders, cones and spheres
/// get the normals of the surface they approximate, while box edges stay sharp. A wedge at the
/// mesh's open boundary has faces on one side only, and its mean is the normal half a face inward:
/// it is extrapolated to the vertex from the full wedges of its neighbours (first order; planes are
/// unchanged, and so are closed meshes). A face of its own (own_flats) keeps its plane's normal:
/// its smooth edges are cut, and the far side's wedges are extrapolated as at an open boundary.
/// Precondition: vertices welded (see weld_vertices).
void compute_crease_normals(TriangleMesh& mesh, double crease_angle_deg = 40.0);

/// Sets corner normals to the face normals (exact for polyhedral parts).
void compute_face_normals(TriangleMesh& mesh);

/// About `count` points spread over the faces by area (systematic sampling on the cumulative area,
/// and a low-discrepancy lattice inside each face), each with its face's normal by winding and an
/// equal share of the area: a dense, deterministic sampling of the faces themselves (where the
/// quadrature samples of moment_matrix stay at six per face, however large). `face_of_sample`,
/// when given, receives each sample's face.
SurfaceSamples spread_samples(const TriangleMesh& mesh, std::size_t count, std::vector<Eigen::Index>* face_of_sample = nullptr);

/// True when every edge is shared by exactly two faces (a closed surface).
bool is_closed(const TriangleMesh& mesh);

/// How far the flat faces of a smooth-normal mesh stray from the curved surface they stand for:
/// the 90th percentile over faces of the largest edge sagitta |e| φ / 8 (an arc of chord |e|
/// turning by the angle φ between its end normals). 0 for flat normals. Input units.
double tessellation_deviation(const TriangleMesh& mesh);

/// Total area of the mesh's faces.
double surface_area(const TriangleMesh& mesh);

/// For each face and edge slot s (the edge from corner s to corner s + 1), the face across that
/// edge, or −1 at a boundary or a non-manifold edge.
Eigen::Matrix3Xi face_neighbours(const TriangleMesh& mesh);

/// A point on a face in barycentric form: weight b1 on corner 1, b2 on corner 2, 1 − b1 − b2 on
/// corner 0.
struct SurfacePoint {
  Eigen::Index face = 0;
  double b1 = 0, b2 = 0;
};

Eigen::Vector3d point_at(const TriangleMesh& mesh, const SurfacePoint& s);

/// The corner normals blended by barycentric weight, not normalised (for a caller that
/// differentiates the normal). Precondition: mesh.smooth().
Eigen::Vector3d blended_corner_normal(const TriangleMesh& mesh, const SurfacePoint& s);

/// The normal the mesh stands for at s: the Phong interpolation of the corner normals when the mesh
/// has them, else the face normal; oriented by the face's winding either way.
Eigen::Vector3d normal_at(const TriangleMesh& mesh, const SurfacePoint& s);

/// Draws surface points uniformly by area, optionally skipping excluded faces (`excluded[f]`).
class AreaSampler {
 public:
  explicit AreaSampler(const TriangleMesh& mesh, const std::vector<bool>& excluded = {});
  double area() const { return total_; }  ///< of the faces that can be drawn
  /// Three uniform draws per point (face, then the two barycentric coordinates, folded).
  SurfacePoint draw(std::mt19937_64& rng) const;

 private:
  std::vector<double> cdf_;
  double total_ = 0;
};

}  // namespace reuleaux
