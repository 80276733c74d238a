// The CAD reader's words, which need no OpenCASCADE: surface types, length units, which reader a
// path takes.
#include <reuleaux/io/cad.hpp>
#include <reuleaux/io/file_types.hpp>

#include <cctype>

namespace reuleaux::io {

const char* to_string(CadSurfaceType t) {
  switch (t) {
    case CadSurfaceType::plane: return "plane";
    case CadSurfaceType::cylinder: return "cylinder";
    case CadSurfaceType::cone: return "cone";
    case CadSurfaceType::sphere: return "sphere";
    case CadSurfaceType::torus: return "torus";
    case CadSurfaceType::revolution: return "revolution";
    case CadSurfaceType::extrusion: return "extrusion";
    case CadSurfaceType::bspline: return "bspline";
    case CadSurfaceType::bezier: return "bezier";
    case CadSurfaceType::offset: return "offset";
    case CadSurfaceType::other: return "other";
  }
  return "other";
}

std::optional<double> length_unit(const std::string& name) {
  std::string n;
  for (char c : name) n += char(std::tolower(static_cast<unsigned char>(c)));
  if (n == "mm" || n == "millimetre" || n == "millimeter") return 1e-3;
  if (n == "cm" || n == "centimetre" || n == "centimeter") return 1e-2;
  if (n == "m" || n == "metre" || n == "meter") return 1.0;
  if (n == "in" || n == "inch") return 0.0254;
  if (n == "ft" || n == "foot") return 0.3048;
  if (n == "um" || n == "µm" || n == "micrometre" || n == "micrometer" || n == "micron") return 1e-6;
  if (n == "km" || n == "kilometre" || n == "kilometer") return 1e3;
  return std::nullopt;
}

bool is_iges(const std::string& path) {
  const std::string ext = extension_of(path);
  return ext == "iges" || ext == "igs";
}

std::string cad_reader_name(const std::string& path) { return is_iges(path) ? "the IGES reader (OpenCASCADE)" : "the STEP reader (OpenCASCADE)"; }

}  // namespace reuleaux::io
