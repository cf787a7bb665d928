#pragma once
// Shared pieces of the Python module: the result object whose numpy arrays view its memory, JSON
// to Python objects, InputError translation and the GIL-free call with Ctrl-C checks.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "emaphm/core/time_series.h"

namespace emaphm::python {

namespace py = pybind11;

/// A time series owned by C++ and the summary beside it. Its arrays are zero-copy views of the
/// channel vectors: each array's base is this object, which stays alive as long as any array.
struct Result {
  TimeSeries series;
  std::string summary_json;  ///< parsed on access
  std::string report;        ///< the CLI's text report, where there is one
};

/// Registers class emaphm.Result.
void BindResult(py::module_& m);

/// nlohmann::json (ordered or not, through its text) as dict/list/float/int/str/None.
[[nodiscard]] py::object JsonToPython(const std::string& text);
[[nodiscard]] py::object JsonToPython(const nlohmann::json& j);

/// Registers emaphm.InputError (ValueError) and the translation of emaphm::InputError to it.
void BindErrors(py::module_& m);

/// Runs `work` with the GIL released. The `check` it receives (to call from a progress hook,
/// on any thread) raises the pending Python exception (KeyboardInterrupt after Ctrl-C) as a C++
/// exception that unwinds the library call; signals are seen on the main thread only.
void CallWithoutGil(const std::function<void(const std::function<void()>& check)>& work);

/// Registers simulate, targets (module.cc) and the submodules (workflow.cc).
void BindSimulate(py::module_& m);
void BindDesign(py::module_& m);
void BindDiagnose(py::module_& m);
void BindCampaign(py::module_& m);
void BindPrognose(py::module_& m);

}  // namespace emaphm::python
