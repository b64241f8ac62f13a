#include "io/schema.hpp"

#include <gtest/gtest.h>

#include <set>

#include "io/loader.hpp"
#include "test_support.hpp"

namespace io = pg::io;

TEST(Schema, EveryFieldIsDocumentedAndInASection) {
  std::set<std::string> sections;
  for (const auto& s : io::case_sections()) sections.insert(s.name);
  std::set<std::string> keys;
  for (const auto& f : io::case_schema()) {
    SCOPED_TRACE(f.key);
    EXPECT_TRUE(keys.insert(f.key).second) << "duplicate key";
    EXPECT_FALSE(f.doc.empty());
    EXPECT_FALSE(f.example.empty());
    EXPECT_TRUE(sections.count(f.key.substr(0, f.key.find('.'))));
    if (f.kind == io::Kind::kQuantity || f.kind == io::Kind::kQuantityList ||
        f.kind == io::Kind::kVector3) {
      EXPECT_FALSE(f.unit.empty()) << "a quantity needs a display unit";
    }
    if (f.presence == io::Presence::kDefaulted) {
      EXPECT_FALSE(f.default_toml.empty());
    }
    EXPECT_TRUE(f.bind);
    EXPECT_TRUE(f.get);
  }
}

TEST(Schema, DefaultsAreValidValues) {
  // A case with only the required keys loads: every default passes its own validation.
  std::string text;
  std::string section;
  for (const auto& f : io::case_schema()) {
    if (f.presence != io::Presence::kRequired) continue;
    const std::string s = f.key.substr(0, f.key.find('.'));
    if (s != section) {
      text += "[" + s + "]\n";
      section = s;
    }
    text += f.key.substr(f.key.find('.') + 1) + " = " + f.example + "\n";
    if (f.key == "bore.cylinder_length") text += "min_overlap = \"30 mm\"\n";
  }
  const io::LoadedCase loaded = io::load_case_text(text, "required-only.toml", ".");
  for (const auto& f : io::case_schema()) {
    if (f.presence == io::Presence::kDefaulted) {
      EXPECT_EQ(loaded.origin.at(f.key), io::Origin::kDefault) << f.key;
    }
  }
}

TEST(Schema, CaseReferenceDocIsGeneratedFromTheSchema) {
  // docs/case-reference.md must be regenerated (pistongap case-reference) when the schema
  // changes; this keeps the two in agreement.
  const std::string on_disk =
      pg::testing::read_file(pg::testing::source_dir() / "docs" / "case-reference.md");
  EXPECT_EQ(on_disk, io::case_reference_markdown())
      << "run: ./build/release/pistongap case-reference > docs/case-reference.md";
}

TEST(Schema, NearestKeySuggestions) {
  EXPECT_EQ(io::nearest_key("piston.raduis"), "piston.radius");
  EXPECT_EQ(io::nearest_key("pistn"), "piston");
  EXPECT_EQ(io::nearest_key("pump.tlt"), "pump.tilt");
  EXPECT_EQ(io::nearest_key("film.cavitaton"), "film.cavitation");
  EXPECT_EQ(io::nearest_key("bore.elements_axial"), "film.elements_axial");
  EXPECT_EQ(io::nearest_key("qqqqqqqq.zzzzzz"), "");
}

TEST(Schema, ResolvedCaseRoundTripsExactly) {
  const io::LoadedCase first = io::load_case(pg::testing::baseline_case());
  const std::string resolved = io::resolved_case_toml(first.value);
  const io::LoadedCase second = io::load_case_text(resolved, "resolved.toml", ".");
  EXPECT_EQ(io::resolved_case_toml(second.value), resolved);
  // Shortest round-trip formatting: the SI values are bit-identical after the round trip.
  EXPECT_EQ(first.value.bore.clearance, second.value.bore.clearance);
  EXPECT_EQ(first.value.pump.shaft_speed, second.value.pump.shaft_speed);
  EXPECT_EQ(first.value.pump.tilt, second.value.pump.tilt);
  EXPECT_EQ(first.value.piston.inertia_x, second.value.piston.inertia_x);
  EXPECT_EQ(first.value.surfaces.contact_modulus, second.value.surfaces.contact_modulus);
  EXPECT_EQ(first.value.output.snapshot_angles, second.value.output.snapshot_angles);
}
