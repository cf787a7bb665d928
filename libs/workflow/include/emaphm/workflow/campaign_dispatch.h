#pragma once
// The parts a campaign's execution is made of, shared by the one-process run (RunFaultCampaign)
// and the distributed one (libs/cluster, MPI ranks):
//   CampaignDispatcher  the store's owner: the runs still to do, their hand-out, the writes
//                       (one transaction per run), the counts and the progress report;
//   RunExchange         how a worker thread hands in the record of its run and gets the next;
//   RunWorkers          the worker threads: each builds nothing but its own context; the beds of
//                       the envelope points are built once, when first needed, and shared.
// Records do not depend on which thread or process ran them, so the store's result tables do not
// either (docs/campaigns.md §3).

#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "emaphm/workflow/campaign_run.h"
#include "emaphm/workflow/campaign_store.h"

namespace emaphm::workflow {

/// Owns the store of one campaign session: creates it (or opens it with options.resume), plans
/// the spec and hands out the runs not yet stored, in plan order. Thread-safe.
class CampaignDispatcher {
 public:
  /// Throws InputError for bad options, a bad store or a store of another spec (--resume).
  CampaignDispatcher(const CampaignSpec& spec, const std::string& store_path,
                     CampaignRunOptions options);

  [[nodiscard]] const std::vector<PlannedRun>& plan() const { return plan_; }
  /// Runs this session has to do.
  [[nodiscard]] int64_t pending() const { return static_cast<int64_t>(todo_.size()); }

  /// The plan index of the next run to do; none once all are handed out or after Stop().
  [[nodiscard]] std::optional<std::size_t> Next();
  /// Writes a finished run (dropped after Stop(), as if the process had been killed then);
  /// counts it, reports progress and stops at options.max_runs.
  void Store(const RunRecord& record);
  /// Stops the hand-out; `failure` (if any) is the first cause, rethrown by Finish().
  void Stop(std::exception_ptr failure = nullptr);
  /// The session's summary; rethrows the failure given to Stop().
  CampaignRunSummary Finish();

 private:
  CampaignRunOptions options_;
  std::chrono::steady_clock::time_point start_;
  std::vector<PlannedRun> plan_;
  CampaignStore store_;
  std::vector<std::size_t> todo_;
  std::mutex mutex_;
  std::size_t next_ = 0;
  bool stopped_ = false;
  std::exception_ptr failure_;
  CampaignRunSummary summary_;
  CampaignProgress progress_;
};

/// A worker thread's link to whoever hands out the runs.
class RunExchange {
 public:
  virtual ~RunExchange() = default;
  /// Called concurrently by the workers. `finished` is the record of the caller's previous run
  /// (none on its first call); returns the plan index of its next run, none when it is to stop.
  virtual std::optional<std::size_t> Exchange(std::optional<RunRecord> finished) = 0;
  /// A worker failed outside any run (an envelope bed that cannot be built, a store that cannot
  /// be written): the caller stops; the hand-out should stop too.
  virtual void Abort(std::exception_ptr failure) = 0;
};

/// The exchange of one process: records go straight to the dispatcher.
class LocalExchange final : public RunExchange {
 public:
  explicit LocalExchange(CampaignDispatcher& d) : d_(d) {}
  std::optional<std::size_t> Exchange(std::optional<RunRecord> finished) override;
  void Abort(std::exception_ptr failure) override { d_.Stop(failure); }

 private:
  CampaignDispatcher& d_;
};

/// Worker threads executing the runs of `plan` that `exchange` hands out.
class RunWorkers {
 public:
  /// `simulate` empty: ScenarioRunner::Run.
  RunWorkers(const CampaignSpec& spec, const std::vector<PlannedRun>& plan, RunSimulator simulate,
             RunExchange& exchange);
  RunWorkers(const RunWorkers&) = delete;
  RunWorkers& operator=(const RunWorkers&) = delete;
  ~RunWorkers();
  /// Starts `threads` more worker threads.
  void Start(int threads);
  /// Works on the calling thread until the exchange has no more runs for it. A one-process
  /// campaign works on its calling thread too: that is the thread Python's Ctrl-C check needs.
  void WorkHere() { Work(); }
  /// Waits for the started threads; rethrows the first failure outside a run.
  void Join();

 private:
  void Work();
  const CampaignSpec& spec_;
  const std::vector<PlannedRun>& plan_;
  RunSimulator simulate_;
  RunExchange& exchange_;
  std::vector<std::unique_ptr<ema::ScenarioRunner>> runners_;
  std::vector<std::once_flag> built_;
  std::mutex failure_mutex_;
  std::exception_ptr failure_;
  std::vector<std::thread> threads_;
};

}  // namespace emaphm::workflow
