// Every file shipped in cases/ loads: case files validate (and pass the geometry rules over
// a revolution), pose files read, sweep files expand and every expanded case loads and
// validates with its overrides. A new or edited file in cases/ is covered without a test
// naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/loader.hpp"
#include "io/pose.hpp"
#include "pump/kinematics.hpp"
#include "study/sweep.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
enum class Kind { kCase, kPose, kSweep };
Kind kind_of(const fs::path& file) {
  const std::string text = pg::testing::read_file(file);
  if (text.find("\n[sweep]") != std::string::npos || text.rfind("[sweep]", 0) == 0) {
    return Kind::kSweep;
  }
  if (text.find("\n[pose]") != std::string::npos || text.rfind("[pose]", 0) == 0) {
    return Kind::kPose;
  }
  return Kind::kCase;
}
}  // namespace

TEST(ShippedFiles, EveryCasePoseAndSweepInCasesLoads) {
  int cases = 0;
  int poses = 0;
  int sweeps = 0;
  std::vector<fs::path> files;
  for (const char* dir : {"cases", "cases/poses"}) {
    for (const auto& e : fs::directory_iterator(pg::testing::source_dir() / dir)) {
      files.push_back(e.path());
    }
  }
  for (const fs::path& file : files) {
    if (file.extension() != ".toml") continue;
    SCOPED_TRACE(file.string());
    switch (kind_of(file)) {
      case Kind::kCase: {
        pg::io::Case c;
        ASSERT_NO_THROW(c = pg::io::load_case(file).value);
        EXPECT_NO_THROW(pg::pump::validate_geometry(c));
        ++cases;
        break;
      }
      case Kind::kPose:
        EXPECT_NO_THROW(pg::io::read_pose(file));
        ++poses;
        break;
      case Kind::kSweep: {
        pg::study::Sweep s;
        ASSERT_NO_THROW(s = pg::study::load_sweep(file));
        EXPECT_FALSE(s.cases.empty());
        for (const auto& sc : s.cases) {
          SCOPED_TRACE(sc.id);
          pg::io::Case c;
          ASSERT_NO_THROW(
              c = pg::io::load_case(s.base_case, pg::study::case_overrides(s, sc)).value);
          EXPECT_NO_THROW(pg::pump::validate_geometry(c));
        }
        ++sweeps;
        break;
      }
    }
  }
  // The shipped set: the baseline, the example pose, the two studies of the paper, and the
  // EHD baseline's two poses of docs/performance.md.
  EXPECT_GE(cases, 1);
  EXPECT_GE(poses, 3);
  EXPECT_GE(sweeps, 2);
}
