// A tessellated B-rep with the truth of its faces (shapes/cad_solids.hpp): the CAD reader's face
// types and parameters, kept per triangle, as the ground truth of a mesh's segmentation.
#include <reuleaux/io/cad.hpp>
#include <reuleaux/shapes/cad_solids.hpp>

namespace reuleaux::shapes::cad {

Composite composite_of(const io::CadModel& m, const std::string& name) {
  Composite c;
  c.name = name, c.mesh = m.mesh, c.face_piece = m.triangle_face;
  c.size = m.mesh.vertices.cols() ? (m.mesh.vertices.rowwise().maxCoeff() - m.mesh.vertices.rowwise().minCoeff()).norm() : 0.0;
  for (const io::CadFace& f : m.faces) {
    PatchTruth p;
    Truth& t = p.truth;
    t.size = c.size;
    switch (f.type) {
      case io::CadSurfaceType::plane: t.pair = LowerPair::planar, t.normal = f.direction, t.point = f.location, p.surface = SurfaceType::plane; break;
      case io::CadSurfaceType::cylinder:
        t.pair = LowerPair::cylindrical, t.axis_direction = f.direction, t.axis_point = f.location, t.radius = f.radius;
        p.surface = SurfaceType::cylinder;
        break;
      case io::CadSurfaceType::sphere:
        t.pair = LowerPair::spherical, t.center = f.location, t.radius = f.radius, p.surface = SurfaceType::sphere;
        break;
      case io::CadSurfaceType::cone:
      case io::CadSurfaceType::torus:
      case io::CadSurfaceType::revolution:
        t.pair = LowerPair::revolute, t.axis_direction = f.direction, t.axis_point = f.location;
        p.surface = f.type == io::CadSurfaceType::cone    ? SurfaceType::cone
                    : f.type == io::CadSurfaceType::torus ? SurfaceType::torus
                                                          : SurfaceType::revolution;
        p.half_angle = f.half_angle, p.minor_radius = f.minor_radius;
        break;
      case io::CadSurfaceType::extrusion: t.pair = LowerPair::prismatic, t.direction = f.direction, p.surface = SurfaceType::extrusion; break;
      default: t.pair = LowerPair::insufficient; break;
    }
    p.name = io::to_string(f.type);
    c.pieces.push_back(p);
  }
  return c;
}

Composite tessellated(const std::string& path, double relative_deflection, const std::string& name) {
  const io::CadModel probe = io::read_cad(path);
  io::CadOptions o;
  o.deflection = relative_deflection * (probe.mesh.vertices.rowwise().maxCoeff() - probe.mesh.vertices.rowwise().minCoeff()).norm();
  return composite_of(io::read_cad(path, o), name);
}

}  // namespace reuleaux::shapes::cad
