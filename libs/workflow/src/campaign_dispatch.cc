#include "emaphm/workflow/campaign_dispatch.h"

#include <set>
#include <utility>

#include "emaphm/core/error.h"
#include "elapsed.h"

namespace emaphm::workflow {

namespace {

CampaignStore OpenStore(const CampaignSpec& spec, const std::string& path, bool resume,
                        std::size_t planned) {
  return resume ? CampaignStore::OpenForResume(path, spec)
                : CampaignStore::Create(path, spec, static_cast<int64_t>(planned));
}

const CampaignRunOptions& Checked(const CampaignRunOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  return o;
}

}  // namespace

CampaignDispatcher::CampaignDispatcher(const CampaignSpec& spec, const std::string& store_path,
                                       CampaignRunOptions options)
    : options_(Checked(options)),
      start_(std::chrono::steady_clock::now()),
      plan_(PlanCampaign(spec)),
      store_(OpenStore(spec, store_path, options_.resume, plan_.size())) {
  const std::vector<int64_t> done = store_.CompletedRuns();
  const std::set<int64_t> done_set(done.begin(), done.end());
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    if (done_set.count(plan_[i].id) == 0) todo_.push_back(i);
  }
  summary_.planned = static_cast<int64_t>(plan_.size());
  summary_.already_done = static_cast<int64_t>(done_set.size());
  progress_.total = static_cast<int64_t>(todo_.size());
}

std::optional<std::size_t> CampaignDispatcher::Next() {
  const std::lock_guard lock(mutex_);
  if (stopped_ || next_ >= todo_.size()) return std::nullopt;
  // max_runs hands out exactly the first max_runs runs of the plan still to do: stopping only
  // once max_runs are stored would keep whichever finished first (with two threads run 2 can
  // finish before run 1), and the stored runs would depend on the timing.
  if (options_.max_runs > 0 && static_cast<int64_t>(next_) >= options_.max_runs) return std::nullopt;
  return todo_[next_++];
}

void CampaignDispatcher::Store(const RunRecord& rec) {
  const std::lock_guard lock(mutex_);
  if (stopped_) return;
  store_.Write(rec);
  ++summary_.ran;
  ++summary_.by_status[static_cast<int>(rec.status)];
  ++progress_.done;
  if (rec.status != RunStatus::kOk) ++progress_.failed;
  progress_.elapsed_s = Seconds(start_);
  if (options_.progress) options_.progress(progress_);
  if (options_.max_runs > 0 && summary_.ran >= options_.max_runs) stopped_ = true;
}

void CampaignDispatcher::Stop(std::exception_ptr failure) {
  const std::lock_guard lock(mutex_);
  stopped_ = true;
  if (failure && !failure_) failure_ = std::move(failure);
}

CampaignRunSummary CampaignDispatcher::Finish() {
  const std::lock_guard lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
  summary_.wall_s = Seconds(start_);
  return summary_;
}

std::optional<std::size_t> LocalExchange::Exchange(std::optional<RunRecord> finished) {
  if (finished) d_.Store(*finished);
  return d_.Next();
}

RunWorkers::RunWorkers(const CampaignSpec& spec, const std::vector<PlannedRun>& plan,
                       RunSimulator simulate, RunExchange& exchange)
    : spec_(spec),
      plan_(plan),
      simulate_(std::move(simulate)),
      exchange_(exchange),
      runners_(spec.envelope.size()),
      built_(spec.envelope.size()) {}

void RunWorkers::Start(int threads) {
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Work(); });
}

RunWorkers::~RunWorkers() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

void RunWorkers::Join() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  const std::lock_guard lock(failure_mutex_);
  if (failure_) std::rethrow_exception(failure_);
}

void RunWorkers::Work() {
  std::optional<RunRecord> finished;
  try {
    while (const std::optional<std::size_t> i = exchange_.Exchange(std::move(finished))) {
      finished.reset();
      const PlannedRun& run = plan_[*i];
      const auto e = static_cast<std::size_t>(run.envelope);
      std::call_once(built_[e], [&] {
        runners_[e] = std::make_unique<ema::ScenarioRunner>(MakeEnvelopeRunner(spec_, run.envelope));
      });
      finished = ExecuteRun(spec_, run, *runners_[e], simulate_);
    }
  } catch (...) {
    const std::exception_ptr failure = std::current_exception();
    {
      const std::lock_guard lock(failure_mutex_);
      if (!failure_) failure_ = failure;
    }
    exchange_.Abort(failure);
  }
}

}  // namespace emaphm::workflow
