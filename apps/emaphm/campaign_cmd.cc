// `emaphm campaign run SPEC -o RESULTS.sqlite [--threads N] [--resume]` and
// `emaphm campaign summary RESULTS.sqlite [--json FILE]`: fault-insertion campaigns
// (libs/workflow, docs/campaigns.md). Parses options, calls the library, prints.
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/cluster/mpi_campaign.h"
#include "emaphm/core/json.h"
#include "emaphm/workflow/campaign_run.h"
#include "emaphm/workflow/campaign_summary.h"

namespace emaphm::cli {

namespace {

struct RunArgs {
  std::string spec, output;
  int threads = 0;
  bool resume = false;
  int64_t max_runs = 0;
};

void PrintProgress(const workflow::CampaignProgress& p) {
  const double rate = p.elapsed_s > 0 ? static_cast<double>(p.done) / p.elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0.0;
  std::fprintf(stderr, "\r%lld/%lld runs, %.2f runs/s, ETA %.0f s, %lld failed   ",
               static_cast<long long>(p.done), static_cast<long long>(p.total), rate, eta,
               static_cast<long long>(p.failed));
  if (p.done == p.total) std::fprintf(stderr, "\n");
}

void PrintRunSummary(const RunArgs& a, const workflow::CampaignRunSummary& s, int threads,
                     int ranks) {
  std::printf("%s: %lld runs planned, %lld already stored, %lld run now in %.1f s (", a.output.c_str(),
              static_cast<long long>(s.planned), static_cast<long long>(s.already_done),
              static_cast<long long>(s.ran), s.wall_s);
  if (ranks > 1) std::printf("%d MPI ranks x ", ranks);
  std::printf("%d threads):", threads);
  for (const auto& e : EnumNames(workflow::RunStatus{})) {
    std::printf(" %lld %s", static_cast<long long>(s.by_status[static_cast<int>(e.value)]),
                std::string(e.name).c_str());
  }
  std::printf("\n");
}

int RunCampaignRun(const RunArgs& a) {
  const workflow::CampaignSpec spec = workflow::LoadCampaignSpec(a.spec);
  const bool mpi = cluster::LaunchedUnderMpi();
  workflow::CampaignRunOptions o;
  // Under MPI the usual layout is one rank per core, so each rank runs one thread unless told.
  o.threads = a.threads > 0 ? a.threads
              : mpi         ? 1
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.resume = a.resume;
  o.max_runs = a.max_runs;
  if (!mpi) {
    if (StderrIsTerminal()) o.progress = PrintProgress;
    PrintRunSummary(a, workflow::RunFaultCampaign(spec, a.output, o), o.threads, 1);
    return 0;
  }
  const cluster::MpiSession session;
  if (session.rank() == 0 && StderrIsTerminal()) o.progress = PrintProgress;
  try {
    const workflow::CampaignRunSummary s = cluster::RunFaultCampaignMpi(session, spec, a.output, o);
    if (session.rank() == 0) PrintRunSummary(a, s, o.threads, session.size());
  } catch (const cluster::PeerFailure& e) {
    return e.exit_code();  // rank 0 reports it
  }
  return 0;
}

}  // namespace

void RegisterCampaign(CLI::App& app, int& exit_code) {
  CLI::App* campaign = app.add_subcommand(
      "campaign", "Fault-insertion campaigns: simulate, diagnose and score every linked failure mode");
  campaign->require_subcommand(1);

  auto ra = std::make_shared<RunArgs>();
  CLI::App* run = campaign->add_subcommand("run", "Run (or resume) a campaign into a SQLite store (under mpirun: across the ranks)");
  run->add_option("spec", ra->spec, "Campaign specification (YAML)")->required();
  run->add_option("-o,--output", ra->output, "Result store (SQLite)")->required();
  run->add_option("--threads", ra->threads, "Worker threads per process (default: the hardware's; 1 per rank under mpirun)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--resume", ra->resume, "Complete an interrupted campaign of the same spec");
  run->add_option("--max-runs", ra->max_runs,
                  "Run only the first N runs of the plan still to do, then stop as if "
                  "interrupted (for tests)")
      ->check(CLI::NonNegativeNumber);
  run->callback([ra, &exit_code] { exit_code = RunCampaignRun(*ra); });

  auto store = std::make_shared<std::string>();
  auto json = std::make_shared<std::string>();
  CLI::App* summary = campaign->add_subcommand(
      "summary", "Detection, isolation, delays, severity errors and false alarms of a store");
  summary->add_option("results", *store, "Result store (SQLite)")->required();
  summary->add_option("--json", *json, "Also write the summary as JSON (atomically)");
  summary->callback([store, json, &exit_code] {
    const workflow::CampaignSummary s = workflow::SummarizeStore(*store);
    if (!json->empty()) WriteJsonAtomically(*json, workflow::CampaignSummaryToJson(s));
    std::printf("%s", workflow::CampaignSummaryTable(s).c_str());
    exit_code = 0;
  });
}

}  // namespace emaphm::cli
