// FNV-1a, 64 bit: the fingerprint of resolved cases (io::case_hash) and of the elastic
// operators' cache files and keys (elastic/operator_cache). Not cryptographic: it detects
// changed inputs and damaged files, not tampering.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pg {

inline constexpr std::uint64_t kFnv1a64Basis = 14695981039346656037ULL;

/// FNV-1a 64 of `size` bytes, continuing from `h` (the offset basis for a fresh hash).
inline std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = kFnv1a64Basis) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace pg
