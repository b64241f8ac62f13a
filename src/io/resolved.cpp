#include <cstdint>

#include <fmt/format.h>

#include "core/hash.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"

namespace pg::io {

std::string resolved_case_toml(const Case& c, const std::vector<std::string>& provenance) {
  std::string out = "# Resolved pistongap case: every key with the value used, in display units.\n";
  for (const auto& line : provenance) out += "# " + line + "\n";
  for (const auto& section : case_sections()) {
    std::string body;
    for (const auto& f : case_schema()) {
      if (f.key.substr(0, f.key.find('.')) != section.name) continue;
      const auto v = f.get(c);
      if (!v) continue;
      body += fmt::format("{} = {}\n", f.key.substr(f.key.find('.') + 1), to_toml_literal(f, *v));
    }
    if (!body.empty()) out += fmt::format("\n[{}]\n{}", section.name, body);
  }
  return out;
}

void write_case_provenance(const std::filesystem::path& dir, const Case& c,
                           const std::string& command_line) {
  write_text_atomically(
      dir / "case.resolved.toml",
      resolved_case_toml(
          c, {fmt::format("pistongap {} ({})", kVersion, kGitCommit), "command: " + command_line}));
  write_text_atomically(dir / "command.txt", command_line + "\n");
}

std::string case_hash(const Case& c) {
  const std::string text = resolved_case_toml(c);
  return fmt::format("fnv1a64:{:016x}", fnv1a64(text.data(), text.size()));
}

}  // namespace pg::io
