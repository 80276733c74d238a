// The only file of the shapes room that includes OpenCASCADE: solids built with its modelling
// API and written as STEP or IGES, with their truth.
#include <reuleaux/shapes/cad_solids.hpp>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRep_Tool.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepFilletAPI_MakeChamfer.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepFill.hxx>
#include <BRepLib.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <GCE2d_MakeLine.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>
#include <gp_Quaternion.hxx>
#include <gp_Trsf.hxx>

#include <cmath>
#include <map>
#include <stdexcept>

namespace reuleaux::shapes::cad {
namespace {

using Vec3 = Eigen::Vector3d;

gp_Trsf placement_trsf() {
  gp_Trsf t;
  t.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(1, 2, 3)), 0.7);
  gp_Trsf s;
  s.SetTranslation(gp_Vec(3, -2, 5));
  return s * t;
}

Vec3 placed_point(const Vec3& p) {
  gp_Pnt q(p.x(), p.y(), p.z());
  q.Transform(placement_trsf());
  return {q.X(), q.Y(), q.Z()};
}
Vec3 placed_direction(const Vec3& d) {
  gp_Vec q(d.x(), d.y(), d.z());
  q.Transform(placement_trsf());
  return Vec3(q.X(), q.Y(), q.Z()).normalized();
}

TopoDS_Shape placed(const TopoDS_Shape& s) { return BRepBuilderAPI_Transform(s, placement_trsf(), true).Shape(); }

/// A helix of `pitch` per turn on the cylinder of `radius` about z, from height z0, `turns` long,
/// as an edge on the cylinder (a line in its parameter plane) with its 3D curve built.
TopoDS_Edge helix(double radius, double pitch, double z0, double turns) {
  const Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), radius);
  const gp_Dir2d d(2 * M_PI, pitch);
  const Handle(Geom2d_Line) line = new Geom2d_Line(gp_Pnt2d(0, z0), d);
  const double length = turns * std::hypot(2 * M_PI, pitch);
  TopoDS_Edge e = BRepBuilderAPI_MakeEdge(line, cyl, 0, length).Edge();
  BRepLib::BuildCurves3d(e, 1e-9, GeomAbs_C2, 14, 400);
  return e;
}

std::vector<std::pair<std::string, int>> face_types(const TopoDS_Shape& s) {
  static const std::map<GeomAbs_SurfaceType, std::string> names = {{GeomAbs_Plane, "plane"},
                                                                   {GeomAbs_Cylinder, "cylinder"},
                                                                   {GeomAbs_Cone, "cone"},
                                                                   {GeomAbs_Sphere, "sphere"},
                                                                   {GeomAbs_Torus, "torus"},
                                                                   {GeomAbs_SurfaceOfRevolution, "revolution"},
                                                                   {GeomAbs_SurfaceOfExtrusion, "extrusion"},
                                                                   {GeomAbs_BSplineSurface, "bspline"},
                                                                   {GeomAbs_BezierSurface, "bezier"},
                                                                   {GeomAbs_OffsetSurface, "offset"}};
  std::map<std::string, int> count;
  for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next()) {
    const auto it = names.find(BRepAdaptor_Surface(TopoDS::Face(ex.Current())).GetType());
    ++count[it == names.end() ? "other" : it->second];
  }
  return {count.begin(), count.end()};
}

void write_shape(const TopoDS_Shape& shape, const std::string& path, const std::string& unit) {
  Message::DefaultMessenger()->ChangePrinters().Clear();
  const std::string ext = path.substr(path.rfind('.') + 1);
  const bool iges = ext == "igs" || ext == "iges";
  if (iges) {
    IGESControl_Controller::Init();
    IGESControl_Writer w(unit.c_str(), 1);  // 1: B-rep faces (entity 186 and its kin), not trimmed surfaces
    if (!w.AddShape(shape)) throw std::runtime_error("IGES writer refused the shape");
    w.ComputeModel();
    if (!w.Write(path.c_str())) throw std::runtime_error("IGES writer could not write " + path);
    return;
  }
  // The coordinates are given in `unit` (xstep.cascade.unit) and the file says so (write.step.unit);
  // the parameters exist once the controller is initialised.
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("xstep.cascade.unit", unit.c_str());
  Interface_Static::SetCVal("write.step.unit", unit.c_str());
  STEPControl_Writer w;
  const IFSelect_ReturnStatus t = w.Transfer(shape, STEPControl_AsIs);
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  if (t != IFSelect_RetDone) throw std::runtime_error("STEP writer refused the shape");
  if (w.Write(path.c_str()) != IFSelect_RetDone) throw std::runtime_error("STEP writer could not write " + path);
}

TopoDS_Shape build(const std::string& name, Truth& truth) {
  const Vec3 z = Vec3::UnitZ(), o = Vec3::Zero();
  auto revolute = [&](double radius) {
    truth.pair = LowerPair::revolute, truth.axis_point = placed_point(o), truth.axis_direction = placed_direction(z), truth.radius = radius;
  };
  if (name == "box") {
    truth.pair = LowerPair::none;
    return BRepPrimAPI_MakeBox(10, 20, 30).Shape();
  }
  if (name == "cylinder") {
    revolute(5);
    return BRepPrimAPI_MakeCylinder(5, 20).Shape();
  }
  if (name == "cone") {
    revolute(6);
    return BRepPrimAPI_MakeCone(6, 2, 10).Shape();
  }
  if (name == "sphere") {
    truth.pair = LowerPair::spherical, truth.center = placed_point(o), truth.radius = 7;
    return BRepPrimAPI_MakeSphere(7).Shape();
  }
  if (name == "torus") {
    revolute(10);
    return BRepPrimAPI_MakeTorus(10, 3).Shape();
  }
  if (name == "revolved_spline") {
    // A spline profile in the xz half-plane, closed to the axis by two radial lines, revolved.
    Handle(TColgp_HArray1OfPnt) pts = new TColgp_HArray1OfPnt(1, 5);
    const double xz[5][2] = {{3, 0}, {5, 2}, {4, 5}, {6, 8}, {3, 10}};
    for (int i = 0; i < 5; ++i) pts->SetValue(i + 1, gp_Pnt(xz[i][0], 0, xz[i][1]));
    GeomAPI_Interpolate interp(pts, false, 1e-9);
    interp.Perform();
    BRepBuilderAPI_MakeWire wire(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(3, 0, 0)).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(interp.Curve()).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(gp_Pnt(3, 0, 10), gp_Pnt(0, 0, 10)).Edge());
    revolute(0);
    return BRepPrimAPI_MakeRevol(wire.Wire(), gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))).Shape();
  }
  if (name == "extruded_spline") {
    // A closed (periodic) spline profile in the xy plane, extruded 15 along z; no caps.
    Handle(TColgp_HArray1OfPnt) pts = new TColgp_HArray1OfPnt(1, 6);
    const double xy[6][2] = {{5, 0}, {3, 4}, {-2, 3}, {-4, 0}, {-2, -4}, {3, -3}};
    for (int i = 0; i < 6; ++i) pts->SetValue(i + 1, gp_Pnt(xy[i][0], xy[i][1], 0));
    GeomAPI_Interpolate interp(pts, true, 1e-9);
    interp.Perform();
    const TopoDS_Wire w = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(interp.Curve()).Edge()).Wire();
    truth.pair = LowerPair::prismatic, truth.direction = placed_direction(z);
    return BRepPrimAPI_MakePrism(w, gp_Vec(0, 0, 15)).Shape();
  }
  if (name == "filleted_block" || name == "chamfered_block") {
    truth.pair = LowerPair::none;
    const TopoDS_Shape box = BRepPrimAPI_MakeBox(20, 20, 10).Shape();
    TopTools_IndexedMapOfShape edges;
    TopExp::MapShapes(box, TopAbs_EDGE, edges);
    if (name == "filleted_block") {
      BRepFilletAPI_MakeFillet f(box);
      for (int i = 1; i <= edges.Extent(); ++i) f.Add(2, TopoDS::Edge(edges(i)));
      return f.Shape();
    }
    BRepFilletAPI_MakeChamfer c(box);
    for (int i = 1; i <= edges.Extent(); ++i) c.Add(1.5, TopoDS::Edge(edges(i)));
    return c.Shape();
  }
  if (name == "bracket") {
    // An L-bracket: a base 60 × 40 × 8 and an upright 8 × 40 × 50, the inner corner filleted
    // (radius 5), two holes of radius 4 through the base and one through the upright.
    truth.pair = LowerPair::none;
    TopoDS_Shape l = BRepAlgoAPI_Fuse(BRepPrimAPI_MakeBox(60, 40, 8).Shape(), BRepPrimAPI_MakeBox(8, 40, 50).Shape()).Shape();
    BRepFilletAPI_MakeFillet fillet(l);
    for (TopExp_Explorer ex(l, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
      const gp_Pnt a = BRep_Tool::Pnt(TopExp::FirstVertex(e)), b = BRep_Tool::Pnt(TopExp::LastVertex(e));
      if (std::abs(a.X() - 8) < 1e-9 && std::abs(b.X() - 8) < 1e-9 && std::abs(a.Z() - 8) < 1e-9 && std::abs(b.Z() - 8) < 1e-9) fillet.Add(5, e);
    }
    l = fillet.Shape();
    for (const auto& [x, y] : {std::pair{30.0, 12.0}, std::pair{48.0, 28.0}})
      l = BRepAlgoAPI_Cut(l, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1)), 4, 10).Shape()).Shape();
    return BRepAlgoAPI_Cut(l, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-1, 20, 32), gp_Dir(1, 0, 0)), 4, 10).Shape()).Shape();
  }
  if (name == "stepped_shaft") {
    // Radii 10, 14 and 8 over lengths 30, 20 and 40 about z, its ends chamfered by 1: planes,
    // cylinders and cones, revolved from one profile.
    revolute(10);
    const double rz[][2] = {{0, 0}, {9, 0}, {10, 1}, {10, 30}, {14, 30}, {14, 50}, {8, 50}, {8, 89}, {7, 90}, {0, 90}};
    BRepBuilderAPI_MakePolygon profile;
    for (const auto& p : rz) profile.Add(gp_Pnt(p[0], 0, p[1]));
    profile.Close();
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(profile.Wire(), true).Face();
    return BRepPrimAPI_MakeRevol(face, gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))).Shape();
  }
  if (name == "thread") {
    // The flank of a thread: lines joining the points of two helices of pitch 2 (radii 5 and 6.5,
    // the outer 0.6 higher) at one angle, over 4 turns: a ruled screw surface.
    truth.pair = LowerPair::helical, truth.axis_point = placed_point(o), truth.axis_direction = placed_direction(z), truth.pitch = 2;
    return BRepFill::Face(helix(5, 2, 0, 4), helix(6.5, 2, 0.6, 4));
  }
  throw std::invalid_argument("no CAD solid named '" + name + "'");
}

}  // namespace

const std::vector<std::string>& names() {
  static const std::vector<std::string> n = {
      "box",    "cylinder", "cone",         "sphere", "torus", "revolved_spline", "extruded_spline", "filleted_block", "chamfered_block",
      "thread", "bracket",  "stepped_shaft"};
  return n;
}

Eigen::Matrix4d placement() {
  const gp_Trsf t = placement_trsf();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = t.Value(r + 1, c + 1);
  return m;
}

Solid write(const std::string& name, const std::string& path, const std::string& unit) {
  Solid s;
  s.name = name;
  const TopoDS_Shape shape = placed(build(name, s.truth));
  s.face_types = face_types(shape);
  write_shape(shape, path, unit);
  return s;
}

int write_toothed_prism(const std::string& path, int teeth) {
  BRepBuilderAPI_MakePolygon polygon;
  for (int k = 0; k < teeth; ++k)
    for (int c = 0; c < 4; ++c) {
      // Corners of tooth k: inner, outer, outer, inner, a quarter of the pitch angle apart.
      const double a = 2 * M_PI * (k + 0.25 * c) / teeth, r = (c == 1 || c == 2) ? 50 : 45;
      polygon.Add(gp_Pnt(r * std::cos(a), r * std::sin(a), 0));
    }
  polygon.Close();
  const TopoDS_Face base = BRepBuilderAPI_MakeFace(polygon.Wire(), true).Face();
  const TopoDS_Shape prism = placed(BRepPrimAPI_MakePrism(base, gp_Vec(0, 0, 10)).Shape());
  write_shape(prism, path, "MM");
  int faces = 0;
  for (TopExp_Explorer ex(prism, TopAbs_FACE); ex.More(); ex.Next()) ++faces;
  return faces;
}

std::vector<std::pair<std::string, Eigen::Matrix4d>> write_assembly(const std::string& path) {
  Message::DefaultMessenger()->ChangePrinters().Clear();
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  const Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label plate = tool->AddShape(BRepPrimAPI_MakeBox(40, 30, 5).Shape(), false);
  const TDF_Label pin = tool->AddShape(BRepPrimAPI_MakeCylinder(2, 12).Shape(), false);
  TDataStd_Name::Set(plate, "plate");
  TDataStd_Name::Set(pin, "pin");
  const TDF_Label assembly = tool->NewShape();
  TDataStd_Name::Set(assembly, "fixture");
  std::vector<std::pair<std::string, Eigen::Matrix4d>> out;
  auto add = [&](const TDF_Label& part, const std::string& name, const gp_Trsf& t) {
    const TDF_Label c = tool->AddComponent(assembly, part, TopLoc_Location(t));
    TDataStd_Name::Set(c, name.c_str());
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) m(r, k) = t.Value(r + 1, k + 1);
    out.emplace_back(name, m);
  };
  gp_Trsf at_plate;
  at_plate.SetTranslation(gp_Vec(1, 2, 3));
  gp_Trsf pin1, pin2;
  pin1.SetTranslation(gp_Vec(10, 10, 8));
  pin2.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 0.5);
  pin2.SetTranslationPart(gp_Vec(30, 20, 8));
  add(plate, "plate", at_plate);
  add(pin, "pin 1", pin1);
  add(pin, "pin 2", pin2);
  tool->UpdateAssemblies();
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  Interface_Static::SetCVal("write.step.unit", "MM");
  STEPCAFControl_Writer w;
  w.SetNameMode(true);
  if (!w.Transfer(doc, STEPControl_AsIs)) throw std::runtime_error("STEP writer refused the assembly");
  if (w.Write(path.c_str()) != IFSelect_RetDone) throw std::runtime_error("STEP writer could not write " + path);
  return out;
}

}  // namespace reuleaux::shapes::cad
