// The only file that includes OpenCASCADE: STEP and IGES through XDE (names, placements and
// repeated instances of the product structure), exact face samples and the tessellation.
#include <reuleaux/io/cad.hpp>

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDF_Tool.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Trsf.hxx>

#include <array>
#include <cmath>
#include <fstream>
#include <map>

namespace reuleaux::io {
namespace {

using Vec3 = Eigen::Vector3d;

Vec3 vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

/// A triangle quadrature rule: barycentric points and weights summing to 1.
struct TriangleRule {
  std::vector<std::array<double, 3>> points;
  std::vector<double> weights;
};

/// Strang & Fix / Dunavant: the 7-point rule exact to degree 5, the 3-point rule exact to degree 2,
/// the centroid (degree 1). The moment matrix's entries are of degree 2 in the position, so on a
/// plane (constant area element) even the 3-point rule integrates them exactly.
const TriangleRule& rule(int order) {
  static const TriangleRule seven = [] {
    const double a = 0.059715871789770, b = 0.470142064105115, c = 0.797426985353087, d = 0.101286507323456;
    const double wa = 0.132394152788506, wc = 0.125939180544827;
    return TriangleRule{{{1. / 3, 1. / 3, 1. / 3}, {a, b, b}, {b, a, b}, {b, b, a}, {c, d, d}, {d, c, d}, {d, d, c}},
                        {0.225, wa, wa, wa, wc, wc, wc}};
  }();
  static const TriangleRule three{{{2. / 3, 1. / 6, 1. / 6}, {1. / 6, 2. / 3, 1. / 6}, {1. / 6, 1. / 6, 2. / 3}}, {1. / 3, 1. / 3, 1. / 3}};
  static const TriangleRule one{{{1. / 3, 1. / 3, 1. / 3}}, {1.0}};
  return order >= 7 ? seven : order >= 3 ? three : one;
}

std::string label_name(const TDF_Label& l) {
  Handle(TDataStd_Name) n;
  if (!l.FindAttribute(TDataStd_Name::GetID(), n)) return "";
  return TCollection_AsciiString(n->Get()).ToCString();  // UTF-8 (non-ASCII kept)
}

Eigen::Matrix4d matrix(const TopLoc_Location& loc) {
  const gp_Trsf t = loc.Transformation();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = t.Value(r + 1, c + 1);
  return m;
}

/// One leaf of the product structure: a part's shape placed in the model.
struct Instance {
  TopoDS_Shape shape;
  CadPart part;
};

/// Walks the assembly tree from a label: references to their products with their placements
/// composed, assemblies into their components, anything else a part.
void walk(const TDF_Label& label, const TopLoc_Location& placement, std::map<std::string, int>& prototypes, std::vector<Instance>& out) {
  TDF_Label product = label;
  TopLoc_Location here = placement;
  std::string name = label_name(label);
  if (XCAFDoc_ShapeTool::IsReference(label)) {
    XCAFDoc_ShapeTool::GetReferredShape(label, product);
    here = placement * XCAFDoc_ShapeTool::GetLocation(label);
    if (name.empty()) name = label_name(product);
  }
  if (XCAFDoc_ShapeTool::IsAssembly(product)) {
    TDF_LabelSequence components;
    XCAFDoc_ShapeTool::GetComponents(product, components);
    for (Standard_Integer i = 1; i <= components.Length(); ++i) walk(components.Value(i), here, prototypes, out);
    return;
  }
  TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(product);
  if (shape.IsNull()) return;
  TCollection_AsciiString entry;
  TDF_Tool::Entry(product, entry);
  const auto it = prototypes.try_emplace(entry.ToCString(), int(prototypes.size())).first;
  Instance inst;
  inst.shape = here.IsIdentity() ? shape : shape.Moved(here);
  inst.part.name = name;
  inst.part.placement = matrix(here);
  inst.part.prototype = it->second;
  out.push_back(std::move(inst));
}

/// Whether the bytes begin as the format says: STEP's "ISO-10303-21;", IGES's start or global
/// section flag in column 73 of the first line.
bool looks_like(const std::string& path, bool step) {
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  if (step) return head.find("ISO-10303-21") != std::string::npos;
  const auto eol = head.find_first_of("\r\n");
  return head.size() >= 73 && (eol == std::string::npos || eol >= 73) && (head[72] == 'S' || head[72] == 'G');
}

CadFace face_surface(const BRepAdaptor_Surface& s, bool reversed) {
  CadFace f;
  switch (s.GetType()) {
    case GeomAbs_Plane: {
      const gp_Pln p = s.Plane();
      f.type = CadSurfaceType::plane;
      f.location = vec(p.Location().XYZ());
      // The face's outward normal: the plane's own normal, flipped for a reversed face; an
      // indirect frame's normal is the opposite of its main direction's cross product.
      Vec3 n = vec(p.Axis().Direction().XYZ());
      if (!p.Direct()) n = -n;
      f.direction = reversed ? Vec3(-n) : n;
      break;
    }
    case GeomAbs_Cylinder: {
      const gp_Cylinder c = s.Cylinder();
      f.type = CadSurfaceType::cylinder;
      f.location = vec(c.Location().XYZ()), f.direction = vec(c.Axis().Direction().XYZ()), f.radius = c.Radius();
      break;
    }
    case GeomAbs_Cone: {
      const gp_Cone c = s.Cone();
      f.type = CadSurfaceType::cone;
      f.location = vec(c.Location().XYZ()), f.direction = vec(c.Axis().Direction().XYZ());
      f.radius = c.RefRadius(), f.half_angle = std::abs(c.SemiAngle());
      break;
    }
    case GeomAbs_Sphere: {
      const gp_Sphere c = s.Sphere();
      f.type = CadSurfaceType::sphere;
      f.location = vec(c.Location().XYZ()), f.radius = c.Radius();
      break;
    }
    case GeomAbs_Torus: {
      const gp_Torus c = s.Torus();
      f.type = CadSurfaceType::torus;
      f.location = vec(c.Location().XYZ()), f.direction = vec(c.Axis().Direction().XYZ());
      f.radius = c.MajorRadius(), f.minor_radius = c.MinorRadius();
      break;
    }
    case GeomAbs_SurfaceOfRevolution: {
      const gp_Ax1 a = s.AxeOfRevolution();
      f.type = CadSurfaceType::revolution;
      f.location = vec(a.Location().XYZ()), f.direction = vec(a.Direction().XYZ());
      break;
    }
    case GeomAbs_SurfaceOfExtrusion:
      f.type = CadSurfaceType::extrusion;
      f.direction = vec(s.Direction().XYZ());
      break;
    case GeomAbs_BSplineSurface: f.type = CadSurfaceType::bspline; break;
    case GeomAbs_BezierSurface: f.type = CadSurfaceType::bezier; break;
    case GeomAbs_OffsetSurface: f.type = CadSurfaceType::offset; break;
    default: f.type = CadSurfaceType::other; break;
  }
  return f;
}

/// Faces on one geometric surface: same type, parameters within `tol` (lengths) and 1e-9 (angles).
bool same_surface(const CadFace& a, const CadFace& b, double tol) {
  if (a.type != b.type) return false;
  const double atol = 1e-9;
  auto parallel = [&](const Vec3& u, const Vec3& v) { return u.cross(v).norm() <= atol; };
  auto on_line = [&](const Vec3& p, const Vec3& q, const Vec3& d) { return (p - q - (p - q).dot(d) * d).norm() <= tol; };
  switch (a.type) {
    case CadSurfaceType::plane:
      return parallel(a.direction, b.direction) && std::abs((b.location - a.location).dot(a.direction)) <= tol && a.direction.dot(b.direction) > 0;
    case CadSurfaceType::cylinder:
      return std::abs(a.radius - b.radius) <= tol && parallel(a.direction, b.direction) && on_line(b.location, a.location, a.direction);
    case CadSurfaceType::sphere: return std::abs(a.radius - b.radius) <= tol && (a.location - b.location).norm() <= tol;
    case CadSurfaceType::torus:
      return std::abs(a.radius - b.radius) <= tol && std::abs(a.minor_radius - b.minor_radius) <= tol && parallel(a.direction, b.direction) &&
             (a.location - b.location).norm() <= tol;
    case CadSurfaceType::cone: {
      // One cone: the same axis and half-angle, and the same apex.
      if (std::abs(a.half_angle - b.half_angle) > atol || !parallel(a.direction, b.direction) || !on_line(b.location, a.location, a.direction))
        return false;
      const double t = std::tan(a.half_angle);
      const Vec3 apex_a = a.location - a.radius / t * a.direction,
                 apex_b = b.location - b.radius / t * (a.direction.dot(b.direction) > 0 ? 1 : -1) * a.direction;
      return (apex_a - apex_b).norm() <= tol;
    }
    default: return false;  // free-form faces stay apart
  }
}

}  // namespace

CadModel read_cad(const std::string& path, const CadOptions& options, const LoadLimits& limits) {
  const bool step = !is_iges(path);
  const std::string reader_name = cad_reader_name(path);
  if (!looks_like(path, step))
    throw LoadError(path, step ? "not a STEP file (no ISO-10303-21 header)" : "not an IGES file (no start or global section in columns 73–80)");
  // OpenCASCADE reports through its messenger, on standard output by default: ours to word.
  Message::DefaultMessenger()->ChangePrinters().Clear();
  CadModel model;
  model.format = step ? "step" : "iges";
  try {
    Handle(TDocStd_Document) doc;
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
    // The translators' parameters exist once their controllers are initialised; only then does
    // setting the session's unit take (otherwise it is silently ignored in a fresh process).
    STEPControl_Controller::Init();
    IGESControl_Controller::Init();
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    if (step) {
      STEPCAFControl_Reader r;
      r.SetNameMode(true);
      if (r.ReadFile(path.c_str()) != IFSelect_RetDone) throw LoadError(path, reader_name + " could not parse the file (truncated or damaged?)");
      TColStd_SequenceOfAsciiString lengths, angles, solids;
      r.ChangeReader().FileUnits(lengths, angles, solids);
      if (lengths.Length() > 0) model.file_unit = lengths.Value(1).ToCString();
      if (!r.Transfer(doc)) throw LoadError(path, reader_name + " found no shape it could transfer");
    } else {
      IGESCAFControl_Reader r;
      r.SetNameMode(true);
      if (r.ReadFile(path.c_str()) != IFSelect_RetDone) throw LoadError(path, reader_name + " could not parse the file (truncated or damaged?)");
      const Handle(IGESData_IGESModel) m = Handle(IGESData_IGESModel)::DownCast(r.Model());
      if (!m.IsNull() && !m->GlobalSection().UnitName().IsNull()) model.file_unit = m->GlobalSection().UnitName()->ToCString();
      if (!r.Transfer(doc)) throw LoadError(path, reader_name + " found no shape it could transfer");
    }
    // The document's unit (metres per unit of the coordinates OpenCASCADE gives) and the output's.
    double doc_unit = 1e-3;
    XCAFDoc_DocumentTool::GetLengthUnit(doc, doc_unit);
    const std::optional<double> file_unit = length_unit(model.file_unit);
    const double out_unit = options.unit_in_metres ? *options.unit_in_metres : file_unit ? *file_unit : doc_unit;
    model.unit_in_metres = out_unit;
    const double s = doc_unit / out_unit;  // output units per document unit

    const Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    TDF_LabelSequence free;
    tool->GetFreeShapes(free);
    std::map<std::string, int> prototypes;
    std::vector<Instance> instances;
    for (Standard_Integer i = 1; i <= free.Length(); ++i) walk(free.Value(i), TopLoc_Location(), prototypes, instances);
    if (instances.empty()) throw LoadError(path, reader_name + " found no shape in the file");

    Bnd_Box box;
    for (const Instance& in : instances) BRepBndLib::Add(in.shape, box);
    if (box.IsVoid()) throw LoadError(path, "no face with area (the file holds wires or points only)");
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    const double diagonal = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    if (!(diagonal > 0) || !std::isfinite(diagonal)) throw LoadError(path, "no face with area (the model's extent is empty)");
    const double deflection = options.deflection > 0 ? options.deflection / s : 1e-3 * diagonal;
    model.deflection = deflection * s;
    const double merge_tol = 1e-9 * diagonal;

    // Tessellate each product once (instances share their TShape and so its triangulation).
    for (const Instance& in : instances) {
      BRepMesh_IncrementalMesh mesher(in.shape, deflection, false, options.angular_deflection, false);
      (void)mesher;
    }
    std::size_t triangles = 0;
    for (const Instance& in : instances)
      for (TopExp_Explorer ex(in.shape, TopAbs_FACE); ex.More(); ex.Next()) {
        TopLoc_Location loc;
        const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(TopoDS::Face(ex.Current()), loc);
        if (!t.IsNull()) triangles += std::size_t(t->NbTriangles());
      }
    if (triangles > limits.max_elements) throw LoadError(path, "the tessellation has " + std::to_string(triangles) + " triangles, over the limit");
    const TriangleRule& q = rule(triangles <= 30000 ? 7 : triangles <= 150000 ? 3 : 1);

    std::vector<Vec3> verts, pts, nrms;
    std::vector<Eigen::Vector3i> tris;
    std::vector<double> wts;
    for (std::size_t k = 0; k < instances.size(); ++k) {
      model.parts.push_back(instances[k].part);
      model.parts.back().placement.topRightCorner<3, 1>() *= s;
      for (TopExp_Explorer ex(instances[k].shape, TopAbs_FACE); ex.More(); ex.Next()) {
        const TopoDS_Face& face = TopoDS::Face(ex.Current());
        TopLoc_Location loc;
        const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(face, loc);
        const bool reversed = face.Orientation() == TopAbs_REVERSED;
        const BRepAdaptor_Surface surf(face, true);
        CadFace f = face_surface(surf, reversed);
        f.part = int(k);
        const int id = int(model.faces.size());
        if (t.IsNull() || t->NbTriangles() == 0) {
          model.faces.push_back(f);  // a face the mesher could not cover (degenerate): no samples
          continue;
        }
        const gp_Trsf T = loc.Transformation();
        const int base = int(verts.size());
        const std::size_t first_sample = wts.size();
        for (Standard_Integer i = 1; i <= t->NbNodes(); ++i) verts.push_back(s * vec(t->Node(i).Transformed(T).XYZ()));
        const bool uv = t->HasUVNodes();
        for (Standard_Integer j = 1; j <= t->NbTriangles(); ++j) {
          Standard_Integer a, b, c;
          t->Triangle(j).Get(a, b, c);
          if (reversed) std::swap(b, c);
          tris.emplace_back(base + a - 1, base + b - 1, base + c - 1);
          model.triangle_face.push_back(id);
          if (!uv) continue;
          // Quadrature of the area element |S_u × S_v| over the triangle in the parameter plane.
          const gp_Pnt2d pa = t->UVNode(a), pb = t->UVNode(b), pc = t->UVNode(c);
          const double uv_area = 0.5 * std::abs((pb.X() - pa.X()) * (pc.Y() - pa.Y()) - (pc.X() - pa.X()) * (pb.Y() - pa.Y()));
          if (!(uv_area > 0)) continue;
          for (std::size_t r = 0; r < q.weights.size(); ++r) {
            const auto& l = q.points[r];
            const double u = l[0] * pa.X() + l[1] * pb.X() + l[2] * pc.X(), v = l[0] * pa.Y() + l[1] * pb.Y() + l[2] * pc.Y();
            gp_Pnt p;
            gp_Vec du, dv;
            surf.D1(u, v, p, du, dv);
            const gp_Vec n = du.Crossed(dv);
            const double jac = n.Magnitude();
            if (!(jac > 0) || !std::isfinite(jac)) continue;  // a pole or an apex: no area there
            const double w = q.weights[r] * uv_area * jac * s * s;
            pts.push_back(s * vec(p.XYZ()));
            nrms.push_back((reversed ? -1.0 : 1.0) * vec(n.XYZ()) / jac);
            wts.push_back(w);
            model.sample_face.push_back(id);
            model.sample_triangle.push_back(int(tris.size()) - 1);
            f.area += w;
          }
        }
        // The samples cover the face's trimmed domain up to its boundary's polygon in the parameter
        // plane (a disk's cap, the slivers at a sphere's poles): their weights are scaled to the
        // face's exact area, Gauss-integrated by OpenCASCADE over the exact trimming curves.
        GProp_GProps props;
        BRepGProp::SurfaceProperties(face, props);
        const double exact = props.Mass() * s * s;
        if (f.area > 0 && exact > 0 && std::isfinite(exact)) {
          for (std::size_t i = first_sample; i < wts.size(); ++i) wts[i] *= exact / f.area;
          f.area = exact;
        }
        f.location *= s, f.radius *= s, f.minor_radius *= s;
        model.faces.push_back(f);
      }
    }
    if (pts.empty()) throw LoadError(path, "no face with area could be sampled (the file holds wires, points or degenerate faces)");
    model.points.resize(3, Eigen::Index(pts.size())), model.normals.resize(3, Eigen::Index(pts.size()));
    model.weights.resize(Eigen::Index(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) model.points.col(Eigen::Index(i)) = pts[i], model.normals.col(Eigen::Index(i)) = nrms[i];
    for (std::size_t i = 0; i < wts.size(); ++i) model.weights(Eigen::Index(i)) = wts[i];
    model.mesh.vertices.resize(3, Eigen::Index(verts.size()));
    for (std::size_t i = 0; i < verts.size(); ++i) model.mesh.vertices.col(Eigen::Index(i)) = verts[i];
    model.mesh.faces.resize(3, Eigen::Index(tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i) model.mesh.faces.col(Eigen::Index(i)) = tris[i];
    // Faces of one geometric surface share an id.
    std::vector<int> representative;
    for (CadFace& f : model.faces) {
      f.surface = -1;
      for (std::size_t r = 0; r < representative.size() && f.surface < 0; ++r)
        if (same_surface(model.faces[std::size_t(representative[r])], f, merge_tol * s)) f.surface = int(r);
      if (f.surface < 0) f.surface = int(representative.size()), representative.push_back(int(&f - model.faces.data()));
    }
  } catch (const Standard_Failure& e) {
    throw LoadError(path, reader_name + " failed: " +
                              std::string(e.GetMessageString() && *e.GetMessageString() ? e.GetMessageString() : e.DynamicType()->Name()));
  }
  return model;
}

}  // namespace reuleaux::io
