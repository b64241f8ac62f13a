// Every CLI subcommand, end to end.
#include <gtest/gtest.h>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::run_cli;
using pg::testing::scratch_dir;

namespace {}  // namespace

TEST(Cli, CheckBaselinePrintsDerivedQuantities) {
  const auto dir = scratch_dir("cli-check");
  const auto r = run_cli("check " + quoted(baseline_case()), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* expected :
       {"is valid", "stroke L_stroke                    17.00 mm",
        "minimum overlap L_min (at ODC)     30.00 mm",
        "block position z_case              27.498 mm",
        "cylinder-length ratio α_L          2.117 (≥ 1)",
        "interface                          V (gap length varies", "composite roughness σ",
        "c/σ                                18.04", "contact modulus K·E'               18.18 MPa",
        "inertia J_px / J_py", "piston area A_p                    201.1 mm^2",
        "peak axial velocity ω R_pitch tanγ 1.3355 m/s", "radius                     8 mm",
        "tilt                       12 deg", "block_inertia              0.01 kg m^2  (default)"}) {
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
  }
}

TEST(Cli, CheckWithOverride) {
  const auto dir = scratch_dir("cli-set");
  const auto r = run_cli("check " + quoted(baseline_case()) + " --set pump.tilt=\"14 deg\"", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 2 · 40 mm · tan 14° = 19.95 mm; the block stays put, so L_min shrinks (docs/model.md §10).
  EXPECT_NE(r.out.find("stroke L_stroke                    19.95 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tilt                       14 deg  (--set)"), std::string::npos) << r.out;
}

TEST(Cli, ResolvedCaseReloadsToTheSameResult) {
  const auto dir = scratch_dir("cli-resolved");
  const auto resolved = dir / "resolved.toml";
  const auto first =
      run_cli("check " + quoted(baseline_case()) + " --resolved " + quoted(resolved), dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(std::filesystem::exists(resolved));
  EXPECT_FALSE(std::filesystem::exists(resolved.string() + ".tmp"));
  const auto second = run_cli("check " + quoted(resolved), dir);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const auto derived = [](const std::string& s) { return s.substr(s.find("Derived quantities")); };
  EXPECT_EQ(derived(second.out),
            derived(first.out.substr(0, first.out.find("\nResolved case written"))) + "");
}

// check --resolved writes through the atomic writer: a directory or a device as the target is
// refused (exit 3) and nothing is left beside it; output that cannot be written fails.
TEST(Cli, ResolvedCaseTargetsThatAreNotFilesAreRefused) {
  const auto dir = scratch_dir("cli-resolved-target");
  const auto targets = dir / "targets";
  std::filesystem::create_directories(targets / "out");
  const auto r =
      run_cli("check " + quoted(baseline_case()) + " --resolved " + quoted(targets / "out"), dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("it is a directory"), std::string::npos) << r.err;
  for (const auto& e : std::filesystem::directory_iterator(targets)) {
    EXPECT_EQ(e.path().filename(), "out") << "left behind: " << e.path();
  }
  if (std::filesystem::exists("/dev/full")) {
    const auto d = run_cli("check " + quoted(baseline_case()) + " --resolved /dev/full", dir);
    EXPECT_EQ(d.exit_code, 3) << d.err;
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/full")) << "the device was replaced";
    const std::string cmd = std::string("'") + PG_BINARY + "' check " + quoted(baseline_case()) +
                            " >/dev/full 2>/dev/null </dev/null";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1) << "output lost to a full disk must not exit 0";
  }
}

TEST(Cli, CaseReferenceMatchesTheDocs) {
  const auto dir = scratch_dir("cli-ref");
  const auto r = run_cli("case-reference", dir);
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out,
            pg::testing::read_file(pg::testing::source_dir() / "docs" / "case-reference.md"));
}

TEST(Cli, VersionAndHelp) {
  const auto dir = scratch_dir("cli-version");
  const auto v = run_cli("--version", dir);
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("pistongap 0."), std::string::npos) << v.out;
  const auto h = run_cli("--help", dir);
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("check"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWith2) {
  const auto dir = scratch_dir("cli-usage");
  EXPECT_EQ(run_cli("", dir).exit_code, 2);
  EXPECT_EQ(run_cli("frobnicate", dir).exit_code, 2);
  EXPECT_EQ(run_cli("check", dir).exit_code, 2);
  EXPECT_EQ(run_cli("check a.toml --bogus", dir).exit_code, 2);
}

// Issue 15, defect 15: file-system trouble in a path is an input error naming the path and
// the system's reason (no raw library text); a huge key is not echoed back whole; a bad
// derived sweep parameter is named as the user wrote it.
TEST(Cli, PathProblemsAndHugeKeysGiveClearMessages) {
  const auto dir = scratch_dir("cli-paths");
  const std::string long_name(300, 'a');
  auto r = run_cli("check " + quoted(dir / long_name / "x.toml"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("File name too long"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
  std::filesystem::create_symlink("loop_b", dir / "loop_a");
  std::filesystem::create_symlink("loop_a", dir / "loop_b");
  r = run_cli("check " + quoted(dir / "loop_a"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("Too many levels of symbolic links"), std::string::npos) << r.err;
  r = run_cli("run " + quoted(baseline_case()) + " --quiet --out " + quoted(dir / "loop_a" / "out"),
              dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--out: cannot create the folder"), std::string::npos) << r.err;
  r = run_cli(
      "run " + quoted(baseline_case()) + " --quiet --out " + quoted(dir / (long_name + long_name)),
      dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("File name too long"), std::string::npos) << r.err;
  // A key of 100 000 characters: its first 60 and its length.
  const std::string key(100000, 'k');
  pg::testing::write_file(dir / "huge_key.toml",
                          key + " = 1\n" + pg::testing::read_file(baseline_case()));
  r = run_cli("check " + quoted(dir / "huge_key.toml"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(std::string(60, 'k') + "… (100000 characters)"), std::string::npos)
      << r.err.substr(0, 400);
  EXPECT_LT(r.err.size(), 1000u);
  // cylinder_length_ratio is named, with the length it gives.
  pg::testing::write_file(dir / "ratio.toml", "[sweep]\nname = \"ratio\"\nbase = '" +
                                                  baseline_case().string() +
                                                  "'\n[parameters]\ncylinder_length_ratio = "
                                                  "[1e308]\n");
  r = run_cli("sweep " + quoted(dir / "ratio.toml") + " --quiet --out " + quoted(dir / "s"), dir);
  EXPECT_NE(r.exit_code, 0);
  const std::string index = pg::testing::read_file(dir / "s" / "index.csv");
  EXPECT_NE(
      index.find("parameters.cylinder_length_ratio = 1e+308 gives bore.cylinder_length = inf mm"),
      std::string::npos)
      << index << r.err;
  pg::testing::write_file(dir / "nan_ratio.toml", "[sweep]\nname = \"ratio\"\nbase = '" +
                                                      baseline_case().string() +
                                                      "'\n[parameters]\ncylinder_length_ratio = "
                                                      "[\"nan\"]\n");
  r = run_cli("sweep " + quoted(dir / "nan_ratio.toml") + " --quiet --out " + quoted(dir / "s2"),
              dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(pg::testing::read_file(dir / "s2" / "index.csv").find("must be a finite number"),
            std::string::npos)
      << r.err;
}

// Issue 15, defect 15: `check > /dev/full` is a failure (exit 1, with the reason), not 0.
TEST(Cli, StandardOutputThatCannotBeWrittenIsAFailure) {
  if (!std::filesystem::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const auto dir = scratch_dir("cli-dev-full");
  const auto err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + PG_BINARY + "' check " + quoted(baseline_case()) +
                          " >/dev/full 2>" + quoted(err);
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(pg::testing::read_file(err).find("cannot write the standard output"), std::string::npos)
      << pg::testing::read_file(err);
}
