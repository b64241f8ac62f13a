// Result writers for surface fields: CSV tables and VTU (ParaView) triangle meshes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pg::io {

struct NamedArray {
  std::string name;
  std::vector<double> values;  // one per point
};

/// Writes an ASCII VTK XML UnstructuredGrid of triangles with point data. `points` holds
/// x, y, z per point; `triangles` three point indices per cell. Written atomically.
void write_vtu(const std::filesystem::path& file, const std::vector<double>& points,
               const std::vector<int>& triangles, const std::vector<NamedArray>& point_data);

/// The whole content of a text file. Throws pg::InputError "cannot open <what> file …".
std::string read_text_file(const std::filesystem::path& file, const std::string& what);

/// Writes text to a file atomically (temporary file, then rename). Throws pg::SolverError.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

}  // namespace pg::io
