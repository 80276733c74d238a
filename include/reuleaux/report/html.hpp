// The HTML report: one self-contained page per part (a WebGL view of the part with its symmetry
// drawn in place, the motions played, the grasp's fingers, the spectrum and the text report) and
// an index page for a batch. three.js r111 is embedded (src/report/three/, MIT): the pages open
// from a file, offline, and fetch nothing.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/visibility/visibility.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::report {

/// What a page draws: the surface as it was analysed, cut down for display when it is large.
struct DisplayGeometry {
  Eigen::Matrix3Xf positions;  ///< mesh vertices, or cloud points
  Eigen::Matrix3Xi faces;      ///< empty for a cloud
  Eigen::Matrix3Xf normals;    ///< cloud: one per point (colouring by resistance needs them); meshes: empty
  std::vector<int> labels;     ///< patch id per face or point (−1 none); empty without --patches
  std::size_t elements = 0;    ///< faces or points before decimation
};

/// The part's surface for display, at most `max_elements` faces (meshes: vertex clustering on a
/// grid, whose cell doubles until the count fits, labels by the surviving faces) or points (clouds:
/// every k-th). Patch labels come from `segmentation` when given.
DisplayGeometry display_geometry(const pipeline::Part& part, const Segmentation* segmentation, std::size_t max_elements = 500000);

/// The page of one part. `analysis` is the object `analyze --json` prints (reuleaux/analysis-1),
/// `text` the readable report; `grasp` (optional) the object `grasp --json` prints. The scripts
/// (three.js and the viewer, about 0.9 MB) are inlined, or, when `scripts` names a file (a path
/// relative to the page, as written by viewer_scripts()), loaded from it: a batch's pages share one.
/// `index`, when not empty, is the link (relative to the page) back to the index the page is listed in.
std::string part_page(const nlohmann::json& analysis, const std::string& text, const DisplayGeometry& geometry, const nlohmann::json* grasp = nullptr,
                      const std::string& scripts = "", const std::string& index = "");

/// three.js, its orbit controls and the viewer in one script, for part_page's `scripts`.
std::string viewer_scripts();
/// The name batch gives that shared script beside its index.
inline const char* const kViewerScriptsName = "reuleaux-viewer.js";

/// The index of a batch: one row per result (analysis-1 objects, failures included), sortable by
/// every column and filterable by class, grippable and a name search; `pages[i]`, when not empty,
/// is the link (relative to the index) of result i's page.
std::string index_page(const std::vector<nlohmann::json>& results, const std::vector<std::string>& pages);

/// Writes `content` to `path`; returns an error line, empty on success.
std::string write_file(const std::string& path, const std::string& content);

/// The page of a pipeline result, as `analyze --html` writes it (display geometry from the part,
/// patches when they ran). A page listed in an index (`index` given) gets its thumbnail beside it
/// (thumbnail_of). Returns an error line, empty on success.
std::string write_part_page(const std::string& path, const pipeline::Result& r, const nlohmann::json* grasp = nullptr,
                            const std::string* text = nullptr, const std::string& scripts = "", const std::string& index = "");

/// The joints page of an assembly: the parts in their colours, each joint's axis, plane or centre,
/// a play button per 1-dof factor moving the child part over its range, and the table of joints;
/// `joints` is the object `joints --json` prints (joints_json).
std::string joints_page(const std::vector<pipeline::Part>& parts, const nlohmann::json& joints);

/// The visibility page of a part: the cameras (the views, then the plan's) as frusta, the surface
/// coloured by the cameras that see it (a drawn face takes the flags of the ray-cast sample
/// nearest its centroid), and each view's and the union's invisible motions played in place.
std::string visibility_page(const pipeline::Part& part, const visibility::VisibilityReport& report, const visibility::VisibilityRequest& request);

/// The thumbnail written beside a listed page (write_part_page with an `index`): the page's name
/// with ".png" added; the index shows it in each row.
std::string thumbnail_of(const std::string& page);

/// The page name for `file` in a batch's index folder: its path with separators and unsafe
/// characters as '_', plus ".html" (distinct files give distinct names).
std::string page_name(const std::string& file);

}  // namespace reuleaux::report
