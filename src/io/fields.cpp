#include "io/fields.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::io {

std::string read_text_file(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!std::filesystem::is_regular_file(file) || !in) {
    throw InputError(fmt::format("cannot open {} file \"{}\"", what, file.string()));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = std::filesystem::path(file.string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw SolverError(fmt::format("cannot write \"{}\"", tmp.string()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    throw SolverError(fmt::format("cannot rename \"{}\" to \"{}\": {}", tmp.string(), file.string(),
                                  ec.message()));
  }
}

void write_vtu(const std::filesystem::path& file, const std::vector<double>& points,
               const std::vector<int>& triangles, const std::vector<NamedArray>& point_data) {
  const std::size_t n_points = points.size() / 3;
  const std::size_t n_cells = triangles.size() / 3;
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" "
                 "NumberOfCells=\"{}\">\n",
                 n_points, n_cells);
  fmt::format_to(out, "<PointData>\n");
  for (const auto& a : point_data) {
    fmt::format_to(out, "<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", a.name);
    for (double v : a.values) fmt::format_to(out, "{:.9g}\n", v);
    fmt::format_to(out, "</DataArray>\n");
  }
  fmt::format_to(out,
                 "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                 "format=\"ascii\">\n");
  for (std::size_t i = 0; i < n_points; ++i) {
    fmt::format_to(out, "{:.9g} {:.9g} {:.9g}\n", points[3 * i], points[3 * i + 1],
                   points[3 * i + 2]);
  }
  fmt::format_to(out,
                 "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" "
                 "Name=\"connectivity\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < n_cells; ++c) {
    fmt::format_to(out, "{} {} {}\n", triangles[3 * c], triangles[3 * c + 1], triangles[3 * c + 2]);
  }
  fmt::format_to(out,
                 "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < n_cells; ++c) fmt::format_to(out, "{}\n", 3 * (c + 1));
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < n_cells; ++c) fmt::format_to(out, "5\n");  // VTK_TRIANGLE
  fmt::format_to(out, "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  write_text_atomically(file, fmt::to_string(b));
}

}  // namespace pg::io
