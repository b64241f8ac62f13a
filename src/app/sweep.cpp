// `pistongap sweep`: a design study over any case parameter, locally with a pool of
// worker processes or across the ranks of an MPI job (mpirun -np N pistongap sweep ...).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/console.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "io/loader.hpp"
#include "io/result_folder.hpp"
#include "sim/recorder.hpp"
#include "study/runner.hpp"
#include "study/sweep.hpp"

#ifdef PISTONGAP_WITH_MPI
#include <mpi.h>
#endif

namespace pg::app {

namespace {

// Launched by mpirun/srun? (OpenMPI, PMIx and Slurm set these in every rank.)
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw SolverError("sweep: cannot locate the pistongap executable (/proc/self/exe)");
  return p.string();
}

int finish(const study::Sweep& s, const study::RunnerOptions& o, bool quiet, int signal) {
  const study::SweepTally t = study::write_index(s, o.out_dir);
  if (signal != 0) {
    eprint("error: sweep {} {}: {} of {} cases have a result; continue it with --resume\n", s.name,
           interrupt_reason(), t.done, t.total);
    return interrupt_exit_code();
  }
  if (!quiet) {
    oprint("sweep {}: {} cases, {} done, {} not converged or invalid; index in {}\n", s.name,
           t.total, t.done, t.failed, (o.out_dir / "index.csv").string());
  }
  if (t.done < t.total) {
    eprint("error: sweep {}: {} of {} cases have no result\n", s.name, t.total - t.done, t.total);
    return kExitFailure;
  }
  if (t.failed > 0) {
    eprint(
        "error: sweep {}: {} case(s) did not converge or were invalid (see the status and "
        "reason columns of index.csv)\n",
        s.name, t.failed);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  study::Sweep s = study::load_sweep(options.sweep_path);
  // --set applies to every case, after the sweep file's own fixed overrides.
  s.fixed.insert(s.fixed.end(), options.overrides.begin(), options.overrides.end());
  // The base case with the fixed overrides must be valid, its geometry included: a bad key
  // there would make every case invalid, so it is an error of the sweep (exit 3), named here.
  const io::LoadedCase base = load_checked_case(s.base_case.string(), s.fixed);
  study::RunnerOptions o;
  o.out_dir = options.out_dir.empty() ? std::filesystem::path("results") / s.name
                                      : std::filesystem::path(options.out_dir);
  o.resume = options.resume;
  o.retry_failed = options.retry_failed;
  if (o.retry_failed && !o.resume) {
    throw InputError(
        "--retry-failed: only with --resume (it reruns the failed cases of a sweep folder)");
  }
  o.quiet = options.quiet;
  o.interrupted = [] { return interrupt_signal(); };
  o.executable = self_executable();
  // Room for every case (at the base case's size), checked before the first one starts.
  auto check_space = [&] {
    io::check_free_space(o.out_dir.has_parent_path() ? o.out_dir.parent_path() : ".",
                         sim::estimated_run_folder_bytes(base.value) * s.cases.size(), "--out");
  };
  if (!launched_by_mpi()) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    o.jobs = options.jobs > 0 ? options.jobs : cores;
    if (!o.quiet) {
      eprint("pistongap sweep {}: {} cases, {} worker(s) → {}\n", s.name, s.cases.size(), o.jobs,
             o.out_dir.string());
    }
    // One sweep at a time per folder: a second one is refused at once.
    const io::FolderLock lock(o.out_dir, "--out");
    check_space();
    study::prepare_sweep_folder(s, o);
    const study::SweepTally t = study::run_cases(s, o);
    return finish(s, o, options.quiet, t.signal);
  }
#ifdef PISTONGAP_WITH_MPI
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &o.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &o.ranks);
  o.jobs = options.jobs > 0 ? options.jobs : 1;  // per rank
  int code = kExitOk;
  // Rank 0 prepares the folder; a failure there must stop every rank.
  int ok = 1;
  std::string message;
  std::optional<io::FolderLock> lock;  // held by rank 0 for the whole job
  if (o.rank == 0) {
    if (!o.quiet) {
      eprint("pistongap sweep {}: {} cases over {} MPI ranks × {} worker(s) → {}\n", s.name,
             s.cases.size(), o.ranks, o.jobs, o.out_dir.string());
    }
    try {
      lock.emplace(o.out_dir, "--out");
      check_space();
      study::prepare_sweep_folder(s, o);
    } catch (const std::exception& e) {
      ok = 0;
      message = e.what();
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (ok == 0) {
    if (o.rank == 0) eprint("error: {}\n", message);
    MPI_Finalize();
    return kExitInvalidInput;
  }
  int signal = 0;
  try {
    signal = study::run_cases(s, o).signal;
  } catch (const std::exception& e) {
    eprint("error: [rank {}] {}\n", o.rank, e.what());
    code = kExitFailure;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (o.rank == 0) {
    const int c = finish(s, o, options.quiet, signal);
    if (c != kExitOk) code = c;
  }
  int global = 0;
  MPI_Allreduce(&code, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return global;
#else
  throw InputError(
      "sweep: started by an MPI launcher, but this pistongap was built without MPI "
      "(install libopenmpi-dev, scripts/setup.sh does, and rebuild); every rank would run "
      "every case");
#endif
}

}  // namespace pg::app
