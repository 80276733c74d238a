// A small picture of a part for the batch index: its surface seen from the part page's default
// view, shaded, as a PNG the index shows beside each row (made here from the geometry; no
// network, no GPU).
#pragma once

#include <reuleaux/pipeline/part.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace reuleaux::report {

/// An RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 × width × height
};

/// The part drawn into a `size` × `size` image: a mesh's faces (at most 20 000, decimated as the
/// page's are) by a z-buffer with Lambert shading from the eye, a cloud's points as small discs;
/// orthographic, from the page's default direction (never within 50° of `avoid`, the symmetry's
/// axis or slide direction when there is one), the part filling 90 % of the square.
Image thumbnail(const pipeline::Part& part, int size = 96, const std::optional<Eigen::Vector3d>& avoid = std::nullopt);

/// The image as a PNG file's bytes (8-bit RGB, stored deflate blocks: no compression library).
std::string png(const Image& image);

/// The direction the part page first looks from (part_page puts it in the page) and the
/// thumbnail is drawn from, towards the eye: from above one corner, never within 50° of `avoid`.
Eigen::Vector3d default_view(const std::optional<Eigen::Vector3d>& avoid);

}  // namespace reuleaux::report
