// The operator cache (docs/user-guide.md "Elastic bodies", format in docs/theory.md): one
// file per body, named by the FNV-1a of the body's canonical description, holding that
// description, the operator and a checksum. A file whose magic, version, description, sizes
// or checksum do not match is reported (never used) and rebuilt by the caller.
#pragma once

#include <filesystem>
#include <string>

#include "elastic/influence_operator.hpp"

namespace pg::elastic {

inline constexpr std::uint32_t kCacheFormatVersion = 1;

/// The cache file's name for a body: "<bushing|piston>-<16 hex digits>.pgop".
std::string cache_file_name(const BodySpec& b);
/// The same, from the body's canonical_description() already computed.
std::string cache_file_name(const BodySpec& b, const std::string& description);

/// The default cache folder: $PISTONGAP_CACHE_DIR, else $XDG_CACHE_HOME/pistongap, else
/// ~/.cache/pistongap, else ./.pistongap-cache.
std::filesystem::path default_cache_dir();

enum class CacheStatus { kLoaded, kMissing, kCorrupt, kMismatch };

struct CacheRead {
  CacheStatus status = CacheStatus::kMissing;
  std::string reason;  // why not loaded (empty when loaded)
  OperatorData data;
};

/// Reads a cache file and checks it against the description it must have been built from.
CacheRead read_operator(const std::filesystem::path& file, const std::string& description);

/// Writes the operator (whole, through a temporary file renamed into place). Throws
/// pg::InputError naming the file if it cannot be written.
void write_operator(const std::filesystem::path& file, const OperatorData& d);

const char* to_string(CacheStatus s);

}  // namespace pg::elastic
