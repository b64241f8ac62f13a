#include "study/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/run_status.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/result_folder.hpp"
#include "pump/kinematics.hpp"
#include "sim/outputs.hpp"

namespace pg::study {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;

namespace {

// The index column of a summary statistic: "<column>_<statistic>".
std::string statistic_key(const std::string& column, const std::string& statistic) {
  std::string key = column;
  key += '_';
  key += statistic;
  return key;
}

// Index columns from each case's summary.json statistics: (quantity, statistic), from the
// output table's index flags (sim/outputs.hpp).
const std::vector<std::pair<std::string, std::string>>& index_statistics() {
  static const std::vector<std::pair<std::string, std::string>> cols = [] {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& q : sim::output_quantities()) {
      if (q.uses & sim::kIndexMin) v.emplace_back(q.name, "min");
      if (q.uses & sim::kIndexMean) v.emplace_back(q.name, "mean");
      if (q.uses & sim::kIndexMax) v.emplace_back(q.name, "max");
    }
    return v;
  }();
  return cols;
}

ordered_json sweep_description(const Sweep& s) {
  ordered_json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["base_case"] = fs::absolute(s.base_case).lexically_normal().string();
  j["combine"] = s.combine;
  j["fixed_overrides"] = s.fixed;
  ordered_json params = ordered_json::array();
  for (const auto& p : s.parameters) params.push_back({{"key", p.key}, {"values", p.display}});
  j["parameters"] = params;
  ordered_json cases = ordered_json::array();
  for (const auto& c : s.cases) {
    ordered_json v = ordered_json::object();
    for (const auto& [k, d] : c.values) v[k] = d;
    cases.push_back({{"id", c.id}, {"values", v}});
  }
  j["cases"] = cases;
  return j;
}

fs::path case_dir(const fs::path& out, const SweepCase& c) { return out / "cases" / c.id; }

// The last "error:" line of a run log (the reason a child gave), else its last line.
std::string reason_from_log(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("error:", 0) == 0) {
      error = line.substr(7);
    } else if (!error.empty() && line.rfind("  ", 0) == 0 &&
               line.find("partial results") == std::string::npos) {
      error += " " + line.substr(line.find_first_not_of(' '));
    }
  }
  return error.empty() ? last : error;
}

struct Child {
  pid_t pid = -1;
  const SweepCase* c = nullptr;
  fs::path tmp;
  std::vector<std::string> overrides;
  std::chrono::steady_clock::time_point start;
};

void write_case_record(const fs::path& tmp, const Sweep& s, const SweepCase& c,
                       const std::vector<std::string>& overrides, RunStatus status,
                       const std::string& reason, int exit_code, double wall) {
  ordered_json j;
  j["id"] = c.id;
  j["index"] = c.index;
  ordered_json v = ordered_json::object();
  for (const auto& [k, d] : c.values) v[k] = d;
  j["values"] = v;
  j["base_case"] = fs::absolute(s.base_case).lexically_normal().string();
  j["overrides"] = overrides;
  j["status"] = to_string(status);
  j["reason"] = reason;
  j["exit_code"] = exit_code;
  j["wall_time_s"] = wall;
  io::write_text_atomically(tmp / "sweep_case.json", j.dump(2) + "\n");
}

// Completes a case: its record, then the atomic rename of the temporary folder.
void finish_case(const fs::path& tmp, const fs::path& final_dir) {
  std::error_code ec;
  fs::remove_all(final_dir, ec);  // a stale incomplete folder cannot exist; be safe anyway
  fs::rename(tmp, final_dir);
}

// The case's run writes the folder `tmp` (a result folder of its own: staged, renamed into
// place) and its log beside it; finish_case moves the log in.
fs::path log_of(const fs::path& tmp) {
  std::string name = tmp.filename().string();
  name.replace(name.find(".tmp-"), 5, ".log-");
  return tmp.parent_path() / name;
}

pid_t spawn(const std::string& exe, const Sweep& s, const std::vector<std::string>& overrides,
            const fs::path& tmp) {
  std::vector<std::string> args = {exe, "run", s.base_case.string()};
  for (const auto& o : overrides) {
    args.emplace_back("--set");
    args.push_back(o);
  }
  args.emplace_back("--out");
  args.push_back(tmp.string());
  args.emplace_back("--quiet");
  const std::string log = log_of(tmp).string();
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw SolverError(fmt::format("sweep: fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    // The child dies with the sweep (a killed sweep loses only the cases in flight).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    // If the sweep died between fork() and prctl(), no signal will come: leave now.
    if (::getppid() != parent) ::_exit(137);
    // A process group of its own: a Ctrl-C at the terminal reaches the sweep alone, which
    // passes it on once (a second SIGINT would end the case without its results).
    ::setpgid(0, 0);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) {
      ::dup2(in, 0);
      ::close(in);
    }
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "error: cannot run %s: %s\n", exe.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

RunStatus status_of_run(const fs::path& tmp, int exit_code, std::string& reason) {
  const fs::path summary = tmp / "summary.json";
  if (exit_code == kExitInvalidInput) {
    reason = reason_from_log(tmp / "run.log");
    return RunStatus::kInvalid;
  }
  if (fs::exists(summary)) {
    try {
      const auto j = nlohmann::json::parse(io::read_text_file(summary, "sweep"));
      reason = j.value("failure", "");
      return parse_run_status(j.value("status", "")).value_or(RunStatus::kFailed);
    } catch (const std::exception&) {
    }
  }
  reason = reason_from_log(tmp / "run.log");
  if (exit_code > 128 && reason.empty()) {
    const int sig = exit_code - 128;
    const char* name = ::sigabbrev_np(sig);
    reason = fmt::format("the case process was killed by signal {}{}", sig,
                         name != nullptr ? fmt::format(" (SIG{})", name) : std::string());
  }
  if (reason.empty()) reason = fmt::format("the case process ended with code {}", exit_code);
  return RunStatus::kFailed;
}

}  // namespace

void prepare_sweep_folder(const Sweep& s, const RunnerOptions& o) {
  const fs::path desc = o.out_dir / "sweep.json";
  const ordered_json mine = sweep_description(s);
  if (fs::exists(desc)) {
    if (!o.resume) {
      throw InputError(fmt::format(
          "--out: {} already holds a sweep; pass --resume to continue it, or choose another "
          "folder",
          o.out_dir.string()));
    }
    ordered_json theirs;
    try {
      theirs = ordered_json::parse(io::read_text_file(desc, "sweep"));
    } catch (const std::exception& e) {
      throw InputError(fmt::format("--resume: {} is malformed: {}", desc.string(), e.what()));
    }
    if (theirs["cases"] != mine["cases"] || theirs["base_case"] != mine["base_case"] ||
        theirs["fixed_overrides"] != mine["fixed_overrides"]) {
      throw InputError(fmt::format(
          "--resume: the sweep in {} has different cases than {}; resume it with the same "
          "sweep file, or choose another --out",
          o.out_dir.string(), s.file.string()));
    }
  } else if (fs::exists(o.out_dir) && !fs::is_empty(o.out_dir)) {
    throw InputError(
        fmt::format("--out: {} exists and is not a sweep folder; choose a new or empty folder",
                    o.out_dir.string()));
  }
  fs::create_directories(o.out_dir / "cases");
  // Cases in flight when a previous sweep was killed: start them again.
  for (const auto& e : fs::directory_iterator(o.out_dir / "cases")) {
    const std::string n = e.path().filename().string();
    if (n.rfind('.', 0) == 0 &&
        (n.find(".tmp-") != std::string::npos || n.find(".log-") != std::string::npos)) {
      fs::remove_all(e.path());
    }
  }
  io::write_text_atomically(desc, mine.dump(2) + "\n");
  fs::copy_file(s.file, o.out_dir / "sweep.toml", fs::copy_options::overwrite_existing);
}

namespace {

// The JSON file `name` of a case folder; none, with `problem` said, if it is missing
// (`missing`) or does not parse.
std::optional<ordered_json> case_json(const fs::path& dir, const std::string& name,
                                      const std::string& missing, std::string& problem) {
  std::error_code ec;
  if (!fs::exists(dir / name, ec)) {
    problem = missing;
    return std::nullopt;
  }
  try {
    return ordered_json::parse(io::read_text_file(dir / name, "sweep case"));
  } catch (const std::exception& e) {
    problem = fmt::format("its {} is unreadable ({})", name, e.what());
    return std::nullopt;
  }
}

}  // namespace

namespace {

// A case folder read once: the check, and the record and summary as parsed (empty objects
// where a file is missing or does not parse), which the index shows.
struct CaseFolder {
  CaseFolderCheck check;
  ordered_json record = ordered_json::object();
  ordered_json summary = ordered_json::object();
};

CaseFolder inspect_case_folder(const fs::path& dir, const std::string& expected_hash,
                               bool retry_failed) {
  CaseFolder folder;
  CaseFolderCheck& r = folder.check;
  const auto record =
      case_json(dir, "sweep_case.json", "its folder has no sweep_case.json", r.problem);
  if (!record) return folder;
  if (record->is_object()) folder.record = *record;
  std::string summary_problem;
  const auto summary =
      case_json(dir, "summary.json", "its summary.json is missing", summary_problem);
  if (summary && summary->is_object()) folder.summary = *summary;
  const ordered_json& rec = *record;
  const bool typed = rec.is_object() && rec.contains("status") && rec["status"].is_string() &&
                     (!rec.contains("reason") || rec["reason"].is_string()) &&
                     (!rec.contains("exit_code") || rec["exit_code"].is_number_integer()) &&
                     (!rec.contains("wall_time_s") || rec["wall_time_s"].is_number());
  const auto status = typed ? parse_run_status(rec["status"].get<std::string>()) : std::nullopt;
  if (!status) {
    r.problem = "its sweep_case.json does not hold a valid record (status, reason, exit_code)";
    return folder;
  }
  r.status = to_string(*status);
  const int code = rec.value("exit_code", 0);
  switch (*status) {
    case RunStatus::kInterrupted:
      r.problem = "it was interrupted";
      return folder;
    case RunStatus::kInvalid:
      r.finished = true;  // the same input is invalid again
      return folder;
    case RunStatus::kFailed:
      if (code > 128) {
        r.problem = fmt::format("its process was killed (exit code {})", code);
      } else if (retry_failed) {
        r.problem = "it failed (--retry-failed)";
      } else {
        r.finished = true;
      }
      return folder;
    case RunStatus::kConverged:
    case RunStatus::kNotPeriodic:
    case RunStatus::kPeriodicUnstable:
      break;
  }
  if (!summary) {
    r.problem = summary_problem;
    return folder;
  }
  const ordered_json& sum = *summary;
  if (!sum.is_object() || !sum.contains("status") || sum["status"] != r.status ||
      !sum.contains("statistics") || !sum["statistics"].is_object()) {
    r.problem = "its summary.json does not match its record (status, statistics)";
    return folder;
  }
  if (!expected_hash.empty() && sum.value("case_hash", ordered_json()) != expected_hash) {
    r.problem = "its summary.json is of another case (case_hash differs)";
    return folder;
  }
  r.finished = true;
  return folder;
}

}  // namespace

CaseFolderCheck check_case_folder(const fs::path& dir, const std::string& expected_hash,
                                  bool retry_failed) {
  return inspect_case_folder(dir, expected_hash, retry_failed).check;
}

SweepTally run_cases(const Sweep& s, const RunnerOptions& o) {
  SweepTally tally;
  const std::string who = o.ranks > 1 ? fmt::format("[rank {}] ", o.rank) : "";
  std::vector<const SweepCase*> pending;
  for (const auto& c : s.cases) {
    if (c.index % o.ranks != o.rank) continue;
    ++tally.total;
    const fs::path dir = case_dir(o.out_dir, c);
    std::error_code ec;
    if (fs::exists(fs::symlink_status(dir, ec))) {
      // Never trusted blindly: the record, the summary and the case it was run for.
      std::string hash;
      try {
        hash = io::case_hash(io::load_case(s.base_case, case_overrides(s, c)).value);
      } catch (const std::exception&) {
        // An invalid case has no hash; its record says "invalid".
      }
      const CaseFolderCheck check = check_case_folder(dir, hash, o.retry_failed);
      if (check.finished) {
        ++tally.skipped;
        continue;
      }
      if (!o.quiet) fmt::print(stderr, "{}case {}: run again: {}\n", who, c.id, check.problem);
      fs::remove_all(dir);
      ++tally.rerun;
    }
    pending.push_back(&c);
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  auto progress = [&](int running) {
    if (o.quiet) return;
    const double el = seconds(start, std::chrono::steady_clock::now());
    const int finished = tally.done;
    const int left = static_cast<int>(pending.size()) - finished;
    std::string eta = "ETA: estimating";
    if (finished > 0) {
      const double per =
          el * std::max(1, std::min(o.jobs, static_cast<int>(pending.size()))) / finished;
      eta = fmt::format("ETA ~{:.0f} s",
                        per * left / std::max(1, std::min(o.jobs, std::max(left, 1))));
    }
    fmt::print(stderr, "{}sweep {}: {}/{} done ({} skipped), {} failed, {} running, {:.0f} s, {}\n",
               who, s.name, finished + tally.skipped, tally.total, tally.skipped, tally.failed,
               running, el, eta);
  };
  std::vector<Child> running;
  std::size_t next = 0;
  const int jobs = std::max(1, o.jobs);
  auto start_one = [&](const SweepCase& c) {
    Child ch;
    ch.c = &c;
    ch.start = std::chrono::steady_clock::now();
    ch.tmp = o.out_dir / "cases" / fmt::format(".{}.tmp-{}", c.id, ::getpid());
    fs::remove_all(ch.tmp);
    fs::remove_all(log_of(ch.tmp));
    try {
      ch.overrides = case_overrides(s, c);
      const io::Case checked = io::load_case(s.base_case, ch.overrides).value;
      pump::validate_geometry(checked);
    } catch (const InputError& e) {
      std::string reason = e.what();  // one line for the index: "…:\n  a\n  b" → "…: a; b"
      for (std::size_t p = reason.find("\n  "); p != std::string::npos; p = reason.find("\n  ")) {
        reason.replace(p, 3, p > 0 && reason[p - 1] == ':' ? " " : "; ");
      }
      fs::create_directories(ch.tmp);
      write_case_record(ch.tmp, s, c, ch.overrides, RunStatus::kInvalid, reason, kExitInvalidInput,
                        0.0);
      finish_case(ch.tmp, case_dir(o.out_dir, c));
      ++tally.done;
      ++tally.failed;
      if (!o.quiet) fmt::print(stderr, "{}case {} invalid: {}\n", who, c.id, reason);
      return;
    }
    ch.pid = spawn(o.executable, s, ch.overrides, ch.tmp);
    running.push_back(std::move(ch));
  };
  // A signal: no new case starts; the running ones are passed it once and finish writing
  // their interrupted folders, which are recorded like any other.
  bool passed_on = false;
  auto interrupted = [&] {
    const int sig = o.interrupted ? o.interrupted() : 0;
    if (sig == 0) return false;
    tally.signal = sig;
    if (!passed_on) {
      passed_on = true;
      for (const auto& ch : running) ::kill(ch.pid, sig);
      if (!o.quiet) {
        fmt::print(
            stderr,
            "{}sweep {}: {} received; no new case starts, waiting for the {} running "
            "to record their results (a second signal ends the sweep at once)\n",
            who, s.name,
            ::sigabbrev_np(sig) != nullptr ? "SIG" + std::string(::sigabbrev_np(sig)) : "a signal",
            running.size());
      }
    }
    return true;
  };
  progress(0);
  while (next < pending.size() || !running.empty()) {
    while (!interrupted() && next < pending.size() && static_cast<int>(running.size()) < jobs) {
      start_one(*pending[next++]);
    }
    if (running.empty()) {
      if (tally.signal != 0) break;
      continue;
    }
    // Polled, so that a signal arriving at any moment is seen within 20 ms.
    int wstatus = 0;
    const pid_t pid = ::waitpid(-1, &wstatus, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      (void)interrupted();
      ::usleep(20000);
      continue;
    }
    if (pid < 0) throw SolverError(fmt::format("sweep: waitpid failed: {}", std::strerror(errno)));
    auto it = std::find_if(running.begin(), running.end(),
                           [pid](const Child& ch) { return ch.pid == pid; });
    if (it == running.end()) continue;
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    // The child's own folder (absent if it ended before writing one) gets its log.
    fs::create_directories(it->tmp);
    std::error_code ec;
    fs::rename(log_of(it->tmp), it->tmp / "run.log", ec);
    std::string reason;
    const RunStatus status = status_of_run(it->tmp, code, reason);
    const double wall = seconds(it->start, std::chrono::steady_clock::now());
    write_case_record(it->tmp, s, *it->c, it->overrides, status, reason, code, wall);
    finish_case(it->tmp, case_dir(o.out_dir, *it->c));
    ++tally.done;
    if (!is_periodic(status)) ++tally.failed;
    if (!o.quiet && !is_periodic(status)) {
      fmt::print(stderr, "{}case {} {}: {}\n", who, it->c->id, to_string(status), reason);
    }
    running.erase(it);
    if (o.ranks == 1) write_index(s, o.out_dir);
    progress(static_cast<int>(running.size()));
  }
  return tally;
}

ordered_json index_row_from_summary(const ordered_json& sum) {
  ordered_json row = ordered_json::object();
  auto number_or_null = [](const ordered_json& j, const char* key) {
    if (j.contains(key) && j[key].is_object() && j[key].contains("value") &&
        j[key]["value"].is_number()) {
      return j[key]["value"];
    }
    return ordered_json();
  };
  row["revolutions"] = sum.contains("revolutions") && sum["revolutions"].is_number_integer()
                           ? sum["revolutions"].get<int>()
                           : 0;
  row["mean_leakage_m3_s"] = number_or_null(sum, "mean_leakage");
  row["mean_friction_power_W"] = number_or_null(sum, "mean_friction_power");
  ordered_json mixed_rows = ordered_json::array();
  if (sum.contains("mixed_lubrication_intervals_deg") &&
      sum["mixed_lubrication_intervals_deg"].is_array()) {
    for (const auto& iv : sum["mixed_lubrication_intervals_deg"]) {
      if (iv.is_array() && iv.size() == 2 && iv[0].is_number() && iv[1].is_number()) {
        mixed_rows.push_back(iv);
      }
    }
  }
  row["mixed_lubrication_intervals_deg"] = mixed_rows;
  // The periodic orbit's stability (Floquet) or, for a run that is not periodic, its
  // diagnosis: the stability map's colour and class.
  row["stability"] = "";
  row["largest_multiplier"] = ordered_json();
  row["whirl_frequency_ratio"] = ordered_json();
  if (sum.contains("periodic") && sum["periodic"].is_object()) {
    const auto& per = sum["periodic"];
    if (per.contains("stability") && per["stability"].is_object()) {
      const auto& st = per["stability"];
      row["stability"] = st.value("verdict", "");
      if (st.contains("largest_modulus") && st["largest_modulus"].is_number()) {
        row["largest_multiplier"] = st["largest_modulus"];
      }
      if (st.contains("largest_frequency_ratio") && st["largest_frequency_ratio"].is_number()) {
        row["whirl_frequency_ratio"] = st["largest_frequency_ratio"];
      }
    } else if (per.contains("diagnosis") && per["diagnosis"].is_object()) {
      const auto& dg = per["diagnosis"];
      row["stability"] = dg.value("kind", "");
      if (dg.contains("estimated_largest_modulus") && dg["estimated_largest_modulus"].is_number()) {
        row["largest_multiplier"] = dg["estimated_largest_modulus"];
      }
      if (dg.contains("frequency_ratio") && dg["frequency_ratio"].is_number()) {
        row["whirl_frequency_ratio"] = dg["frequency_ratio"];
      }
    }
  }
  ordered_json stats = ordered_json::object();
  if (sum.contains("statistics") && sum["statistics"].is_object()) {
    for (const auto& [col, stat] : index_statistics()) {
      const auto& st = sum["statistics"];
      if (st.contains(col) && st[col].is_object() && st[col].contains(stat) &&
          st[col][stat].is_number()) {
        stats[statistic_key(col, stat)] = st[col][stat];
      }
    }
  }
  row["statistics"] = stats;
  return row;
}

SweepTally write_index(const Sweep& s, const fs::path& out_dir) {
  SweepTally tally;
  ordered_json rows = ordered_json::array();
  std::vector<std::string> header = {"id"};
  for (const auto& p : s.parameters) header.push_back(p.key);
  for (const char* h :
       {"status", "reason", "revolutions", "mean_leakage [m^3/s]", "mean_friction_power [W]",
        "mixed_lubrication_deg", "stability", "largest_multiplier", "whirl_frequency_ratio"}) {
    header.emplace_back(h);
  }
  for (const auto& [col, stat] : index_statistics()) header.push_back(statistic_key(col, stat));
  header.emplace_back("wall_time [s]");
  std::string csv;
  auto csv_cell = [](const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (std::size_t i = 0; i < header.size(); ++i) csv += (i ? "," : "") + csv_cell(header[i]);
  csv += "\n";
  for (const auto& c : s.cases) {
    ++tally.total;
    const fs::path dir = case_dir(out_dir, c);
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(dir, ec))) continue;
    // What the folder holds, checked (a record that says converged beside a missing or
    // foreign summary is listed as failed, with the reason).
    CaseFolder folder = inspect_case_folder(dir, "", false);
    const CaseFolderCheck& check = folder.check;
    const ordered_json& rec = folder.record;
    ordered_json& sum = folder.summary;
    std::string status =
        check.status.empty() ? std::string(to_string(RunStatus::kFailed)) : check.status;
    std::string reason =
        rec.contains("reason") && rec["reason"].is_string() ? rec["reason"].get<std::string>() : "";
    const auto parsed = parse_run_status(status);
    const bool ended = parsed && (is_periodic(*parsed) || *parsed == RunStatus::kNotPeriodic);
    if (check.status.empty() || (ended && !check.finished)) {
      status = to_string(RunStatus::kFailed);
      reason = "the case folder is damaged: " + check.problem;
      sum = ordered_json::object();
    }
    ++tally.done;
    if (const auto st = parse_run_status(status); !st || !is_periodic(*st)) ++tally.failed;
    ordered_json row;
    row["id"] = c.id;
    for (const auto& [k, d] : c.values) row[k] = d;
    row["status"] = status;
    row["reason"] = reason;
    row["folder"] = "cases/" + c.id;
    const ordered_json from_summary = index_row_from_summary(sum);
    for (const auto& [k, v] : from_summary.items()) row[k] = v;
    const ordered_json stats = row["statistics"];  // a copy: row grows below
    row["wall_time_s"] = rec.contains("wall_time_s") && rec["wall_time_s"].is_number()
                             ? rec["wall_time_s"].get<double>()
                             : 0.0;
    rows.push_back(row);
    // CSV row.
    std::vector<std::string> cells = {c.id};
    for (const auto& [k, d] : c.values) cells.push_back(d);
    auto num = [](const ordered_json& v) {
      return v.is_number() ? fmt::format("{:.10g}", v.get<double>()) : std::string();
    };
    cells.push_back(status);
    cells.push_back(row["reason"].get<std::string>());
    cells.push_back(std::to_string(row["revolutions"].get<int>()));
    cells.push_back(num(row["mean_leakage_m3_s"]));
    cells.push_back(num(row["mean_friction_power_W"]));
    std::string mixed;
    for (const auto& iv : row["mixed_lubrication_intervals_deg"]) {
      mixed += (mixed.empty() ? "" : ";") +
               fmt::format("{:g}..{:g}", iv[0].get<double>(), iv[1].get<double>());
    }
    cells.push_back(mixed);
    cells.push_back(row["stability"].get<std::string>());
    cells.push_back(num(row["largest_multiplier"]));
    cells.push_back(num(row["whirl_frequency_ratio"]));
    for (const auto& [col, stat] : index_statistics()) {
      const std::string k = statistic_key(col, stat);
      cells.push_back(stats.contains(k) ? num(stats[k]) : std::string());
    }
    cells.push_back(fmt::format("{:.2f}", row["wall_time_s"].get<double>()));
    for (std::size_t i = 0; i < cells.size(); ++i) csv += (i ? "," : "") + csv_cell(cells[i]);
    csv += "\n";
  }
  ordered_json index;
  index["sweep"] = sweep_description(s);
  index["cases_total"] = tally.total;
  index["cases_done"] = tally.done;
  index["cases_failed"] = tally.failed;
  index["rows"] = rows;
  io::write_text_atomically(out_dir / "index.json", index.dump(2) + "\n");
  io::write_text_atomically(out_dir / "index.csv", csv);
  return tally;
}

}  // namespace pg::study
