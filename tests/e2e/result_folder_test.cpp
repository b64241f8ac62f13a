// The result-folder contract (docs/user-guide.md) under faults: reruns, concurrent writers,
// signals, a file, a read-only and a full file system in place of the target. Each test is
// a reproducer of issue 15; the folder is always either complete and of one run, or marked
// interrupted/failed, and never a mix.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "e2e/run_cli.hpp"

using pg::testing::Background;
using pg::testing::baseline_case;
using pg::testing::count_prefixed;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;
using pg::testing::spawn_cli;
using pg::testing::wait_exit;
using pg::testing::wait_until;

namespace fs = std::filesystem;

namespace {

// Coarse and quasistatic: a finished run takes a fraction of a second.
const std::vector<std::string> kQuick = {
    "--set", "film.elements_circumferential=12", "--set",  "film.elements_axial=8",
    "--set", "dynamics.model=\"quasistatic\"",   "--quiet"};
// A run that does not end by itself for minutes: signals and concurrent writers meet it
// mid-run (its revolutions take 0.1 s each in release, about a second under ASan).
const std::vector<std::string> kLong = {
    "--set",  "film.elements_circumferential=12", "--set", "film.elements_axial=8",
    "--set",  "periodic.max_revolutions=100000",  "--set", "periodic.tolerance=1e-14",
    "--quiet"};

std::vector<std::string> run_args(const fs::path& out, const std::vector<std::string>& extra,
                                  const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = {"run", baseline_case().string()};
  a.insert(a.end(), extra.begin(), extra.end());
  a.insert(a.end(), more.begin(), more.end());
  a.emplace_back("--out");
  a.push_back(out.string());
  return a;
}

std::string shell_args(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += " " + pg::testing::quoted(fs::path(a));
  return s;
}

int run_now(const std::vector<std::string>& args, const fs::path& scratch,
            pg::testing::CliResult* result = nullptr) {
  const auto r = run_cli(shell_args(args).substr(1), scratch);
  if (result != nullptr) *result = r;
  return r.exit_code;
}

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

// The run is computing: its staging folder exists and one revolution has been started.
bool computing(const fs::path& out) {
  return count_prefixed(out.parent_path(), "." + out.filename().string() + ".partial-") == 1;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A small tmpfs at `dir` (root and CAP_SYS_ADMIN needed): the fault tests of a read-only
// and a full file system run only where one can be mounted.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& options) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    if (!mounted_) why_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  void remount(const std::string& options) {
    ASSERT_EQ(::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT, options.c_str()), 0)
        << std::strerror(errno);
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace

// Issue 15, defect 2: a rerun into a result folder is refused and leaves it as it was.
TEST(ResultFolder, ARerunIntoAResultIsRefusedAndChangesNothing) {
  const auto dir = scratch_dir("rf-rerun");
  const auto out = dir / "out";
  ASSERT_EQ(run_now(run_args(out, kQuick), dir), 0);
  const std::string before = read_file(out / "summary.json");
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(out, kQuick, {"--set", "pump.tilt=\"14 deg\""}), dir, &r), 3);
  EXPECT_NE(r.err.find("already holds a result; pass --overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(out / "summary.json"), before);
  EXPECT_EQ(count_prefixed(dir, ".out."), 0) << "no staging folder or lock is left";
}

// Issue 15, defect 2: --overwrite replaces the folder whole: no snapshot of the old run stays.
TEST(ResultFolder, OverwriteReplacesTheFolderWhole) {
  const auto dir = scratch_dir("rf-overwrite");
  const auto out = dir / "out";
  ASSERT_EQ(run_now(run_args(out, kQuick, {"--set", "output.snapshot_angles=[\"14 deg\"]"}), dir),
            0);
  ASSERT_TRUE(fs::exists(out / "snapshots" / "film_14deg.csv"));
  ASSERT_EQ(run_now(run_args(out, kQuick,
                             {"--set", "output.snapshot_angles=[\"10 deg\"]", "--overwrite"}),
                    dir),
            0);
  EXPECT_FALSE(fs::exists(out / "snapshots" / "film_14deg.csv")) << "a stale snapshot stayed";
  EXPECT_TRUE(fs::exists(out / "snapshots" / "film_10deg.csv"));
  const auto s = summary_of(out);
  ASSERT_EQ(s["snapshots"].size(), 2u);
  EXPECT_EQ(s["snapshots"][0]["label"], "10deg");
  EXPECT_NE(s["command"].get<std::string>().find("10 deg"), std::string::npos);
  // --overwrite replaces only result folders: an unrelated non-empty folder is refused.
  fs::create_directories(dir / "mine");
  pg::testing::write_file(dir / "mine" / "notes.txt", "keep me\n");
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(dir / "mine", kQuick, {"--overwrite"}), dir, &r), 3);
  EXPECT_NE(r.err.find("is not a pistongap result folder"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "mine" / "notes.txt"), "keep me\n");
}

// Issue 15, defect 5: --out naming a file is refused before anything is computed.
TEST(ResultFolder, AFileAsTargetIsRefusedAtOnce) {
  const auto dir = scratch_dir("rf-file");
  pg::testing::write_file(dir / "plain.txt", "x\n");
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(dir / "plain.txt", kLong), dir, &r), 3);
  EXPECT_NE(r.err.find("exists and is not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "plain.txt"), "x\n");
}

// Issue 15, defect 3: a second writer is refused at once while the first runs.
TEST(ResultFolder, ASecondWriterIsRefusedAtOnce) {
  const auto dir = scratch_dir("rf-lock");
  const auto out = dir / "out";
  const Background first = spawn_cli(run_args(out, kLong), dir, "first");
  ASSERT_GT(first.pid, 0);
  ASSERT_TRUE(wait_until([&] { return computing(out); }));
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(out, kQuick, {"--overwrite"}), dir, &r), 3);
  EXPECT_NE(r.err.find("is being written by another pistongap process"), std::string::npos)
      << r.err;
  ::kill(first.pid, SIGTERM);
  EXPECT_EQ(wait_exit(first), 143);
  EXPECT_EQ(summary_of(out)["status"], "interrupted");
}

// Issue 15, defect 4: SIGINT and SIGTERM end the run cleanly: what was computed is written
// with status "interrupted", the reason and how far it got; exit code 128 + the signal.
// SIGHUP too (a closed terminal): until 2026-12-22 it killed the run and left the staging
// folder and the lock.
TEST(ResultFolder, SigintAndSigtermMarkTheFolderInterrupted) {
  for (const auto& [sig, name] :
       {std::pair{SIGINT, "SIGINT"}, std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGHUP, "SIGHUP"}}) {
    const auto dir = scratch_dir(std::string("rf-") + name);
    const auto out = dir / "out";
    const Background run = spawn_cli(run_args(out, kLong), dir, "run");
    ASSERT_GT(run.pid, 0);
    ASSERT_TRUE(wait_until([&] { return computing(out); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(run.pid, sig);
    EXPECT_EQ(wait_exit(run), 128 + sig) << read_file(run.err);
    const auto s = summary_of(out);
    EXPECT_EQ(s["status"], "interrupted") << name;
    EXPECT_NE(s["failure"].get<std::string>().find(std::string("interrupted by ") + name),
              std::string::npos)
        << s["failure"];
    EXPECT_NE(s["failure"].get<std::string>().find("during revolution"), std::string::npos);
    EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
    EXPECT_TRUE(fs::exists(out / "case.resolved.toml"));
    // No snapshot solves after a stop request (minutes each with a fine coupled film).
    EXPECT_TRUE(s["snapshots"].empty()) << s["snapshots"];
    EXPECT_NE(s["snapshots_note"].get<std::string>().find("interrupted"), std::string::npos);
    EXPECT_EQ(count_prefixed(dir, ".out."), 0) << "staging folder or lock left behind";
    EXPECT_NE(read_file(run.err).find("interrupted"), std::string::npos);
  }
}

// The same request delivered twice at once (`timeout` signals the command, then its process
// group) is one stop, not a stop and a kill: the folder is written as for one signal (until
// 2026-12-17 the second killed the run, leaving an empty staging folder).
TEST(ResultFolder, ARepeatedSignalWithinASecondIsOneStop) {
  const auto dir = scratch_dir("rf-twice");
  const auto out = dir / "out";
  const Background run = spawn_cli(run_args(out, kLong), dir, "run");
  ASSERT_GT(run.pid, 0);
  ASSERT_TRUE(wait_until([&] { return computing(out); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(run.pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(run.pid, SIGTERM);
  EXPECT_EQ(wait_exit(run), 143) << read_file(run.err);
  EXPECT_EQ(summary_of(out)["status"], "interrupted");
  EXPECT_EQ(count_prefixed(dir, ".out."), 0) << "staging folder or lock left behind";
}

// Issue 15, defect 4: SIGKILL cannot be handled: the older result stays whole (it is the last
// complete one) and the next writer removes the killed run's staging folder.
TEST(ResultFolder, SigkillLeavesTheOlderResultWholeAndTheNextRunCleansUp) {
  const auto dir = scratch_dir("rf-sigkill");
  const auto out = dir / "out";
  ASSERT_EQ(run_now(run_args(out, kQuick), dir), 0);
  const std::string before = read_file(out / "summary.json");
  const auto files_before = names_in(out);
  const Background run = spawn_cli(run_args(out, kLong, {"--overwrite"}), dir, "run");
  ASSERT_TRUE(wait_until([&] { return computing(out); }));
  ::kill(run.pid, SIGKILL);
  EXPECT_EQ(wait_exit(run), 128 + SIGKILL);
  EXPECT_EQ(read_file(out / "summary.json"), before);
  EXPECT_EQ(names_in(out), files_before);
  EXPECT_EQ(count_prefixed(dir, ".out.partial-"), 1) << "the killed run's staging folder";
  pg::testing::CliResult r;
  auto args = run_args(out, kQuick, {"--overwrite"});
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  ASSERT_EQ(run_now(args, dir, &r), 0) << r.err;
  EXPECT_NE(r.err.find("left by an earlier run that was killed"), std::string::npos) << r.err;
  EXPECT_EQ(count_prefixed(dir, ".out."), 0);
  EXPECT_EQ(summary_of(out)["status"], "converged");
}

// Issue 15, defect 5: a read-only file system is found before anything is computed.
// A terminal or pipe that goes away mid-run (a closed ssh session, `| head`): the messages
// are dropped, and the run still computes and writes its folder whole. Until 2026-12-24 the
// first failed write of the progress (fmt::print throws, or SIGPIPE's default action) ended
// the run and removed its staging folder: an 80 × 80 EHD run lost 37 minutes that way.
TEST(ResultFolder, AClosedOutputPipeDoesNotEndTheRun) {
  const auto dir = scratch_dir("rf-pipe");
  const auto out = dir / "out";
  std::vector<std::string> args = {"run",   baseline_case().string(),
                                   "--set", "film.elements_circumferential=12",
                                   "--set", "film.elements_axial=8",
                                   "--set", "dynamics.model=\"quasistatic\"",
                                   "--out", out.string()};
  // The reader (head -c 0) is gone before the run starts; stdout and stderr both go to it.
  const auto code_file = dir / "code.txt";
  const std::string cmd = "( sleep 0.3; '" + std::string(PG_BINARY) + "'" + shell_args(args) +
                          " 2>&1; echo $? > '" + code_file.string() + "' ) | head -c 0";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // Exit 1: the results on standard output could not be written (main.cpp: output that
  // could not be written is a failure), not 141 (killed by SIGPIPE).
  EXPECT_EQ(read_file(code_file), "1\n");
  const auto s = summary_of(out);
  EXPECT_EQ(s["status"], "converged");
  EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(s["snapshots"].empty());
  EXPECT_EQ(count_prefixed(dir, ".out."), 0) << "staging folder or lock left behind";
}

TEST(ResultFolder, AReadOnlyTargetIsRefusedBeforeComputing) {
  const auto dir = scratch_dir("rf-readonly");
  Tmpfs ro(dir / "ro", "ro,size=1m");
  if (!ro.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << ro.why() << ")";
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(dir / "ro" / "out", kLong), dir, &r), 3);
  EXPECT_NE(r.err.find("Read-only file system"), std::string::npos) << r.err;
}

// Issue 15, defects 1 and 5: too little space is found before computing; a disk that fills
// up while the results are written leaves the older result whole, never a mix.
TEST(ResultFolder, AFullDiskNeverMixesTwoRuns) {
  const auto dir = scratch_dir("rf-full");
  Tmpfs small(dir / "small", "size=4m");
  if (!small.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << small.why() << ")";
  const auto out = dir / "small" / "out";
  ASSERT_EQ(run_now(run_args(out, kQuick), dir), 0);
  const std::string before = read_file(out / "summary.json");
  // A 60 × 60 mesh needs more than the file system has: refused before computing.
  pg::testing::CliResult r;
  EXPECT_EQ(run_now(run_args(out, kQuick,
                             {"--set", "film.elements_circumferential=60", "--set",
                              "film.elements_axial=60", "--overwrite"}),
                    dir, &r),
            3);
  EXPECT_NE(r.err.find("the results need about"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(out / "summary.json"), before);
  // The space is there at the start, then taken while the run computes.
  const Background run = spawn_cli(run_args(out, kLong, {"--overwrite"}), dir, "run");
  ASSERT_TRUE(wait_until([&] { return computing(out); }));
  {
    std::ofstream filler(dir / "small" / "filler", std::ios::binary);
    const std::string block(1 << 16, 'x');
    while (filler.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
  }
  ::kill(run.pid, SIGTERM);
  EXPECT_EQ(wait_exit(run), 1);
  const std::string err = read_file(run.err);
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find("is unchanged"), std::string::npos) << err;
  EXPECT_EQ(read_file(out / "summary.json"), before) << "the older result was touched";
  EXPECT_EQ(count_prefixed(dir / "small", ".out."), 0) << "staging folder or lock left behind";
}
