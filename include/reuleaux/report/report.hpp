// Stage 6 of the pipeline, the report: the JSON object of schema reuleaux/analysis-1 and the
// readable text of `reuleaux analyze`, from a pipeline result.
#pragma once

#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/visibility/visibility.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace reuleaux::report {

/// The result as one JSON object (schema reuleaux/analysis-1), with the options it ran with
/// (r.options).
nlohmann::json to_json(const pipeline::Result& r);
std::string to_text(const pipeline::Result& r);

/// Writes the patch id of every element of a segmented result: one id per line for a mesh (its
/// faces in the order analysed), "x y z id" per line for a cloud (its points as analysed), after
/// '#' comment lines that say which. Returns an error line, empty on success.
std::string write_patch_labels(const std::string& path, const pipeline::Result& r);
/// The part with one colour per patch, for MeshLab and CloudCompare: `.ply` (binary; a mesh's
/// faces, or a cloud's points, each with red, green, blue and an int `patch`, −1 for none) or
/// `.obj` (a group and a material per patch, the colours in OUT.mtl beside it). Returns "" or the
/// one-line reason it could not be written.
std::string write_patch_mesh(const std::string& path, const pipeline::Result& r);
/// The joints between parts (schema reuleaux/joints-1): `parts` [{file, node}], `joints`
/// [{parts: [parent, child], class (a lower pair or "rigid"), dof, the pair's parameters under the
/// analysis names, twists, contact_area, range {min, max} (null ends unbounded; absent for
/// multi-dof joints and open parts), margin}].
nlohmann::json joints_json(const std::vector<pipeline::Part>& parts, const std::vector<assembly::JointFound>& joints);
std::string joints_text(const std::vector<pipeline::Part>& parts, const std::vector<assembly::JointFound>& joints);

/// What views of a part show (schema reuleaux/visibility-1): `views` [{`eye`, `target`, `fov_deg`,
/// `visible_area`, `visible_area_fraction`, the analysis fields of reuleaux/analysis-1 for the visible
/// surface (`spectrum`, `symmetry`, `invisible_motions`, `weak_motions`, `check`, …), and `registration`
/// {`verdict`, `threshold`, `degenerate_motions`}}], `combined` (the same fields, with `eyes`), and
/// `plan` {`eyes`, `smallest`, `all_candidates`, `whole_surface`, `unrevealable`, `combined`} when asked.
nlohmann::json visibility_json(const pipeline::Part& part, const visibility::VisibilityReport& v, const visibility::VisibilityRequest& request);
std::string visibility_text(const pipeline::Part& part, const visibility::VisibilityReport& v, const visibility::VisibilityRequest& request);

/// `folder`/<file name><suffix>, the folder made when missing: a file's patch labels, or with another suffix its patch mesh.
std::string labels_path(const std::string& folder, const std::string& file, const std::string& suffix = ".labels.txt");

}  // namespace reuleaux::report
