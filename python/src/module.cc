// The extension module emaphm._core: simulate and targets here, the submodules in workflow.cc.
// The public API, its docstrings and the conversions of Python values (dicts, DataFrames) live
// in python/emaphm/__init__.py; these functions take plain strings, lists and arrays.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>

#include "common.h"
#include "emaphm/core/enum_names.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/ema/scenario_overrides.h"
#include "emaphm/sim/simulator.h"

namespace emaphm::python {

namespace {

// Keeps the selected outputs of every logged row (the CLI's streaming writer keeps the same
// rows), preallocated for the expected number of rows.
class Recorder final : public sim::LogObserver {
 public:
  Recorder(std::vector<std::string> patterns, std::size_t expected, TimeSeries* out)
      : patterns_(std::move(patterns)), expected_(expected), out_(out) {}
  void OnStart(const sim::System& system) override {
    const auto& outs = system.outputs();
    std::vector<std::string> names;
    for (const auto& o : outs) names.push_back(o.name);
    const auto keep = patterns_.empty() ? names : ema::SelectChannels(names, patterns_);
    for (const auto& n : keep) {
      const int i = system.FindOutput(n);
      const auto& o = outs[static_cast<std::size_t>(i)];
      selected_.push_back(i);
      out_->Add(o.name, o.unit, o.description);
    }
    out_->Reserve(expected_);
  }
  void OnRow(double t, std::span<const double> outputs) override {
    out_->time().push_back(t);
    auto& channels = out_->channels();
    for (std::size_t k = 0; k < selected_.size(); ++k) {
      channels[k].values.push_back(outputs[static_cast<std::size_t>(selected_[k])]);
    }
  }

 private:
  std::vector<std::string> patterns_;
  std::size_t expected_;
  TimeSeries* out_;
  std::vector<int> selected_;
};

ema::Scenario LoadScenario(const std::string& path, const std::string& text,
                           const std::string& name, const std::vector<std::string>& overrides) {
  ema::CheckSetArguments(overrides);
  ema::Scenario scenario;
  ema::AttributeSetErrors(overrides, [&] {
    scenario = path.empty() ? ema::LoadScenarioString(text, name, overrides)
                            : ema::LoadScenarioFile(path, overrides);
  });
  return scenario;
}

std::shared_ptr<Result> Simulate(const std::string& path, const std::string& text,
                                 const std::string& name, const std::vector<std::string>& overrides,
                                 const std::optional<std::vector<std::string>>& channels) {
  const ema::Scenario scenario = LoadScenario(path, text, name, overrides);
  auto result = std::make_shared<Result>();
  CallWithoutGil([&](const std::function<void()>& check) {
    const auto expected =
        static_cast<std::size_t>(scenario.sim.duration / scenario.sim.log_period + 1.5);
    Recorder recorder(channels ? *channels : scenario.channel_patterns, expected, &result->series);
    ema::RunOptions options;
    options.keep_series = false;
    options.observer = &recorder;
    ema::RunResult run = ema::RunScenario(
        scenario, [&](double) { check(); }, options);
    result->series.metadata() = std::move(run.series.metadata());
    result->summary_json = run.summary.ToJson();
    result->report =
        fmt::format("scenario {}: {}, {} fidelity, {:g} s\n{}", scenario.name,
                    EnumName(scenario.bed.configuration), EnumName(scenario.bed.fidelity),
                    scenario.sim.duration, run.summary.Report());
  });
  return result;
}

py::dict Targets(const std::string& path) {
  ema::BedConfiguration configuration = ema::BedConfiguration::kTestBed;
  ema::BedParams params;
  if (!path.empty()) {
    const auto s = ema::LoadScenarioFile(path);
    configuration = s.bed.configuration;
    params = s.params;
  }
  py::list signals, parameters, presets;
  for (const auto& s : ema::TestBed::Signals(configuration)) {
    signals.append(py::dict(py::arg("name") = s.name, py::arg("unit") = s.unit,
                            py::arg("description") = s.description));
  }
  const auto& table = ema::BedParameterTable();
  const bool two = configuration == ema::BedConfiguration::kTestBed;
  for (int i = 0; i < table.size(); ++i) {
    const auto& info = table.info(i);
    if (!two && info.name.rfind("load.", 0) == 0) continue;
    parameters.append(py::dict(py::arg("name") = info.name, py::arg("unit") = info.unit,
                               py::arg("value") = table.Get(params, i),
                               py::arg("range") = info.RangeText(),
                               py::arg("description") = info.description));
  }
  for (const auto& p : ema::FaultPresets()) {
    presets.append(py::dict(py::arg("name") = p.name, py::arg("description") = p.description,
                            py::arg("keys") = p.keys));
  }
  return py::dict(py::arg("configuration") = std::string(EnumName(configuration)),
                  py::arg("signals") = signals, py::arg("parameters") = parameters,
                  py::arg("presets") = presets);
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("_simulate", &Simulate, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("overrides"), py::arg("channels"));
  m.def("_targets", &Targets, py::arg("path"));
}

}  // namespace emaphm::python

PYBIND11_MODULE(_core, m) {
  namespace ep = emaphm::python;
  m.doc() = "C++ core of the emaphm Python package (use the package, not this module)";
  m.attr("__version__") = EMAPHM_VERSION;
  ep::BindErrors(m);
  ep::BindResult(m);
  ep::BindSimulate(m);
  auto design = m.def_submodule("design");
  ep::BindDesign(design);
  auto diagnose = m.def_submodule("diagnose");
  ep::BindDiagnose(diagnose);
  auto campaign = m.def_submodule("campaign");
  ep::BindCampaign(campaign);
  auto prognose = m.def_submodule("prognose");
  ep::BindPrognose(prognose);
}
