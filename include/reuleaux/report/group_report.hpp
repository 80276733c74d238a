// The report of a symmetry group (symmetry/group.hpp): its JSON (inside reuleaux/analysis-1 as
// `group`, and schema reuleaux/symmetries-1 for `reuleaux symmetries`), its text, and the entry
// of BOP's models_info.json for a model.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace reuleaux::report {

/// {name, order, diameter, max_deviation, bound, center, continuous (null or {class, exact,
/// axis {point, direction} | direction | center, pitch, deviation, breaking}), generators [{axis,
/// order}], elements and improper [{kind, axis {point, direction} | normal and point | center,
/// angle_deg, order, transform (16 numbers, row-major), deviation {rms, p99, max, judged},
/// breaking [{area_fraction, center, radius, deviation, patch}]}]}. Deviations are fractions of the
/// diameter; points and transforms in the file's units.
nlohmann::json group_json(const SymmetryGroup& g, double max_deviation);
/// The lines of the text report (each starting "  group:" or indented to it), lengths in `unit`.
std::string group_text(const SymmetryGroup& g, const std::string& unit);

/// `reuleaux symmetries`: schema reuleaux/symmetries-1, the file fields, the decision's class and
/// the group; or ok false and the error.
nlohmann::json symmetries_json(const pipeline::Result& r);
std::string symmetries_text(const pipeline::Result& r);

/// One object of BOP's models_info.json (bop_toolkit's field names): diameter, min_x/y/z and
/// size_x/y/z of the vertices, symmetries_continuous [{axis, offset}] for a rotation the whole
/// surface allows, symmetries_discrete (row-major 4×4 as 16 numbers) for the finite elements the
/// continuous ones do not generate (BOP's convention).
nlohmann::json bop_model_info(const pipeline::Result& r);

}  // namespace reuleaux::report
