// Running a sweep: each case as a `pistongap run` child process writing its own
// folder atomically (a temporary folder renamed when complete), a local pool of workers or
// the ranks of an MPI job, resume after a kill, and the index of all cases.
#pragma once

#include <filesystem>
#include <string>

#include "study/sweep.hpp"

namespace pg::study {

struct RunnerOptions {
  std::filesystem::path out_dir;
  int jobs = 1;             // local worker processes
  bool resume = false;      // skip completed cases of an existing sweep folder
  bool quiet = false;       // no progress lines
  std::string executable;   // the pistongap binary that runs each case
  int rank = 0, ranks = 1;  // MPI: this process runs cases with index % ranks == rank
  bool mpi = false;
};

struct SweepTally {
  int total = 0, done = 0, skipped = 0, failed = 0;  // failed: not converged or invalid
};

/// Prepares the sweep folder (sweep.toml, sweep.json; refuses an existing sweep folder
/// unless resuming it, and then checks that the cases are the same). Removes temporary
/// folders of cases that were in flight when a previous run was killed. Call on one
/// process only (rank 0). Throws pg::InputError.
void prepare_sweep_folder(const Sweep& s, const RunnerOptions& o);

/// Runs this process's share of the cases (skipping complete ones when resuming) with up
/// to o.jobs children at a time; rewrites the index after every case when o.ranks == 1.
SweepTally run_cases(const Sweep& s, const RunnerOptions& o);

/// Writes DIR/index.csv and DIR/index.json from the case folders present (atomic files).
/// Returns the tally over all cases.
SweepTally write_index(const Sweep& s, const std::filesystem::path& out_dir);

}  // namespace pg::study
