// The parsers under fuzzing, one entry per input kind (docs/reliability.md). Each takes
// arbitrary bytes and must either accept them or refuse them with pg::InputError (or, for a
// unit string, std::invalid_argument): any other exception, a crash, a hang or undefined
// behaviour is a defect. The libFuzzer targets (fuzz/target.cpp) and the corpus regression
// test (tests/unit/fuzz_corpus_test.cpp) call the same entries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pg::fuzz {

using Entry = void (*)(const std::uint8_t* data, std::size_t size);

/// A case file (TOML) through io::load_case_text and the geometry check.
void case_input(const std::uint8_t* data, std::size_t size);
/// A pose file through io::read_pose_text.
void pose_input(const std::uint8_t* data, std::size_t size);
/// A sweep file through study::load_sweep_text and the case overrides of every case.
void sweep_input(const std::uint8_t* data, std::size_t size);
/// A chamber-pressure table through io::read_pressure_table_text.
void table_input(const std::uint8_t* data, std::size_t size);
/// --set overrides (one per line) applied to the baseline case.
void set_input(const std::uint8_t* data, std::size_t size);
/// A quantity ("8 mm") and a unit through core/units.
void units_input(const std::uint8_t* data, std::size_t size);

/// The entry named "case", "pose", "sweep", "table", "set" or "units"; nullptr otherwise.
Entry entry_named(std::string_view name);

}  // namespace pg::fuzz
