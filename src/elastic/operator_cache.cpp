#include "elastic/operator_cache.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

namespace {

constexpr char kMagic[8] = {'P', 'G', 'E', 'L', 'O', 'P', '\r', '\n'};

// Little-endian fields appended to / read from a byte buffer (x86-64 and aarch64 are
// little-endian; the magic's CR LF catches text-mode damage).
class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p =
        reinterpret_cast<const char*>(&v);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_doubles(const std::vector<double>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const char*>(
        v.data());  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(double));
  }
  std::vector<char> bytes;
};

class Reader {
 public:
  Reader(const std::vector<char>& b, std::size_t end) : bytes_(b), end_(end) {}
  template <class T>
  bool get(T& v) {
    if (pos_ + sizeof(T) > end_) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool get_doubles(std::vector<double>& v, std::uint64_t expected) {
    std::uint64_t n = 0;
    if (!get(n) || n != expected || pos_ + n * sizeof(double) > end_) return false;
    v.resize(n);
    std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
    return true;
  }
  bool get_text(std::string& s) {
    std::uint64_t n = 0;
    if (!get(n) || pos_ + n > end_) return false;
    s.assign(bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::size_t position() const { return pos_; }

 private:
  const std::vector<char>& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

CacheRead failed(CacheStatus s, std::string why) {
  CacheRead r;
  r.status = s;
  r.reason = std::move(why);
  return r;
}

}  // namespace

const char* to_string(CacheStatus s) {
  switch (s) {
    case CacheStatus::kLoaded:
      return "loaded";
    case CacheStatus::kMissing:
      return "missing";
    case CacheStatus::kCorrupt:
      return "corrupt";
    case CacheStatus::kMismatch:
      return "mismatched";
  }
  return "?";
}

std::string cache_file_name(const BodySpec& b, const std::string& description) {
  return fmt::format("{}-{:016x}.pgop", b.name(), fnv1a64(description.data(), description.size()));
}

std::string cache_file_name(const BodySpec& b) {
  return cache_file_name(b, canonical_description(b));
}

std::filesystem::path default_cache_dir() {
  if (const char* d = std::getenv("PISTONGAP_CACHE_DIR"); d != nullptr && *d != '\0') return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x != '\0') {
    return std::filesystem::path(x) / "pistongap";
  }
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    return std::filesystem::path(h) / ".cache" / "pistongap";
  }
  return ".pistongap-cache";
}

CacheRead read_operator(const std::filesystem::path& file, const std::string& description) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return failed(CacheStatus::kMissing, "no cache file");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return failed(CacheStatus::kCorrupt, "not a pistongap operator file (bad magic)");
  }
  const std::size_t body = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored_sum = 0;
  std::memcpy(&stored_sum, bytes.data() + body, sizeof(stored_sum));
  if (fnv1a64(bytes.data(), body) != stored_sum) {
    return failed(CacheStatus::kCorrupt, "checksum mismatch (truncated or damaged)");
  }
  Reader r(bytes, body);
  char magic[sizeof(kMagic)];
  r.get(magic);
  std::uint32_t version = 0;
  std::uint32_t form = 0;
  CacheRead out;
  OperatorData& d = out.data;
  std::uint64_t cells = 0;
  std::uint64_t dofs = 0;
  if (!r.get(version)) return failed(CacheStatus::kCorrupt, "truncated header");
  if (version != kCacheFormatVersion) {
    return failed(CacheStatus::kMismatch, fmt::format("format version {} (this build reads {})",
                                                      version, kCacheFormatVersion));
  }
  if (!r.get(form) || !r.get(d.grid.n_theta) || !r.get(d.grid.n_axial) || !r.get(d.grid.radius) ||
      !r.get(d.grid.s0) || !r.get(d.grid.length) || !r.get(cells) || !r.get(dofs) ||
      !r.get(d.build_seconds) || !r.get_text(d.description)) {
    return failed(CacheStatus::kCorrupt, "truncated header");
  }
  if (d.description != description) {
    return failed(CacheStatus::kMismatch, "built for another body (description differs)");
  }
  if (form > 1 || d.grid.n_theta <= 0 || d.grid.n_axial <= 0) {
    return failed(CacheStatus::kCorrupt, "impossible header values");
  }
  d.form = form == 0 ? OperatorForm::kCirculant : OperatorForm::kDense;
  d.cells = cells;
  d.dofs = dofs;
  const auto n = static_cast<std::uint64_t>(d.grid.size());
  const std::uint64_t nc =
      d.form == OperatorForm::kDense
          ? n * n
          : static_cast<std::uint64_t>(d.grid.n_axial) * d.grid.n_axial * d.grid.n_theta;
  if (!r.get_doubles(d.coefficients, nc) || !r.get_doubles(d.chamber_response, n) ||
      !r.get_doubles(d.patch_area, n) || r.position() != body) {
    return failed(CacheStatus::kCorrupt, "the coefficient arrays do not fit the header");
  }
  out.status = CacheStatus::kLoaded;
  return out;
}

void write_operator(const std::filesystem::path& file, const OperatorData& d) {
  Writer w;
  w.bytes.insert(w.bytes.end(), std::begin(kMagic), std::end(kMagic));
  w.put(kCacheFormatVersion);
  w.put(static_cast<std::uint32_t>(d.form == OperatorForm::kCirculant ? 0 : 1));
  w.put(d.grid.n_theta);
  w.put(d.grid.n_axial);
  w.put(d.grid.radius);
  w.put(d.grid.s0);
  w.put(d.grid.length);
  w.put(static_cast<std::uint64_t>(d.cells));
  w.put(static_cast<std::uint64_t>(d.dofs));
  w.put(d.build_seconds);
  w.put(static_cast<std::uint64_t>(d.description.size()));
  w.bytes.insert(w.bytes.end(), d.description.begin(), d.description.end());
  w.put_doubles(d.coefficients);
  w.put_doubles(d.chamber_response);
  w.put_doubles(d.patch_area);
  w.put(fnv1a64(w.bytes.data(), w.bytes.size()));

  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path tmp =
      file.parent_path() / fmt::format(".{}.tmp-{}", file.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(w.bytes.data(), static_cast<std::streamsize>(w.bytes.size()));
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw InputError(fmt::format("elastic cache: cannot write '{}'", tmp.string()));
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw InputError(
        fmt::format("elastic cache: cannot move the operator into '{}': {}", file.string(), why));
  }
}

}  // namespace pg::elastic
