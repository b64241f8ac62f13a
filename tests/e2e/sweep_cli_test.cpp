// `pistongap sweep` end to end at a coarse mesh: a grid run locally with -j 2 and under
// mpirun -np 2 gives identical index rows; a sweep killed with SIGKILL and resumed loses
// nothing and duplicates nothing; an invalid case is recorded and the rest finish;
// sweep-file errors name the key.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;
using pg::testing::write_file;

namespace fs = std::filesystem;

namespace {

// These tests check the sweep machinery, not the physics: a coarse mesh, the quasistatic
// model and 2° samples keep a case to a fraction of a second (seconds under ASan).
std::string sweep_text(const std::string& params, const std::string& extra = "") {
  return "[sweep]\nname = \"e2e\"\nbase = '" + baseline_case().string() +
         "'\nset = [\"film.elements_circumferential=12\", \"film.elements_axial=8\", "
         "'dynamics.model=\"quasistatic\"', 'output.sample_interval=\"2 deg\"'" +
         extra + "]\n[parameters]\n" + params;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The index rows without the last column (wall time, which differs between runs).
std::vector<std::string> rows_without_wall_time(const fs::path& index_csv) {
  std::vector<std::string> rows;
  for (const auto& l : lines_of(read_file(index_csv))) rows.push_back(l.substr(0, l.rfind(',')));
  return rows;
}

// Complete cases: renamed folders with their record (a temporary .<id>.tmp-<pid> folder
// gets its record just before the rename and is still in flight).
int completed_cases(const fs::path& out) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "cases", ec)) {
    if (e.path().filename().string().front() != '.' && fs::exists(e.path() / "sweep_case.json"))
      ++n;
  }
  return n;
}

}  // namespace

TEST(SweepCli, LocalPoolAndMpiGiveIdenticalIndexRows) {
  const auto dir = scratch_dir("sweep-mpi");
  // Cases that become periodic in 2–3 revolutions (α_L = 0 would take 7).
  write_file(dir / "grid.toml", sweep_text("pump.tilt = ['12 deg', '14 deg']\n"
                                           "cylinder_length_ratio = [0.75, 1.0]\n"));
  const auto local = run_cli(
      "sweep " + quoted(dir / "grid.toml") + " -j 2 --quiet --out " + quoted(dir / "local"), dir);
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const std::string as_root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  // Under ASan, OpenMPI's own allocations (MPI_Init state never freed, MCA components
  // unloaded before the leak check) are reported as leaks and fail the ranks: leak
  // detection is off for the MPI-launched processes only; the local run above keeps it,
  // and every other ASan check stays on.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 mpirun" + as_root +
                          " --oversubscribe -np 2 '" + std::string(PG_BINARY) + "' sweep " +
                          quoted(dir / "grid.toml") + " --quiet --out " + quoted(dir / "mpi") +
                          " > " + quoted(dir / "mpi.log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "mpi.log");
  const auto a = rows_without_wall_time(dir / "local" / "index.csv");
  const auto b = rows_without_wall_time(dir / "mpi" / "index.csv");
  ASSERT_EQ(a.size(), 5u);  // header + 4 cases
  EXPECT_EQ(a, b);
  // Each case folder is a complete run folder; no temporary folder is left.
  for (const char* id : {"c000", "c001", "c002", "c003"}) {
    for (const char* f :
         {"summary.json", "timeseries.csv", "case.resolved.toml", "sweep_case.json"})
      EXPECT_TRUE(fs::exists(dir / "mpi" / "cases" / id / f)) << id << "/" << f;
  }
  for (const auto& e : fs::directory_iterator(dir / "local" / "cases"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const auto index = nlohmann::json::parse(read_file(dir / "local" / "index.json"));
  ASSERT_EQ(index["rows"].size(), 4u);
  EXPECT_EQ(index["rows"][3]["pump.tilt"], "14 deg");
  EXPECT_EQ(index["rows"][3]["cylinder_length_ratio"], "1");
  EXPECT_EQ(index["rows"][3]["status"], "converged");
  EXPECT_TRUE(index["rows"][3]["statistics"].contains("moft_min"));
  // Comparison plots of the sweep folder.
  const auto p = run_cli("plot " + quoted(dir / "local"), dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const std::pair<const char*, const char*> figures[] = {
      {"sweep_gap_length", "(paper Fig. 13b/c)"},
      {"sweep_tilt_eccentricity", "(paper Figs. 14, 17)"},
      {"sweep_moft_friction_power_leakage", "(paper Figs. 14, 17)"},
      {"sweep_leakage", "(paper Fig. 16)"},
      {"sweep_mixed_lubrication", "(paper Fig. 15)"},
      {"sweep_means", "Revolution means against the swept parameter"}};
  for (const auto& [stem, title] : figures) {
    const std::string png = read_file(dir / "local" / "figures" / (std::string(stem) + ".png"));
    EXPECT_GT(png.size(), 15000u) << stem;  // a drawn figure, not an empty canvas
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << stem;
    const std::string svg = read_file(dir / "local" / "figures" / (std::string(stem) + ".svg"));
    EXPECT_NE(svg.find(title), std::string::npos) << stem;
    EXPECT_NE(svg.find("γ = 14 deg"), std::string::npos) << stem << ": case labels";
  }
  EXPECT_NE(read_file(dir / "local" / "report.md").find("| c003 |"), std::string::npos);
}

TEST(SweepCli, KilledWithSigkillThenResumedLosesAndDuplicatesNothing) {
  const auto dir = scratch_dir("sweep-kill");
  write_file(
      dir / "six.toml",
      sweep_text("bore.clearance = ['12 um', '13 um', '14 um', '15 um', '16 um', '17 um']\n"));
  const auto out = dir / "out";
  // Start the sweep as a child process of the test, so that it can be killed.
  std::vector<std::string> args = {
      PG_BINARY, "sweep", (dir / "six.toml").string(), "-j", "2", "--quiet", "--out", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, PG_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  // Kill it as soon as the first case is complete: the others are in flight or pending.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (completed_cases(out) < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const int before = completed_cases(out);
  ASSERT_GE(before, 1);
  ASSERT_LT(before, 6) << "the sweep finished before it was killed; the test proves nothing";
  // Remember the completed cases, to check that resuming leaves them alone. A staged
  // folder (.cNNN.tmp-PID) may hold its record already if the kill came just before its
  // rename: that case is not complete, and resuming rightly runs it again.
  std::map<std::string, std::string> records;
  for (const auto& e : fs::directory_iterator(out / "cases")) {
    if (e.path().filename().string().front() != '.' && fs::exists(e.path() / "sweep_case.json"))
      records[e.path().filename().string()] = read_file(e.path() / "sweep_case.json");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // children die with it
  // Without --resume the folder is refused.
  const auto refused = run_cli("sweep " + quoted(dir / "six.toml") + " --out " + quoted(out), dir);
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;
  const auto resumed =
      run_cli("sweep " + quoted(dir / "six.toml") + " -j 2 --resume --out " + quoted(out), dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(before) + " skipped"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(completed_cases(out), 6);
  for (const auto& [id, text] : records)
    EXPECT_EQ(read_file(out / "cases" / id / "sweep_case.json"), text) << id << " was rerun";
  const auto index = nlohmann::json::parse(read_file(out / "index.json"));
  ASSERT_EQ(index["rows"].size(), 6u);
  std::set<std::string> ids;
  for (const auto& r : index["rows"]) {
    ids.insert(r["id"].get<std::string>());
    EXPECT_EQ(r["status"], "converged") << r["id"];
  }
  EXPECT_EQ(ids.size(), 6u);  // each case once
  for (const auto& e : fs::directory_iterator(out / "cases"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_EQ(lines_of(read_file(out / "index.csv")).size(), 7u);
}

TEST(SweepCli, AnInvalidCaseIsRecordedAndTheOthersFinish) {
  const auto dir = scratch_dir("sweep-invalid");
  write_file(dir / "s.toml", sweep_text("bore.clearance = ['15 um', '-5 um', '20 um']\n"));
  const auto r =
      run_cli("sweep " + quoted(dir / "s.toml") + " -j 2 --out " + quoted(dir / "out"), dir);
  EXPECT_EQ(r.exit_code, 1);  // the sweep completes but says a case failed
  EXPECT_NE(r.err.find("case c001 invalid"), std::string::npos) << r.err;
  const auto index = nlohmann::json::parse(read_file(dir / "out" / "index.json"));
  ASSERT_EQ(index["rows"].size(), 3u);
  EXPECT_EQ(index["rows"][0]["status"], "converged");
  EXPECT_EQ(index["rows"][1]["status"], "invalid");
  EXPECT_NE(index["rows"][1]["reason"].get<std::string>().find("bore.clearance"), std::string::npos)
      << index["rows"][1]["reason"];
  EXPECT_EQ(index["rows"][2]["status"], "converged");
}

TEST(SweepCli, SweepFileErrorsNameTheKeyAndWriteNothing) {
  const auto dir = scratch_dir("sweep-errors");
  struct Bad {
    const char* name;
    std::string text;
    const char* expect;
  } bad[] = {
      {"unknown", sweep_text("pump.tlit = ['10 deg']\n"), "parameters.pump.tlit"},
      {"empty", sweep_text("pump.tilt = []\n"),
       "parameters.pump.tilt: the list of values is empty"},
      {"syntax", "[sweep\nbase = 1\n", "invalid sweep"},
      {"nobase", "[sweep]\nname = 'x'\n[parameters]\npump.tilt = ['10 deg']\n", "sweep.base"},
  };
  for (const auto& b : bad) {
    const auto file = dir / (std::string(b.name) + ".toml");
    write_file(file, b.text);
    const auto out = dir / (std::string("out-") + b.name);
    const auto r = run_cli("sweep " + quoted(file) + " --out " + quoted(out), dir);
    EXPECT_EQ(r.exit_code, 3) << b.name;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << b.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.name;
  }
  const auto r = run_cli("sweep " + quoted(dir / "missing.toml"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

namespace {

fs::path case_folder(const fs::path& out, const std::string& id) { return out / "cases" / id; }

void edit_json(const fs::path& file, const std::function<void(nlohmann::json&)>& edit) {
  auto j = nlohmann::json::parse(read_file(file));
  edit(j);
  write_file(file, j.dump(2) + "\n");
}

}  // namespace

// Issue 15, defect 7: --resume trusts no case folder: a summary that is missing, truncated or
// of another case, a record with wrong types, a case killed by a signal are all run again; a
// failed case only with --retry-failed. The index is rebuilt from the folders.
TEST(SweepCli, ResumeRevalidatesEveryCaseAndRerunsTheDamagedOnes) {
  const auto dir = scratch_dir("sweep-damage");
  write_file(dir / "six.toml",
             sweep_text("bore.clearance = ['12 um', '13 um', '14 um', '15 um', '16 um', "
                        "'17 um']\n"));
  const auto out = dir / "out";
  const auto first =
      run_cli("sweep " + quoted(dir / "six.toml") + " -j 2 --quiet --out " + quoted(out), dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  edit_json(case_folder(out, "c000") / "summary.json",
            [](nlohmann::json& j) { j["case_hash"] = "fnv1a64:0000000000000000"; });
  fs::remove(case_folder(out, "c001") / "summary.json");
  const std::string s2 = read_file(case_folder(out, "c002") / "summary.json");
  write_file(case_folder(out, "c002") / "summary.json", s2.substr(0, s2.size() / 2));
  edit_json(case_folder(out, "c003") / "sweep_case.json",
            [](nlohmann::json& j) { j["status"] = 5; });
  edit_json(case_folder(out, "c004") / "sweep_case.json", [](nlohmann::json& j) {
    j["status"] = "failed";
    j["exit_code"] = 137;
  });
  edit_json(case_folder(out, "c005") / "sweep_case.json", [](nlohmann::json& j) {
    j["status"] = "failed";
    j["exit_code"] = 1;
    j["reason"] = "made to fail by the test";
  });
  const auto resumed =
      run_cli("sweep " + quoted(dir / "six.toml") + " -j 2 --resume --out " + quoted(out), dir);
  EXPECT_EQ(resumed.exit_code, 1) << "c005 stays failed without --retry-failed\n" << resumed.err;
  for (const char* expected :
       {"case c000: run again: its summary.json is of another case (case_hash differs)",
        "case c001: run again: its summary.json is missing",
        "case c002: run again: its summary.json is unreadable",
        "case c003: run again: its sweep_case.json does not hold a valid record",
        "case c004: run again: its process was killed (exit code 137)", "1 skipped"}) {
    EXPECT_NE(resumed.err.find(expected), std::string::npos) << expected << "\n" << resumed.err;
  }
  auto index = nlohmann::json::parse(read_file(out / "index.json"));
  ASSERT_EQ(index["rows"].size(), 6u);
  for (const auto& r : index["rows"]) {
    EXPECT_EQ(r["status"], r["id"] == "c005" ? "failed" : "converged") << r["id"];
  }
  EXPECT_EQ(index["rows"][5]["reason"], "made to fail by the test");
  const auto retried = run_cli(
      "sweep " + quoted(dir / "six.toml") + " -j 2 --resume --retry-failed --out " + quoted(out),
      dir);
  EXPECT_EQ(retried.exit_code, 0) << retried.err;
  EXPECT_NE(retried.err.find("case c005: run again: it failed (--retry-failed)"), std::string::npos)
      << retried.err;
  index = nlohmann::json::parse(read_file(out / "index.json"));
  for (const auto& r : index["rows"]) EXPECT_EQ(r["status"], "converged") << r["id"];
  // --retry-failed means nothing without --resume.
  const auto alone = run_cli(
      "sweep " + quoted(dir / "six.toml") + " --retry-failed --out " + quoted(dir / "other"), dir);
  EXPECT_EQ(alone.exit_code, 3);
  EXPECT_NE(alone.err.find("--retry-failed: only with --resume"), std::string::npos) << alone.err;
}

// Issue 15, defect 7: a second sweep on a folder in use is refused at once (and deletes
// nothing of the live one); SIGINT stops the sweep, its running cases record "interrupted",
// and --resume runs them again (stopped in turn by SIGTERM: the cases never end by
// themselves, so that the signals always meet them mid-run, also under the sanitizers).
TEST(SweepCli, ASecondSweepIsRefusedAndASignalLeavesAResumableFolder) {
  const auto dir = scratch_dir("sweep-signal");
  write_file(dir / "three.toml",
             sweep_text("bore.clearance = ['12 um', '13 um', '14 um']\n",
                        ", 'dynamics.model=\"dynamic\"', 'periodic.max_revolutions=100000', "
                        "'periodic.tolerance=1e-14'"));
  const auto out = dir / "out";
  // Both workers are computing: two staging folders of case runs.
  auto two_running = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "cases", ec)) {
      if (e.path().filename().string().find(".partial-") != std::string::npos) ++n;
    }
    return n == 2;
  };
  const pg::testing::Background sweep = pg::testing::spawn_cli(
      {"sweep", (dir / "three.toml").string(), "-j", "2", "--quiet", "--out", out.string()}, dir,
      "sweep");
  ASSERT_GT(sweep.pid, 0);
  ASSERT_TRUE(pg::testing::wait_until(two_running));
  const auto second =
      run_cli("sweep " + quoted(dir / "three.toml") + " --resume --out " + quoted(out), dir);
  EXPECT_EQ(second.exit_code, 3);
  EXPECT_NE(second.err.find("is being written by another pistongap process"), std::string::npos)
      << second.err;
  EXPECT_TRUE(two_running()) << "the refused sweep touched the live one's folders";
  ::kill(sweep.pid, SIGINT);
  EXPECT_EQ(pg::testing::wait_exit(sweep), 130) << read_file(sweep.err);
  EXPECT_NE(read_file(sweep.err).find("continue it with --resume"), std::string::npos);
  auto index = nlohmann::json::parse(read_file(out / "index.json"));
  ASSERT_EQ(index["rows"].size(), 2u) << "the third case never started";
  for (const auto& r : index["rows"]) EXPECT_EQ(r["status"], "interrupted") << r["id"];
  for (const auto& e : fs::directory_iterator(out / "cases")) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path() << " left behind";
  }
  // --resume runs both interrupted cases again.
  const pg::testing::Background resumed = pg::testing::spawn_cli(
      {"sweep", (dir / "three.toml").string(), "-j", "2", "--resume", "--out", out.string()}, dir,
      "resumed");
  ASSERT_TRUE(pg::testing::wait_until(two_running));
  ::kill(resumed.pid, SIGTERM);
  EXPECT_EQ(pg::testing::wait_exit(resumed), 143) << read_file(resumed.err);
  const std::string err = read_file(resumed.err);
  EXPECT_NE(err.find("case c000: run again: it was interrupted"), std::string::npos) << err;
  EXPECT_NE(err.find("case c001: run again: it was interrupted"), std::string::npos) << err;
  index = nlohmann::json::parse(read_file(out / "index.json"));
  ASSERT_EQ(index["rows"].size(), 2u);
  for (const auto& r : index["rows"]) EXPECT_EQ(r["status"], "interrupted") << r["id"];
}
