// Reading and writing files safely (issue "result folders you can trust"): non-regular
// inputs are refused before they are opened, sizes are capped, writes never replace what is
// not a regular file and leave no temporary file behind; numbers in tables and poses are
// range-checked; names of result folders are single safe path components.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/pose.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
namespace io = pg::io;
using pg::testing::scratch_dir;
using pg::testing::write_file;

namespace {
// The InputError message of f(), or "" if it did not throw one.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const pg::InputError& e) {
    return e.what();
  }
  return "";
}
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
// Files whose name starts with `stem` in `dir` (temporary files of a failed write).
int files_starting_with(const fs::path& dir, const std::string& stem) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind(stem, 0) == 0) ++n;
  }
  return n;
}
}  // namespace

TEST(InputFiles, NonRegularFilesAreRefusedBeforeOpening) {
  const fs::path dir = scratch_dir("input-files-fifo");
  const fs::path fifo = dir / "case.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  // Opening a FIFO for reading would block until a writer comes: the test would hang.
  EXPECT_TRUE(has(input_error([&] { io::read_text_file(fifo, "case"); }), "it is a FIFO"));
  EXPECT_TRUE(has(input_error([&] { io::load_case(fifo); }), "it is a FIFO"));
  EXPECT_TRUE(has(input_error([&] { io::read_pose(fifo); }), "it is a FIFO"));
  EXPECT_TRUE(has(input_error([&] { io::read_text_file(dir, "sweep"); }), "it is a directory"));
  if (fs::exists("/dev/zero")) {
    EXPECT_TRUE(has(input_error([&] { io::read_text_file("/dev/zero", "table"); }), "device"));
  }
  EXPECT_TRUE(
      has(input_error([&] { io::read_text_file(dir / "missing.toml", "case"); }), "no such file"));
}

TEST(InputFiles, OversizedFilesAreRefused) {
  const fs::path dir = scratch_dir("input-files-size");
  const fs::path big = dir / "big.toml";
  write_file(big, "");
  fs::resize_file(big, io::kMaxInputFileBytes + 1);  // sparse: no disk used
  EXPECT_TRUE(has(input_error([&] { io::read_text_file(big, "case"); }), "more than the limit"));
}

TEST(InputFiles, WritesNeverReplaceWhatIsNotARegularFileAndLeaveNoTemporary) {
  const fs::path dir = scratch_dir("input-files-write");
  // A directory as the target: refused, nothing written beside it.
  fs::create_directories(dir / "target");
  EXPECT_TRUE(has(input_error([&] { io::write_text_atomically(dir / "target", "x"); }),
                  "it is a directory"));
  EXPECT_TRUE(fs::is_directory(dir / "target"));
  EXPECT_EQ(files_starting_with(dir, "target."), 0);
  // A device: refused before anything is opened, the device node stays.
  if (fs::exists("/dev/full")) {
    EXPECT_TRUE(has(input_error([&] { io::write_text_atomically("/dev/full", "x"); }), "device"));
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
  // A missing folder: a SolverError with the system's reason, no temporary file.
  try {
    io::write_text_atomically(dir / "no" / "such" / "file.json", "x");
    ADD_FAILURE() << "writing into a missing folder did not fail";
  } catch (const pg::SolverError& e) {
    EXPECT_TRUE(has(e.what(), "No such file or directory")) << e.what();
  }
  // A regular file is replaced whole.
  write_file(dir / "ok.txt", "old");
  io::write_text_atomically(dir / "ok.txt", "new");
  EXPECT_EQ(pg::testing::read_file(dir / "ok.txt"), "new");
  EXPECT_EQ(files_starting_with(dir, "ok.txt."), 0);
}

TEST(InputFiles, ResultFolderNamesAreSingleSafeComponents) {
  for (const char* bad : {"../../x", "a/b", "..", ".", "x y", "name\\n"}) {
    EXPECT_FALSE(io::unsafe_name_reason(bad).empty()) << bad;
  }
  EXPECT_TRUE(io::unsafe_name_reason("zhao2021_baseline-1.5").empty());
  EXPECT_TRUE(io::unsafe_name_reason(std::string(101, 'a')).size() > 0);
  EXPECT_TRUE(has(
      input_error([] { io::load_case(pg::testing::baseline_case(), {"case.name=\"../../x\""}); }),
      "case.name"));
}

TEST(InputFiles, PoseValuesAreFiniteAndInRange) {
  const std::string head = "[pose]\nshaft_angle = \"37 deg\"\n";
  for (const char* line :
       {"chamber_pressure = \"1e300 MPa\"", "eccentricity_x = \"1e308 km\"", "tilt_x = \"2 rad\"",
        "eccentricity_x_rate = \"1e4 m/s\"", "chamber_pressure = \"-1 MPa\""}) {
    const std::string err = input_error([&] { io::read_pose_text(head + line + "\n", "p.toml"); });
    EXPECT_TRUE(has(err, "out of range")) << line << ": " << err;
  }
  EXPECT_NO_THROW(io::read_pose_text(head + "eccentricity_x = \"2 um\"\n", "p.toml"));
}

TEST(InputFiles, PressureTableValuesAreDecimalFiniteAndInRange) {
  const fs::path dir = scratch_dir("input-files-table");
  const std::string head = "shaft_angle [deg], pressure [MPa]\n0, 0.1\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"180, 1e308\n", "outside"},    {"180, 0x10\n", "not a number"},
      {"180, inf\n", "not a number"}, {"180, nan\n", "not a number"},
      {"180, -5\n", "outside"},       {"1e308, 16\n", "outside"}};
  for (const auto& [row, reason] : bad) {
    write_file(dir / "t.csv", head + row);
    const std::string err =
        input_error([&] { io::read_pressure_table(dir / "t.csv", "chamber.table"); });
    EXPECT_TRUE(has(err, reason)) << row << ": " << err;
    EXPECT_TRUE(has(err, "chamber.table")) << err;
  }
  write_file(dir / "t.csv", head + "180, 16\n");
  EXPECT_NO_THROW(io::read_pressure_table(dir / "t.csv", "chamber.table"));
}
