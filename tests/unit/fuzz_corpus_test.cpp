// The fuzz corpus as regression tests (docs/reliability.md): every seed (fuzz/seeds, the
// shipped cases) and every input a fuzzing run found (fuzz/regressions) goes through the same
// parser entry as the libFuzzer targets. Each must be accepted or refused with an input
// error; any other exception fails here, and a memory error or undefined behaviour fails the
// sanitizer job, which runs this suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "entries.hpp"

namespace fs = std::filesystem;

namespace {

struct Input {
  std::string entry;
  fs::path file;
};

std::vector<Input> corpus() {
  const fs::path src(PG_SOURCE_DIR);
  std::vector<Input> inputs;
  for (const char* entry : {"case", "pose", "sweep", "table", "set", "units"}) {
    for (const char* folder : {"fuzz/seeds", "fuzz/regressions"}) {
      const fs::path dir = src / folder / entry;
      if (!fs::exists(dir)) continue;
      for (const auto& e : fs::directory_iterator(dir)) inputs.push_back({entry, e.path()});
    }
  }
  for (const auto& e : fs::directory_iterator(src / "cases")) {
    const std::string n = e.path().filename().string();
    if (n == "example_pose.toml") {
      inputs.push_back({"pose", e.path()});
    } else if (n == "zhao2021_tilt.toml" || n == "zhao2021_cylinder_length.toml") {
      inputs.push_back({"sweep", e.path()});
    } else if (e.path().extension() == ".toml") {
      inputs.push_back({"case", e.path()});
    }
  }
  return inputs;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(FuzzCorpus, EveryEntryExists) {
  for (const char* entry : {"case", "pose", "sweep", "table", "set", "units"}) {
    EXPECT_NE(pg::fuzz::entry_named(entry), nullptr) << entry;
  }
  EXPECT_EQ(pg::fuzz::entry_named("nothing"), nullptr);
}

TEST(FuzzCorpus, EveryInputIsAcceptedOrRefusedAsBadInput) {
  const auto inputs = corpus();
  // The regressions of issue 15 alone are 17 files; fewer means the corpus was not found.
  ASSERT_GE(inputs.size(), 30u);
  for (const auto& in : inputs) {
    const std::string data = bytes_of(in.file);
    const auto entry = pg::fuzz::entry_named(in.entry);
    ASSERT_NE(entry, nullptr) << in.entry;
    EXPECT_NO_THROW(entry(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()))
        << in.entry << ": " << in.file;
  }
}
