// The compiled half of the Python package `reuleaux` (python/reuleaux/__init__.py is the other):
// numpy arrays in and out, the pipeline's results as the JSON text that `reuleaux analyze --json`
// prints (the package parses it, so the dict is the CLI's object exactly). The GIL is released
// while C++ works; errors are raised as Python exceptions carrying the CLI's messages.
#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/io/cad.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/chain.hpp>
#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/se3.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/report/grasp_report.hpp>
#include <reuleaux/report/group_report.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/util/text.hpp>
#include <reuleaux/visibility/visibility.hpp>

#include <cstring>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

namespace py = pybind11;
using namespace reuleaux;

namespace {

using Rows3 = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Any = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// An (N, 3) array of finite numbers as the 3 × N columns the library takes (one copy: numpy's
/// row-major N × 3 is exactly Eigen's column-major 3 × N, so the copy is a memcpy).
Eigen::Matrix3Xd columns(const Rows3& a, const char* what, bool allow_empty = false) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected an array of shape (N, 3), got one of " + std::to_string(a.ndim()) + " dimensions" +
                          (a.ndim() == 2 ? " and shape (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")" : std::string()));
  if (a.shape(0) == 0 && !allow_empty) throw py::value_error(std::string(what) + ": the array is empty");
  Eigen::Matrix3Xd m = Eigen::Map<const Eigen::Matrix3Xd>(a.data(), 3, a.shape(0));
  for (Eigen::Index i = 0; i < m.cols(); ++i)
    if (!m.col(i).allFinite()) throw py::value_error(std::string(what) + ": row " + std::to_string(i) + " is not finite (NaN or infinity)");
  return m;
}

/// Validates a fixed-size array argument, so that a wrong shape says which argument.
template <int R, int C>
Eigen::Matrix<double, R, C> fixed(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* what) {
  const bool vector = C == 1;
  const bool ok = vector ? (a.ndim() == 1 && a.shape(0) == R) : (a.ndim() == 2 && a.shape(0) == R && a.shape(1) == C);
  if (!ok)
    throw py::value_error(std::string(what) + ": expected shape " +
                          (vector ? "(" + std::to_string(R) + ",)" : "(" + std::to_string(R) + ", " + std::to_string(C) + ")"));
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = a.data()[r * C + c];
  if (!m.allFinite()) throw py::value_error(std::string(what) + ": not finite (NaN or infinity)");
  return m;
}

/// A rotation matrix argument: orthonormal to 1e-6 with determinant +1, else ValueError saying
/// how far it is (a scaled or sheared matrix has no logarithm in SO(3), and would give nonsense).
Eigen::Matrix3d rotation(const Eigen::Matrix3d& R, const char* what) {
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || R.determinant() < 0)
    throw py::value_error(std::string(what) + ": not a rotation (|RᵀR − I| = " + report::fmt("%.3g", off) +
                          ", det R = " + report::fmt("%.3g", R.determinant()) + "); expected an orthonormal matrix with determinant +1");
  return R;
}

/// A rigid transform argument, (4, 4): a rotation block (as `rotation` checks) and last row (0, 0, 0, 1).
SE3<double> pose(const Any& a, const char* what) {
  const Eigen::Matrix4d T = fixed<4, 4>(a, what);
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    throw py::value_error(std::string(what) + ": the last row of a rigid transform is (0, 0, 0, 1)");
  rotation(T.topLeftCorner<3, 3>(), what);
  return SE3<double>(T);
}

/// A mesh from (V, 3) vertices and (F, 3) vertex indices, each index checked.
TriangleMesh mesh_from(const Rows3& vertices, const py::array_t<long long, py::array::c_style | py::array::forcecast>& faces) {
  TriangleMesh mesh;
  mesh.vertices = columns(vertices, "vertices");
  if (faces.ndim() != 2 || faces.shape(1) != 3 || faces.shape(0) == 0)
    throw py::value_error("faces: expected a non-empty integer array of shape (F, 3)");
  mesh.faces.resize(3, faces.shape(0));
  for (py::ssize_t f = 0; f < faces.shape(0); ++f)
    for (int k = 0; k < 3; ++k) {
      const long long v = faces.at(f, k);
      if (v < 0 || v >= mesh.vertices.cols())
        throw py::value_error("faces: row " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", which does not exist (" +
                              std::to_string(mesh.vertices.cols()) + " vertices)");
      mesh.faces(k, Eigen::Index(f)) = int(v);
    }
  return mesh;
}

/// A part as Python gives it: a file path (str or os.PathLike), a (vertices, faces) pair, or an
/// (N, 3) array of points. Converted with the GIL held; loaded by `load` or `run` without it.
struct PartSpec {
  std::string path;
  std::optional<TriangleMesh> mesh;
  std::optional<Eigen::Matrix3Xd> points;
};

PartSpec part_spec(const py::handle& part, const std::string& what = "part") {
  PartSpec s;
  if (py::isinstance<py::str>(part) || py::hasattr(part, "__fspath__")) {
    s.path = py::str(py::module_::import("os").attr("fspath")(part));
  } else if (py::isinstance<py::tuple>(part) && py::len(part) == 2) {
    const py::tuple t = part.cast<py::tuple>();
    s.mesh = mesh_from(t[0].cast<Rows3>(), t[1].cast<py::array_t<long long, py::array::c_style | py::array::forcecast>>());
  } else if (py::isinstance<py::array>(part)) {
    s.points = columns(part.cast<Rows3>(), what.c_str());
  } else {
    throw py::type_error(what + ": expected a file path, a (vertices, faces) pair or an (N, 3) array of points, got " +
                         std::string(py::str(py::type::of(part).attr("__name__"))));
  }
  return s;
}

/// The part loaded and prepared as a file is (no GIL needed).
pipeline::Part load(PartSpec s, const pipeline::PartOptions& o) {
  if (s.mesh) return pipeline::mesh_part(std::move(*s.mesh), o, "mesh");
  if (s.points) return pipeline::cloud_part(std::move(*s.points), {}, o, "points");
  return pipeline::load_part(s.path, o);
}

/// The pipeline on the part (no GIL needed); a failure is std::runtime_error with its message.
pipeline::Result run(PartSpec s, const pipeline::PipelineOptions& o) {
  pipeline::Result r = s.path.empty() ? pipeline::run_pipeline(load(std::move(s), o.load), o) : pipeline::run_pipeline(s.path, o);
  if (!r.ok()) throw std::runtime_error(r.error);
  return r;
}

/// Boxes no finger may touch: one (x0, y0, z0, x1, y1, z1) or a sequence of them, file units.
std::vector<Eigen::AlignedBox3d> boxes(const py::handle& arg) {
  const Any a = arg.cast<Any>();
  if (!((a.ndim() == 1 && a.shape(0) == 6) || (a.ndim() == 2 && a.shape(1) == 6)))
    throw py::value_error("exclude_box: expected (x0, y0, z0, x1, y1, z1) or a list of them");
  std::vector<Eigen::AlignedBox3d> out;
  for (py::ssize_t i = 0; i < (a.ndim() == 1 ? 1 : a.shape(0)); ++i) {
    const double* x = a.data() + 6 * i;
    if (!std::all_of(x, x + 6, [](double v) { return std::isfinite(v); })) throw py::value_error("exclude_box: not finite");
    out.emplace_back(Eigen::Vector3d(x[0], x[1], x[2]).cwiseMin(Eigen::Vector3d(x[3], x[4], x[5])),
                     Eigen::Vector3d(x[0], x[1], x[2]).cwiseMax(Eigen::Vector3d(x[3], x[4], x[5])));
  }
  return out;
}

/// Contacts to rate: a (K, 6) array of rows (x, y, z, nx, ny, nz), each normal pointing into the part.
std::vector<Contact> contacts(const py::handle& arg) {
  const Any a = arg.cast<Any>();
  if (a.ndim() != 2 || a.shape(1) != 6 || a.shape(0) == 0)
    throw py::value_error("contacts: expected an array of shape (K, 6): x, y, z, nx, ny, nz per finger");
  std::vector<Contact> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> row(a.data() + 6 * i);
    if (!row.allFinite() || !(row.tail<3>().norm() > 0))
      throw py::value_error("contacts: row " + std::to_string(i) + " is not finite or has a zero normal");
    Contact c;
    c.point = row.head<3>(), c.normal = row.tail<3>().normalized();
    out.push_back(c);
  }
  return out;
}

/// A camera: its eye (3 numbers, looking at `target` or the part's centroid) or its eye and
/// orientation (7: x, y, z, qw, qx, qy, qz, looking along its +z).
visibility::Camera camera(const py::handle& view, const std::optional<Eigen::Vector3d>& target, double fov, const std::string& what) {
  const Any a = view.cast<Any>();
  if (a.ndim() != 1 || (a.shape(0) != 3 && a.shape(0) != 7)) throw py::value_error(what + ": expected (x, y, z) or (x, y, z, qw, qx, qy, qz)");
  visibility::Camera c;
  c.eye = Eigen::Vector3d(a.data()[0], a.data()[1], a.data()[2]);
  if (!c.eye.allFinite()) throw py::value_error(what + ": not a finite point");
  if (a.shape(0) == 7) {
    const Eigen::Quaterniond q(a.data()[3], a.data()[4], a.data()[5], a.data()[6]);
    if (!(q.norm() > 1e-12) || !std::isfinite(q.norm())) throw py::value_error(what + ": the quaternion is zero or not finite");
    c.orientation = q.normalized();
  }
  if (!(fov >= 0)) throw py::value_error("fov: expected the cone of view's full angle in degrees (0: the half-space in front)");
  c.fov_deg = fov, c.target = target;
  return c;
}

/// Runs `work` (returning text) without the GIL; a C++ exception becomes RuntimeError with its
/// message once the GIL is back.
///
/// The library names an option by its field ("(option max_file_bytes)"); Python users read the
/// keyword argument that sets it ("(argument max_bytes)").
std::string python_words(std::string message) {
  return util::replaced(std::move(message), {{"option max_elements", "argument max_elements"},
                                             {"option max_file_bytes", "argument max_bytes"},
                                             {"option normals", "argument normals"},
                                             {"option excluded_faces", "argument exclude_faces"},
                                             {"option candidates", "argument candidates"},
                                             {"option patches", "argument patches"}});
}

template <class Work>
std::string without_gil(Work&& work) {
  std::string out, error;
  {
    py::gil_scoped_release unlocked;
    try {
      out = work();
    } catch (const std::exception& e) {
      error = python_words(e.what());
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
  return out;
}

/// The value named `name` in `named` (pairs of name and value, as the CLI's choices are listed);
/// ValueError naming the argument and the choices otherwise.
template <class T>
T by_name(const std::vector<std::pair<std::string, T>>& named, const std::string& name, const char* argument) {
  std::string choices;
  for (std::size_t i = 0; i < named.size(); ++i) {
    if (named[i].first == name) return named[i].second;
    choices += (i == 0 ? "'" : i + 1 == named.size() ? " or '" : ", '") + named[i].first + "'";
  }
  throw py::value_error(std::string(argument) + ": expected " + choices + ", got '" + name + "'");
}

/// The CLI's options from keyword arguments with the CLI's names (--crease-angle → crease_angle);
/// `group`: the symmetry group is searched unless no_group (as `reuleaux analyze` does).
pipeline::PipelineOptions options_from(const py::dict& kw, bool group = false) {
  pipeline::PipelineOptions o;
  o.group = group;
  for (const auto& item : kw) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    if (key == "tolerance")
      o.analysis.classify.tolerance = v.cast<double>();
    else if (key == "crease_angle")
      o.load.crease_angle_deg = v.cast<double>();
    else if (key == "neighbours")
      o.load.estimation.neighbours = v.cast<int>();
    else if (key == "no_check")
      o.analysis.check.enabled = !v.cast<bool>();
    else if (key == "patches")
      o.patches = v.cast<bool>();
    else if (key == "no_group")
      o.group = !v.cast<bool>();
    else if (key == "max_deviation")
      o.group_options.max_deviation = v.cast<double>();
    else if (key == "min_patch_area")
      o.patch.min_area_fraction = v.cast<double>();
    else if (key == "max_elements")
      o.load.limits.max_elements = v.cast<std::size_t>();
    else if (key == "max_bytes")
      o.load.limits.max_file_bytes = v.cast<std::size_t>();
    else if (key == "deflection")
      o.load.deflection = v.cast<double>();
    else if (key == "unit") {
      const std::string u = v.cast<std::string>();
      o.load.unit_in_metres = io::length_unit(u);
      if (!o.load.unit_in_metres) throw py::value_error("unit: expected 'mm', 'cm', 'm', 'in', 'ft' or 'um', got '" + u + "'");
    } else if (key == "normals") {
      o.load.normals = by_name(pipeline::normal_modes(), v.cast<std::string>(), "normals");
    } else if (key == "sensor") {
      o.load.sensor = by_name(pipeline::sensors(), v.cast<std::string>(), "sensor");
    } else if (key == "viewpoint") {
      const auto xyz = v.cast<std::vector<double>>();
      if (xyz.size() != 3 || !std::all_of(xyz.begin(), xyz.end(), [](double x) { return std::isfinite(x); }))
        throw py::value_error("viewpoint: expected the depth camera's position as three finite numbers (x, y, z)");
      o.load.estimation.viewpoint = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);  // a given viewpoint is a depth camera's (load_part)
    } else {
      throw py::type_error("unexpected option '" + key +
                           "' (options: tolerance, normals, crease_angle, neighbours, no_check, patches, "
                           "min_patch_area, no_group, max_deviation, max_elements, max_bytes, deflection, unit, sensor, viewpoint)");
    }
  }
  if (!(o.analysis.classify.tolerance > 0 && o.analysis.classify.tolerance <= 1)) throw py::value_error("tolerance: expected a value in (0, 1] rad");
  if (!(o.load.crease_angle_deg >= 0 && o.load.crease_angle_deg <= 180)) throw py::value_error("crease_angle: expected degrees in [0, 180]");
  if (o.load.estimation.neighbours < 0) throw py::value_error("neighbours: expected 0 (automatic) or more");
  if (!(o.load.deflection >= 0)) throw py::value_error("deflection: expected 0 (automatic) or a positive length");
  // The program's ranges (src/cli/args.cpp), said with the Python names.
  if (!(o.patch.min_area_fraction >= 0 && o.patch.min_area_fraction <= 0.5))
    throw py::value_error("min_patch_area: expected a fraction of the area in [0, 0.5]");
  if (!(o.group_options.max_deviation >= 1e-6 && o.group_options.max_deviation <= 0.5))
    throw py::value_error("max_deviation: expected a fraction of the diameter in [1e-6, 0.5]");
  return o;
}

/// The JSON line of the pipeline's result on the part `make` builds, without the GIL; a failure
/// is RuntimeError with its message.
template <class Make>
std::string analysed(Make&& make) {
  return without_gil([&] {
    const pipeline::Result r = make();
    if (!r.ok()) throw std::runtime_error(r.error);
    return report::json_line(report::to_json(r));
  });
}

py::array_t<double> matrix_out(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto v = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v(r, c) = m(r, c);
  return a;
}

py::array_t<double> vector_out(const Eigen::VectorXd& x) {
  py::array_t<double> a(x.size());
  std::copy(x.data(), x.data() + x.size(), a.mutable_data());
  return a;
}

/// One value per joint of the chain, in order.
template <class F>
auto per_joint(const Chain& c, F f) {
  std::vector<decltype(f(c.joints.front()))> out;
  for (const Joint& j : c.joints) out.push_back(f(j));
  return out;
}

/// Joint values for `chain`: shape (dof,), finite.
Eigen::VectorXd joint_values(const Chain& chain, const Any& q, const char* what) {
  if (q.ndim() != 1 || q.shape(0) != py::ssize_t(chain.dof()))
    throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(chain.dof()) + ",)");
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(q.data(), q.shape(0));
  if (!x.allFinite()) throw py::value_error(std::string(what) + ": not finite");
  return x;
}

}  // namespace

PYBIND11_MODULE(_reuleaux, m) {
  m.doc() = "Compiled core of the reuleaux package; use `import reuleaux`.";
  m.attr("__version__") = REULEAUX_VERSION;

  // ---- Lie group core: twists are (ω, v), ω first ----
  m.def(
      "se3_exp", [](const Any& s) { return matrix_out(exp(Twist<double>(fixed<6, 1>(s, "s"))).matrix()); }, py::arg("s"));
  m.def(
      "se3_log", [](const Any& T) { return vector_out(log(pose(T, "T")).coeffs); }, py::arg("T"));
  m.def(
      "so3_exp", [](const Any& w) { return matrix_out(exp(Eigen::Vector3d(fixed<3, 1>(w, "w"))).R); }, py::arg("w"));
  m.def(
      "so3_log", [](const Any& R) { return vector_out(log(SO3<double>(rotation(fixed<3, 3>(R, "R"), "R")))); }, py::arg("R"));
  m.def(
      "adjoint", [](const Any& T) { return matrix_out(Ad(pose(T, "T"))); }, py::arg("T"));
  m.def(
      "dexp", [](const Any& s) { return matrix_out(dexp(Twist<double>(fixed<6, 1>(s, "s")))); }, py::arg("s"));
  m.def(
      "dexp_inverse", [](const Any& s) { return matrix_out(dexp_inverse(Twist<double>(fixed<6, 1>(s, "s")))); }, py::arg("s"));

  // ---- the pipeline: JSON text of schema reuleaux/analysis-1 ----
  m.def(
      "analyze_file",
      [](const std::string& path, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw, true);
        return analysed([&] { return pipeline::run_pipeline(path, o); });
      },
      py::arg("path"), py::arg("options"));
  m.def(
      "analyze_points",
      [](const Rows3& points, const py::object& normals, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw, true);
        Eigen::Matrix3Xd p = columns(points, "points"), n;
        if (!normals.is_none()) {
          n = columns(normals.cast<Rows3>(), "normals");
          if (n.cols() != p.cols())
            throw py::value_error("normals: " + std::to_string(n.cols()) + " rows for " + std::to_string(p.cols()) + " points");
        }
        return analysed([&] { return pipeline::run_pipeline(pipeline::cloud_part(std::move(p), std::move(n), o.load, "points"), o); });
      },
      py::arg("points"), py::arg("normals"), py::arg("options"));
  m.def(
      "analyze_mesh",
      [](const Rows3& vertices, const py::array_t<long long, py::array::c_style | py::array::forcecast>& faces, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw, true);
        TriangleMesh mesh = mesh_from(vertices, faces);
        return analysed([&] { return pipeline::run_pipeline(pipeline::mesh_part(std::move(mesh), o.load, "mesh"), o); });
      },
      py::arg("vertices"), py::arg("faces"), py::arg("options"));

  // ---- grasps and joints ----
  m.def(
      "grasp",
      [](const py::object& part, const py::dict& grasp_kw, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw);
        pipeline::GraspRequest q;
        for (const auto& item : grasp_kw) {
          const std::string key = py::str(item.first);
          if (key == "fingers")
            q.fingers = item.second.cast<int>();
          else if (key == "candidates")
            q.candidates = item.second.cast<int>();
          else if (key == "random_sets")
            q.random_sets = item.second.cast<int>();
          else if (key == "seed")
            q.seed = item.second.cast<unsigned>();
          else if (key == "min_distance")
            q.min_distance = item.second.cast<double>();
          else if (key == "edge_clearance")
            q.edge_clearance = item.second.cast<double>();
          else if (key == "torque_length")
            q.torque_length = item.second.cast<double>();
          else if (key == "refine")
            q.refine = item.second.cast<bool>();
          else if (key == "exclude_faces")
            q.excluded_faces = item.second.cast<std::vector<int>>();
          else if (key == "exclude_box")
            q.excluded_boxes = boxes(item.second);
          else if (key == "contacts")
            q.contacts = contacts(item.second);
          else
            throw py::type_error("unexpected grasp option '" + key + "' (grasp options: fingers, candidates, random_sets, seed, min_distance, " +
                                 "edge_clearance, torque_length, refine, exclude_faces, exclude_box, contacts)");
        }
        if (q.fingers < 7 || q.fingers > 12) throw py::value_error("fingers: expected 7 to 12 (7 is the least that holds a part without friction)");
        if (q.candidates < 1 || q.random_sets < 1) throw py::value_error("candidates and random_sets: expected at least 1");
        PartSpec spec = part_spec(part);
        return without_gil([&] {
          const pipeline::Result r = run(std::move(spec), o);
          return report::json_line(report::grasp_report(r, q, pipeline::grasp_part(r, q)).json);
        });
      },
      py::arg("part"), py::arg("grasp_options"), py::arg("options"));
  m.def(
      "joints",
      [](const py::sequence& items, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw);
        std::vector<PartSpec> specs;
        for (std::size_t i = 0; i < py::len(items); ++i) specs.push_back(part_spec(items[i], "parts[" + std::to_string(i) + "]"));
        return without_gil([&] {
          std::vector<pipeline::Part> parts;
          for (std::size_t i = 0; i < specs.size(); ++i) {
            if (specs[i].mesh) {
              parts.push_back(pipeline::mesh_part(std::move(*specs[i].mesh), o.load, "parts[" + std::to_string(i) + "]"));
            } else if (specs[i].points) {
              throw std::invalid_argument("parts[" + std::to_string(i) +
                                          "]: joints need meshes (a point cloud has no inside to test contact against)");
            } else {
              for (pipeline::Part& p : pipeline::load_parts(specs[i].path, o.load)) parts.push_back(std::move(p));
            }
          }
          parts = assembly::assembly_of(std::move(parts), o.load);
          return report::json_line(report::joints_json(parts, assembly::find_joints(parts, o.analysis.classify)));
        });
      },
      py::arg("parts"), py::arg("options"));
  m.def(
      "symmetries",
      [](const py::object& part, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw, true);
        PartSpec spec = part_spec(part);
        return without_gil([&] { return report::json_line(report::symmetries_json(run(std::move(spec), o))); });
      },
      py::arg("part"), py::arg("options"));
  m.def(
      "bop_info",
      [](const py::object& part, const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw, true);
        PartSpec spec = part_spec(part);
        return without_gil([&] { return report::json_line(report::bop_model_info(run(std::move(spec), o))); });
      },
      py::arg("part"), py::arg("options"));
  m.def(
      "visibility",
      [](const py::object& part, const py::sequence& views, const py::object& target, double fov, int plan, int candidates, double distance,
         const py::dict& kw) {
        const pipeline::PipelineOptions o = options_from(kw);
        visibility::VisibilityRequest req;
        std::optional<Eigen::Vector3d> look_at;
        if (!target.is_none()) look_at = Eigen::Vector3d(fixed<3, 1>(target.cast<Any>(), "target"));
        for (std::size_t i = 0; i < py::len(views); ++i) req.views.push_back(camera(views[i], look_at, fov, "views[" + std::to_string(i) + "]"));
        if (plan < 0) throw py::value_error("plan: expected 0 (no plan) or the number of views to choose");
        if (candidates < 1 || candidates > 2000) throw py::value_error("candidates: expected 1 to 2000 candidate eyes");
        if (!(distance >= 0)) throw py::value_error("distance: expected 0 (3 × the bounding radius) or a positive length");
        req.plan = plan, req.candidates = candidates, req.distance = distance;
        PartSpec spec = part_spec(part);
        return without_gil([&] {
          const pipeline::Part p = load(std::move(spec), o.load);
          if (p.kind == pipeline::PartKind::mesh && req.views.empty() && req.plan == 0)
            throw std::invalid_argument(p.path + ": give views (camera positions) or plan=N to say where the camera is");
          if (p.kind == pipeline::PartKind::points && (req.plan > 0 || !req.views.empty()))
            throw std::invalid_argument(p.path +
                                        ": a point cloud is already one view, its points what the scanner saw; views and plan apply to meshes");
          return report::json_line(report::visibility_json(p, visibility::analyze_views(p, req, o.analysis), req));
        });
      },
      py::arg("part"), py::arg("views"), py::arg("target"), py::arg("fov"), py::arg("plan"), py::arg("candidates"), py::arg("distance"),
      py::arg("options"));

  // For analysis/bench/bench_python.py: the same analysis as analyze_points, timed inside C++ (points
  // already converted), so that the per-call overhead of the binding can be measured beside it.
  m.def("_seconds_in_cpp", [](const Rows3& points, const Rows3& normals, int reps) {
    const pipeline::PipelineOptions o;
    const Eigen::Matrix3Xd p = columns(points, "points"), n = columns(normals, "normals");
    py::gil_scoped_release unlocked;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) report::json_line(report::to_json(pipeline::run_pipeline(pipeline::cloud_part(p, n, o.load, "points"), o)));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
  });

  // ---- serial chains ----
  py::class_<Chain>(m, "Chain")
      .def_static(
          "from_urdf",
          [](const std::string& path, const std::string& base, const std::string& tip) {
            py::gil_scoped_release unlocked;
            return parsers::read_robot(path, base, tip);
          },
          py::arg("path"), py::arg("base") = "", py::arg("tip") = "")
      .def_property_readonly("dof", [](const Chain& c) { return int(c.dof()); })
      .def_property_readonly("joint_names", [](const Chain& c) { return per_joint(c, [](const Joint& j) { return j.name; }); })
      .def_property_readonly("joint_types",
                             [](const Chain& c) { return per_joint(c, [](const Joint& j) { return std::string(to_string(j.type)); }); })
      .def_property_readonly("limits",
                             [](const Chain& c) {
                               Eigen::MatrixXd l(Eigen::Index(c.dof()), 2);
                               for (std::size_t i = 0; i < c.dof(); ++i) l.row(Eigen::Index(i)) << c.joints[i].lower, c.joints[i].upper;
                               return matrix_out(l);
                             })
      .def_property_readonly("screws",
                             [](const Chain& c) {
                               Eigen::MatrixXd s(Eigen::Index(c.dof()), 6);
                               for (std::size_t i = 0; i < c.dof(); ++i) s.row(Eigen::Index(i)) = c.joints[i].screw.coeffs.transpose();
                               return matrix_out(s);
                             })
      .def_property_readonly("home", [](const Chain& c) { return matrix_out(c.home.matrix()); })
      .def("__repr__",
           [](const Chain& c) {
             std::string joints;
             for (const Joint& j : c.joints) joints += (joints.empty() ? "" : ", ") + j.name + " (" + to_string(j.type) + ")";
             return "<reuleaux.Chain, " + std::to_string(c.dof()) + " joints: " + joints + ">";
           })
      .def(
          "fk", [](const Chain& c, const Any& q) { return matrix_out(forward_kinematics(c, joint_values(c, q, "q")).matrix()); }, py::arg("q"))
      .def(
          "jacobian", [](const Chain& c, const Any& q) { return matrix_out(jacobian_space(c, joint_values(c, q, "q"))); }, py::arg("q"))
      .def(
          "ik",
          [](const Chain& c, const Any& target, const py::object& seed, double tolerance, const std::string& method) {
            const SE3<double> goal = ::pose(target, "pose");
            Eigen::VectorXd q0 = middle_of_limits(c);
            if (!seed.is_none()) q0 = joint_values(c, seed.cast<Any>(), "seed");
            using Solver = IkResult (*)(const Chain&, const SE3<double>&, const Eigen::VectorXd&, const IkOptions&);
            const Solver solve = by_name<Solver>({{"newton", ik_newton}, {"ode", ik_screw_path}, {"ipopt", ik_ipopt}}, method, "method");
            IkOptions opt;
            opt.max_residual = tolerance;
            opt.table_on_failure = true;
            IkResult r;
            {
              py::gil_scoped_release unlocked;
              r = solve(c, goal, q0, opt);
            }
            py::dict out;
            out["q"] = vector_out(r.q), out["success"] = r.success, out["residual"] = r.residual, out["method"] = r.method;
            return out;
          },
          py::arg("pose"), py::arg("seed") = py::none(), py::arg("tolerance") = 1e-5, py::arg("method") = "newton");

  // The library's errors carry the CLI's messages; LoadError is a RuntimeError in Python.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}
