#include "args.hpp"

#include <cmath>

#include <reuleaux/io/cad.hpp>
#include <reuleaux/util/text.hpp>

#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

namespace reuleaux::cli {

std::string with_flags(std::string message) {
  // The options' fields, as the library's messages name them, and the flags that set them.
  return util::replaced(std::move(message), {{"option max_elements", "--max-elements"},
                                             {"option max_file_bytes", "--max-bytes"},
                                             {"option normals", "--normals"},
                                             {"option contacts", "--contacts"},
                                             {"option excluded_faces", "--exclude-faces"},
                                             {"option tip", "--tip"},
                                             {"option contact_distance", "--contact-distance"},
                                             {"option patches", "--patches"},
                                             {"option candidates", "--candidates"},
                                             {"option plan", "--plan"},
                                             {"option edge_clearance", "--edge-clearance"}});
}

std::vector<double> numbers(const std::string& s, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() && item.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    }
  }
  return v;
}

void add_pipeline_options(CLI::App* app, pipeline::PipelineOptions& o, bool patches) {
  app->add_option("--tolerance", o.analysis.classify.tolerance,
                  "A motion whose noise-corrected RMS angle sqrt(λ) between velocity and tangent plane is below this "
                  "is a symmetry, in radians")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1.0));
  const std::map<std::string, pipeline::NormalMode> modes(pipeline::normal_modes().begin(), pipeline::normal_modes().end());
  app->add_option("--normals", o.load.normals,
                  "auto | face | smooth (meshes) | given | estimate (point clouds). auto: crease-aware smooth "
                  "normals for meshes, the file's normals for clouds that have them, else estimated")
      ->transform(CLI::CheckedTransformer(modes))
      ->default_str("auto");
  app->add_option("--crease-angle", o.load.crease_angle_deg,
                  "Smooth mesh normals are not averaged across edges whose faces meet at more than this, in degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  app->add_option("--neighbours", o.load.estimation.neighbours,
                  "Neighbours per normal estimate for point clouds; 0 chooses from the cloud's density and noise")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  const std::map<std::string, pipeline::Sensor> sensors(pipeline::sensors().begin(), pipeline::sensors().end());
  app->add_option(
         "--sensor", o.load.sensor,
         "What made a point cloud, for the noise of its estimated normals. auto: a depth camera when the file says so "
         "(an organised PCD, WIDTH x HEIGHT, or a VIEWPOINT away from the origin), else independent noise. depth: a depth camera (at --viewpoint, "
         "the file's or the origin), whose error is correlated between neighbours and is measured on the cloud's flat "
         "regions. independent: the model of independent position noise (laser scans, samples of CAD parts)")
      ->transform(CLI::CheckedTransformer(sensors))
      ->default_str("auto");
  app->add_option_function<std::vector<double>>(
         "--viewpoint",
         [&o](const std::vector<double>& v) {
           if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
             throw CLI::ValidationError("--viewpoint", "give the depth camera's position as three numbers X,Y,Z");
           o.load.estimation.viewpoint = Eigen::Vector3d(v[0], v[1], v[2]);  // a given viewpoint is a depth camera's (load_part)
         },
         "Where the depth camera stood, X,Y,Z in the cloud's units (point clouds; implies --sensor depth)")
      ->delimiter(',')
      ->expected(3);
  app->add_flag_callback(
      "--no-check", [&o] { o.analysis.check.enabled = false; }, "Skip the finite-motion check of claimed symmetries");
  if (patches) add_patch_options(app, o);
  add_cad_options(app, o.load);
  app->add_option("--max-elements", o.load.limits.max_elements, "Refuse files that declare more vertices, faces or points than this")
      ->capture_default_str();
  app->add_option("--max-bytes", o.load.limits.max_file_bytes, "Refuse files larger than this many bytes")->capture_default_str();
}

void add_cad_options(CLI::App* app, pipeline::PartOptions& o) {
  app->add_option("--deflection", o.deflection,
                  "STEP and IGES: chord deflection of the tessellation used for display, grasps and distances, in output units "
                  "(0: 0.1 % of the model's diagonal); the analysis samples the exact faces")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option_function<std::string>(
         "--unit",
         [&o](const std::string& name) {
           o.unit_in_metres = io::length_unit(name);
           if (!o.unit_in_metres) throw CLI::ValidationError("--unit", "'" + name + "' is not one of mm, cm, m, in, ft, um");
         },
         "Output length unit: mm, cm, m, in, ft or um. Files that state their unit (STEP, IGES, 3MF, glTF, COLLADA) are converted; "
         "others are taken to be in it. Default: the file's own")
      ->type_name("UNIT");
}

void add_patch_options(CLI::App* app, pipeline::PipelineOptions& o) {
  app->add_flag("--patches", o.patches,
                "Also segment the surface into patches, each with its own symmetry (plane, cylinder, cone, torus, "
                "thread flank…), and group them into features (coaxial, coplanar, thread, prism, circular pattern)");
  app->add_option("--min-patch-area", o.patch.min_area_fraction,
                  "With --patches: patches smaller than this fraction of the area are folded into a neighbour (a depth "
                  "camera's patch lying on its plane within the measured noise: half of it)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
}

void add_group_options(CLI::App* app, pipeline::PipelineOptions& o, bool optional) {
  if (optional)
    app->add_flag_callback(
        "--no-group", [&o] { o.group = false; },
        "Skip the search for the symmetry group up to details (continuous and discrete symmetries, each with its deviation)");
  app->add_option("--max-deviation", o.group_options.max_deviation,
                  "A symmetry holds up to details when 99 % of the surface moves back onto the surface within this fraction of the "
                  "part's diameter (largest distance between two vertices or points)")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
}

}  // namespace reuleaux::cli
