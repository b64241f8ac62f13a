// Result writers for surface fields: CSV tables and VTU (ParaView) triangle meshes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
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

/// Why `name` cannot name a result folder ("" if it can): it must be one path component of
/// letters, digits, '.', '_' and '-', not "." or "..", at most 100 characters (case.name and
/// sweep.name choose the default folder under results/; --out chooses any place).
std::string unsafe_name_reason(std::string_view name);

/// Largest input file read (case, pose, sweep, table): far above any real one, small enough
/// that a wrong path (a log, a data dump) is refused instead of filling memory.
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u << 20;

/// The whole content of a text file. Refuses what is not a regular file (a FIFO, a
/// directory, a device) before opening it, and files above kMaxInputFileBytes. Throws
/// pg::InputError "cannot open <what> file …" with the reason.
std::string read_text_file(const std::filesystem::path& file, const std::string& what);

/// Writes text to a file atomically: a temporary file of this process beside it, written,
/// synced and renamed over the target. Refuses a target that exists and is not a regular
/// file (pg::InputError); an I/O failure (full disk, read-only, missing folder) throws
/// pg::SolverError naming the file and the system's reason, and leaves no temporary file.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

}  // namespace pg::io
