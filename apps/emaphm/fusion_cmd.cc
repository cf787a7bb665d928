// emaphm fusion posterior: knowledge-level fusion of a campaign's isolation, the posterior over
// failure modes given each diagnosis output with the design model's mode rates as priors
// (libs/fusion, docs/validation-cranfield.md section 12).
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/design/compiled_model.h"
#include "emaphm/fusion/campaign_confusion.h"
#include "fmeca_modes.h"

namespace emaphm::cli {
namespace {

struct FusionArgs {
  std::string model_path, summary_path, score_path, json_path;
  double smoothing = 0.5;
};

int RunFusionPosterior(const FusionArgs& a) {
  const design::CompiledModel model = design::LoadAndCompile(a.model_path);
  const fusion::CampaignConfusion c = fusion::ReadCampaignConfusion(a.summary_path);
  std::vector<double> rates;
  for (const std::string& id : c.table.modes) {
    const int32_t found = FindFailureMode(model, id);
    if (found < 0) {
      throw InputError(fmt::format("{}: confusion.rows: failure mode '{}' is not in the model {}",
                                   a.summary_path, id, a.model_path));
    }
    rates.push_back(model.mode_rate[std::size_t(found)]);
  }
  fusion::CampaignConfusion score;
  if (!a.score_path.empty()) score = fusion::ReadCampaignConfusion(a.score_path);
  const fusion::CampaignFusion f = fusion::FuseCampaign(c, rates, {.smoothing = a.smoothing},
                                                        a.score_path.empty() ? nullptr : &score);
  if (!a.json_path.empty()) WriteJsonAtomically(a.json_path, fusion::CampaignFusionToJson(f));
  if (a.json_path != "-") std::fputs(fusion::FormatCampaignFusion(f).c_str(), stdout);
  return 0;
}

}  // namespace

void RegisterFusion(CLI::App& app, int& exit_code) {
  CLI::App* group = app.add_subcommand("fusion", "Knowledge-level fusion of diagnosis outputs");
  group->require_subcommand(1);
  auto a = std::make_shared<FusionArgs>();
  CLI::App* cmd = group->add_subcommand(
      "posterior",
      "Posterior over failure modes per diagnosis output: FMECA mode rates as priors, a "
      "campaign's confusion matrix as likelihoods");
  cmd->add_option("--model", a->model_path, "design model (FMECA) YAML")->required();
  cmd->add_option("--summary", a->summary_path, "campaign summary JSON (campaign summary --json)")
      ->required();
  cmd->add_option("--score", a->score_path,
                  "a second campaign summary (the same spec on other seeds) to score the rules on, "
                  "held out");
  cmd->add_option("--json", a->json_path, "write the posterior as JSON ('-' = stdout)");
  cmd->add_option("--smoothing", a->smoothing,
                  "additive smoothing of the confusion counts (default 0.5)");
  cmd->callback([a, &exit_code] { exit_code = RunFusionPosterior(*a); });
}

}  // namespace emaphm::cli
