#pragma once
// A fault-insertion campaign distributed over MPI ranks (`mpirun -n K emaphm campaign run ...`,
// docs/campaigns.md §6). Rank 0 owns the SQLite store: it creates it (or opens it to resume),
// plans the spec and hands out the runs not yet stored, one at a time, to its own worker threads
// and to every other rank's; each rank executes its runs on `options.threads` threads and sends
// each record back to rank 0, which writes it in its own transaction. Every rank reads the spec
// itself (the spec, its scenarios, model and calibration must be readable on every machine);
// the spec hashes are compared before any run. The hand-out is dynamic, so ranks of different
// speeds stay busy, and records do not depend on which rank ran them: the result tables are
// those of a one-process campaign of the same spec, whatever the rank and thread counts.
//
// Only the calling (main) thread of each rank makes MPI calls (MPI_THREAD_FUNNELED); rank 0's
// main thread polls for messages and sleeps between polls, so it does not take a core from the
// workers. A rank that fails outside a run (a bed that cannot be built) makes rank 0 stop the
// hand-out, collect the runs in flight and report the failure.

#include <stdexcept>
#include <string>

#include "emaphm/workflow/campaign_run.h"

namespace emaphm::cluster {

/// True when this process was started by an MPI launcher (OpenMPI's mpirun/mpiexec, or a PMI/
/// PMIx launcher such as srun): the environment names its rank.
[[nodiscard]] bool LaunchedUnderMpi();

/// MPI for the lifetime of the object (MPI_Init_thread with MPI_THREAD_FUNNELED, MPI_Finalize).
class MpiSession {
 public:
  MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession();
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// Thrown on ranks other than 0 when the campaign failed on rank 0 (bad store, other spec):
/// rank 0 reports the error; the others exit with `exit_code` quietly.
class PeerFailure : public std::runtime_error {
 public:
  PeerFailure(int exit_code, const std::string& what)
      : std::runtime_error(what), exit_code_(exit_code) {}
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// Runs (or resumes, options.resume) the campaign across the session's ranks; collective. On
/// rank 0 the summary counts every run stored this session; on the others, the runs that rank
/// executed. Rank 0 throws what RunFaultCampaign throws (InputError for a bad store or options);
/// the other ranks then throw PeerFailure. `options.progress` is called on rank 0 only.
workflow::CampaignRunSummary RunFaultCampaignMpi(const MpiSession& session,
                                                 const workflow::CampaignSpec& spec,
                                                 const std::string& store_path,
                                                 const workflow::CampaignRunOptions& options);

}  // namespace emaphm::cluster
