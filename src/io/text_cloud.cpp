// Plain-text point clouds: `x y z` or `x y z nx ny nz` per line.
#include <reuleaux/io/point_cloud.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace reuleaux::io {

PointCloudFile read_text_cloud(const std::string& path, const LoadLimits& limits) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, "cannot open the file");
  PointCloudFile out;
  out.format = std::filesystem::path(path).extension().string().substr(1);
  std::vector<double> values;
  std::string line;
  std::size_t line_no = 0;
  int columns = -1;
  std::vector<double> row;
  while (std::getline(in, line)) {
    ++line_no;
    const char* s = line.c_str();
    while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (*s == 0 || *s == '#') continue;
    row.clear();
    while (*s) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (end == s) throw LoadError(path, "line " + std::to_string(line_no) + ": not a number: '" + line.substr(0, 60) + "'");
      row.push_back(v);
      s = end;
      while (*s == ' ' || *s == '\t' || *s == '\r' || *s == ',') ++s;
    }
    if (row.size() != 3 && row.size() != 6)
      throw LoadError(path, "line " + std::to_string(line_no) + ": expected 3 or 6 numbers (x y z [nx ny nz]), found " +
                                std::to_string(row.size()));
    if (columns < 0) columns = int(row.size());
    if (int(row.size()) != columns)
      throw LoadError(path, "line " + std::to_string(line_no) + ": " + std::to_string(row.size()) +
                                " numbers where earlier lines had " + std::to_string(columns));
    values.insert(values.end(), row.begin(), row.end());
    if (values.size() / std::size_t(columns) > limits.max_elements)
      throw LoadError(path, "more points than the limit (see --max-elements)");
  }
  if (columns < 0) throw LoadError(path, "the file holds no points");
  const Eigen::Index n = Eigen::Index(values.size() / std::size_t(columns));
  const Eigen::Map<const Eigen::MatrixXd> M(values.data(), columns, n);
  out.points.resize(3, n);
  if (columns == 6) out.normals.resize(3, n);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!M.col(i).head<3>().allFinite()) {
      ++out.dropped;
      continue;
    }
    out.points.col(k) = M.col(i).head<3>();
    if (columns == 6) out.normals.col(k) = M.col(i).tail<3>();
    ++k;
  }
  out.points.conservativeResize(3, k);
  if (columns == 6) out.normals.conservativeResize(3, k);
  return out;
}

}  // namespace reuleaux::io
