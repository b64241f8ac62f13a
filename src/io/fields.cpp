#include "io/fields.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::io {

namespace {

// What a path is, for messages about paths that are not regular files.
std::string kind_of(std::filesystem::file_type t) {
  switch (t) {
    case std::filesystem::file_type::directory:
      return "a directory";
    case std::filesystem::file_type::fifo:
      return "a FIFO";
    case std::filesystem::file_type::character:
    case std::filesystem::file_type::block:
      return "a device";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

}  // namespace

std::string unsafe_name_reason(std::string_view name) {
  constexpr std::size_t kMaxNameLength = 100;
  if (name.size() > kMaxNameLength) {
    return fmt::format("is {} characters long, more than {}", name.size(), kMaxNameLength);
  }
  if (name == "." || name == "..") return "may not be \".\" or \"..\"";
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
    if (!ok) {
      return "may hold only letters, digits, '.', '_' and '-' (it names the default result "
             "folder under results/; use --out to choose another place)";
    }
  }
  return "";
}

std::string read_text_file(const std::filesystem::path& file, const std::string& what) {
  // The type is checked before the file is opened: opening a FIFO blocks, a device may never
  // end. Then the size is capped before anything is read.
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw InputError(fmt::format("cannot open {} file \"{}\": no such file", what, file.string()));
  }
  if (ec) {
    throw InputError(
        fmt::format("cannot open {} file \"{}\": {}", what, file.string(), ec.message()));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(fmt::format("cannot open {} file \"{}\": it is {}", what, file.string(),
                                 kind_of(status.type())));
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxInputFileBytes) {
    throw InputError(fmt::format("{} file \"{}\" is {} bytes, more than the limit of {} bytes",
                                 what, file.string(), size, kMaxInputFileBytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(
        fmt::format("cannot open {} file \"{}\": {}", what, file.string(), std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  // Never replace what is not a regular file (a directory, a device such as /dev/full).
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(
        fmt::format("cannot write \"{}\": it is {}", file.string(), kind_of(status.type())));
  }
  // A temporary name of this process's own beside the target, then rename: readers see the
  // old file or the new one, never a part.
  const auto tmp = std::filesystem::path(fmt::format("{}.tmp.{}", file.string(), ::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw SolverError(fmt::format("cannot write \"{}\": {}", file.string(), std::strerror(errno)));
  }
  const char* data = text.data();
  std::size_t left = text.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw SolverError(fmt::format("cannot write \"{}\": {}", file.string(), std::strerror(error)));
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw SolverError(fmt::format("cannot write \"{}\": {}", file.string(), ec.message()));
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
