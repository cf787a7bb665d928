#include "emaphm/cluster/mpi_campaign.h"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/workflow/campaign_dispatch.h"
#include "emaphm/workflow/campaign_wire.h"

namespace emaphm::cluster {

namespace wf = emaphm::workflow;

namespace {

// Message tags. Worker -> rank 0: kHello (int32 thread count, once), kRequest (empty, or one
// encoded record: "here is my run, give me the next"), kFail (a failure outside any run; that
// worker thread stops). Rank 0 -> worker: kWork (int64 plan index, or -1: stop this thread).
constexpr int kHello = 1, kRequest = 2, kFail = 3, kWork = 4;

std::string WhatOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

void SendBytes(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

void BroadcastString(std::string* s, int root) {
  int64_t n = static_cast<int64_t>(s->size());
  MPI_Bcast(&n, 1, MPI_INT64_T, root, MPI_COMM_WORLD);
  s->resize(static_cast<std::size_t>(n));
  MPI_Bcast(s->data(), static_cast<int>(n), MPI_BYTE, root, MPI_COMM_WORLD);
}

// Rank 0's side: the dispatcher serves its own threads (LocalExchange) and, from the main thread,
// the other ranks' requests.
wf::CampaignRunSummary ServeRanks(const MpiSession& session, const wf::CampaignSpec& spec,
                                  wf::CampaignDispatcher& dispatcher,
                                  const wf::CampaignRunOptions& options) {
  wf::LocalExchange local(dispatcher);
  wf::RunWorkers workers(spec, dispatcher.plan(), options.simulate, local);
  workers.Start(options.threads);
  int hellos = 0;
  int64_t live = 0;  // remote worker threads that have not been told to stop
  auto idle = std::chrono::microseconds(50);
  std::string buffer;
  while (hellos < session.size() - 1 || live > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag == 0) {
      std::this_thread::sleep_for(idle);
      idle = std::min(idle * 2, std::chrono::microseconds(2000));
      continue;
    }
    idle = std::chrono::microseconds(50);
    int n = 0;
    MPI_Get_count(&st, MPI_BYTE, &n);
    buffer.resize(static_cast<std::size_t>(n));
    MPI_Recv(buffer.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kHello) {
      int32_t threads = 0;
      if (buffer.size() == sizeof threads) std::memcpy(&threads, buffer.data(), sizeof threads);
      live += threads;
      ++hellos;
    } else if (st.MPI_TAG == kFail) {
      dispatcher.Stop(std::make_exception_ptr(
          std::runtime_error(fmt::format("rank {}: {}", st.MPI_SOURCE, buffer))));
      --live;
    } else if (st.MPI_TAG == kRequest) {
      try {
        if (!buffer.empty()) dispatcher.Store(wf::DecodeRunRecord(buffer, dispatcher.plan()));
      } catch (...) {
        dispatcher.Stop(std::current_exception());
      }
      const std::optional<std::size_t> next = dispatcher.Next();
      const int64_t v = next ? static_cast<int64_t>(*next) : -1;
      MPI_Send(&v, 1, MPI_INT64_T, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
      if (v < 0) --live;
    }
  }
  workers.Join();
  return dispatcher.Finish();
}

// A worker thread's exchange on ranks other than 0: its request is queued for the main thread,
// which sends it and hands back rank 0's answer.
class RemoteExchange final : public wf::RunExchange {
 public:
  struct Message {
    int tag = kRequest;
    std::string bytes;
    std::promise<std::optional<std::size_t>>* reply = nullptr;  // null for kFail
  };

  std::optional<std::size_t> Exchange(std::optional<wf::RunRecord> finished) override {
    std::promise<std::optional<std::size_t>> reply;
    std::future<std::optional<std::size_t>> answer = reply.get_future();
    Message m;
    m.reply = &reply;
    if (finished) {
      m.bytes = wf::EncodeRunRecord(*finished);
      const std::lock_guard lock(mutex_);
      ++summary_.ran;
      ++summary_.by_status[static_cast<int>(finished->status)];
    }
    Push(std::move(m));
    return answer.get();
  }
  void Abort(std::exception_ptr failure) override {
    Message m;
    m.tag = kFail;
    m.bytes = WhatOf(failure);
    Push(std::move(m));
  }
  Message Pop() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return !queue_.empty(); });
    Message m = std::move(queue_.front());
    queue_.pop_front();
    return m;
  }
  wf::CampaignRunSummary summary() {
    const std::lock_guard lock(mutex_);
    return summary_;
  }

 private:
  void Push(Message m) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(m));
    }
    ready_.notify_one();
  }
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Message> queue_;
  wf::CampaignRunSummary summary_;
};

wf::CampaignRunSummary WorkForRankZero(const wf::CampaignSpec& spec,
                                       const wf::CampaignRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<wf::PlannedRun> plan = wf::PlanCampaign(spec);
  const int32_t threads = options.threads;
  MPI_Send(&threads, sizeof threads, MPI_BYTE, 0, kHello, MPI_COMM_WORLD);
  RemoteExchange exchange;
  wf::RunWorkers workers(spec, plan, options.simulate, exchange);
  workers.Start(threads);
  for (int ended = 0; ended < threads;) {
    RemoteExchange::Message m = exchange.Pop();
    SendBytes(m.bytes, 0, m.tag);
    if (m.tag == kFail) {
      ++ended;
      continue;
    }
    int64_t v = -1;
    MPI_Recv(&v, 1, MPI_INT64_T, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (v < 0 || v >= static_cast<int64_t>(plan.size())) {
      ++ended;
      m.reply->set_value(std::nullopt);
    } else {
      m.reply->set_value(static_cast<std::size_t>(v));
    }
  }
  workers.Join();
  wf::CampaignRunSummary s = exchange.summary();
  s.planned = static_cast<int64_t>(plan.size());
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace

bool LaunchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: the library does not provide MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

wf::CampaignRunSummary RunFaultCampaignMpi(const MpiSession& session, const wf::CampaignSpec& spec,
                                           const std::string& store_path,
                                           const wf::CampaignRunOptions& options) {
  // Every rank must have read the same spec (and files) before rank 0 touches the store.
  std::string root_hash = spec.hash;
  BroadcastString(&root_hash, 0);
  const int32_t mine = root_hash == spec.hash ? 0 : 2;
  int32_t worst = 0;
  MPI_Allreduce(&mine, &worst, 1, MPI_INT32_T, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    const std::string what = fmt::format(
        "{}: the campaign spec read on rank {} has hash {}, rank 0's has {}: every rank must read "
        "the same spec and files",
        spec.file, session.rank(), spec.hash, root_hash);
    if (mine != 0) throw InputError(what);
    if (session.rank() == 0) {
      throw InputError(fmt::format("{}: another rank read a different campaign spec (rank 0's hash "
                                   "{}); every rank must read the same spec and files",
                                   spec.file, spec.hash));
    }
    throw PeerFailure(2, what);
  }
  // Rank 0 opens the store; every rank learns whether that worked.
  std::optional<wf::CampaignDispatcher> dispatcher;
  std::exception_ptr failure;
  int32_t code = 0;
  std::string message;
  if (session.rank() == 0) {
    try {
      dispatcher.emplace(spec, store_path, options);
    } catch (const InputError& e) {
      failure = std::current_exception();
      code = 2;
      message = e.what();
    } catch (const std::exception& e) {
      failure = std::current_exception();
      code = 1;
      message = e.what();
    }
  }
  MPI_Bcast(&code, 1, MPI_INT32_T, 0, MPI_COMM_WORLD);
  BroadcastString(&message, 0);
  if (code != 0) {
    if (session.rank() == 0) std::rethrow_exception(failure);
    throw PeerFailure(code, message);
  }
  if (session.rank() == 0) return ServeRanks(session, spec, *dispatcher, options);
  return WorkForRankZero(spec, options);
}

}  // namespace emaphm::cluster
