// Detection of the on-board monitor against the full pipeline on the same runs (docs/codegen.md):
// the bundled diagnosis scenarios at their full length and a small campaign (healthy and faulty
// units with the dispersions of examples/diagnosis/evaluate.sh) are simulated; each run goes
// through diagnosis::Diagnose (windowed NLS + detection) and diagnosis::OnboardMonitor, and the
// first confirmation time of each mode is printed for both.
// Usage: codegen_compare [UNITS_PER_SCENARIO]   (default 3)
#include <fmt/format.h>

#include <array>
#include <cstdlib>
#include <future>
#include <string>
#include <vector>

#include "emaphm/codegen/monitor_codegen.h"
#include "emaphm/core/json.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/diagnosis/onboard_monitor.h"
#include "emaphm/workflow/campaign.h"

namespace {

namespace dx = emaphm::diagnosis;
namespace wf = emaphm::workflow;
const std::string kSrc = EMAPHM_SOURCE_DIR;
const std::string kConfig = kSrc + "/examples/diagnosis/landing-gear.yaml";

struct Row {
  std::string name;
  std::array<double, dx::kNumModes> full, onboard;  // first confirmation [s], -1 never
};

Row Compare(const std::string& name, const emaphm::TimeSeries& ts) {
  const dx::DiagnosisConfig cfg = dx::LoadDiagnosisConfig(kConfig);
  const dx::Calibration cal =
      dx::CalibrationFromJson(emaphm::ReadJsonFile(cfg.calibration_path), "cal");
  const dx::SampleData d = dx::ExtractSamples(ts, cfg.options.signals, cfg.options.extract);
  Row r{name, {}, {}};
  r.full.fill(-1.0);
  r.onboard.fill(-1.0);
  for (const dx::DetectionEvent& e : dx::Diagnose(d, cal, cfg.options).events) {
    if (r.full[e.mode] < 0) r.full[e.mode] = e.confirmed_time;
  }
  dx::OnboardMonitor mon(dx::MakeOnboardModel(cfg, cal, 1000.0));
  const auto& n = cfg.options.signals;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const dx::MonitorOutput& o = mon.Step(dx::MonitorSampleAt(ts, n, k));
    for (int m = 0; m < dx::kNumModes; ++m) {
      if (o.diagnosis.mode_active[m] && r.onboard[m] < 0) r.onboard[m] = ts.time()[k];
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int units = argc > 1 ? std::atoi(argv[1]) : 3;
  struct Job {
    std::string scenario;
    int runs;
    bool disperse;
  };
  const std::vector<Job> jobs = {{"healthy", 1, false},        {"winding-short", 1, false},
                                 {"bearing-wear", 1, false},   {"combined", 1, false},
                                 {"healthy", units, true},     {"winding-short", units, true},
                                 {"bearing-wear", units, true}};
  std::vector<std::future<std::vector<Row>>> futures;
  for (const Job& j : jobs) {
    futures.push_back(std::async(std::launch::async, [j] {
      wf::CampaignOptions o;
      o.scenario = kSrc + "/examples/diagnosis/scenarios/" + j.scenario + ".yaml";
      o.runs = j.runs;
      o.first_seed = j.disperse ? 101 : 1;
      if (j.disperse) {
        o.dispersions = wf::ParseDispersions(
            {"test.motor.resistance=0.05", "test.bearing.coulomb=0.1", "test.bearing.viscous=0.2",
             "test.screw.efficiency_forward=0.005", "test.motor.inertia=0.02"});
      }
      const auto sim = wf::ScenarioFileSimulator(o);
      std::vector<Row> rows;
      for (const wf::Unit& u : wf::DrawUnits(o)) {
        const std::string name =
            j.disperse ? fmt::format("{} unit {}", j.scenario, u.index) : j.scenario + " (bundled)";
        rows.push_back(Compare(name, sim(u)));
      }
      return rows;
    }));
  }
  fmt::print("{:<24} {:>34} | {:>34}\n", "run", "full pipeline: first alarm [s]",
             "on-board monitor: first alarm [s]");
  fmt::print("{:<24} {:>8} {:>8} {:>8} {:>8} | {:>8} {:>8} {:>8} {:>8}\n", "", "winding", "bearing",
             "sensor", "unknown", "winding", "bearing", "sensor", "unknown");
  auto cell = [](double t) { return t < 0 ? std::string("-") : fmt::format("{:.2f}", t); };
  for (auto& f : futures) {
    for (const Row& r : f.get()) {
      fmt::print("{:<24} {:>8} {:>8} {:>8} {:>8} | {:>8} {:>8} {:>8} {:>8}\n", r.name,
                 cell(r.full[0]), cell(r.full[1]), cell(r.full[2]), cell(r.full[3]),
                 cell(r.onboard[0]), cell(r.onboard[1]), cell(r.onboard[2]), cell(r.onboard[3]));
    }
  }
  return 0;
}
