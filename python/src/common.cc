#include "common.h"

#include <pybind11/stl.h>

#include <thread>

#include "emaphm/core/error.h"

namespace emaphm::python {

namespace {

PyObject* g_input_error = nullptr;

py::object OptionalInt(int v) { return v > 0 ? py::object(py::int_(v)) : py::object(py::none()); }
py::object OptionalStr(const std::string& s) {
  return s.empty() ? py::object(py::none()) : py::object(py::str(s));
}

// A read-only float64 array over `values`, kept alive through `owner`.
py::array View(const std::vector<double>& values, const py::object& owner) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(values.size())},
              {static_cast<py::ssize_t>(sizeof(double))}, values.data(), owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

const char* kResultDoc = R"(A time series held in C++ memory, with its summary.

channels: dict name -> 1-D float64 numpy array, "time" first [s]. The arrays are read-only views
of the C++ vectors (no copy; each array's .base keeps this result alive).
units: dict name -> SI unit string ("m", "A", "K", "N", "1" = dimensionless).
descriptions: dict name -> one-line description.
metadata: dict of the strings written beside the data in files (seed, version, parameters...).
summary: dict, the same object the CLI writes with --summary-json (None where there is none).
report: the CLI's text report of the run ("" where there is none).
to_pandas(): a pandas.DataFrame indexed by time (units in .attrs["units"]).)";

}  // namespace

py::object JsonToPython(const std::string& text) {
  if (text.empty()) return py::none();
  // Never destroyed: a static py::object would be released after the interpreter has finalized.
  static const py::object* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(text);
}

py::object JsonToPython(const nlohmann::json& j) { return JsonToPython(j.dump()); }

void BindResult(py::module_& m) {
  py::class_<Result, std::shared_ptr<Result>>(m, "Result", kResultDoc)
      .def_property_readonly(
          "channels",
          [](const py::object& self) {
            const Result& r = self.cast<const Result&>();
            py::dict d;
            d["time"] = View(r.series.time(), self);
            for (const Channel& c : r.series.channels()) d[py::str(c.name)] = View(c.values, self);
            return d;
          },
          "dict name -> float64 array (zero-copy, read-only), 'time' first [s]")
      .def_property_readonly(
          "units",
          [](const Result& r) {
            py::dict d;
            d["time"] = "s";
            for (const Channel& c : r.series.channels()) d[py::str(c.name)] = c.unit;
            return d;
          },
          "dict name -> SI unit")
      .def_property_readonly(
          "descriptions",
          [](const Result& r) {
            py::dict d;
            d["time"] = "time";
            for (const Channel& c : r.series.channels()) d[py::str(c.name)] = c.description;
            return d;
          },
          "dict name -> description")
      .def_property_readonly(
          "names",
          [](const Result& r) {
            py::list l;
            for (const Channel& c : r.series.channels()) l.append(c.name);
            return l;
          },
          "channel names in order (without time)")
      .def_property_readonly(
          "metadata", [](const Result& r) { return r.series.metadata(); }, "dict str -> str")
      .def_property_readonly(
          "summary", [](const Result& r) { return JsonToPython(r.summary_json); },
          "summary dict (as the CLI's JSON), or None")
      .def_property_readonly(
          "report", [](const Result& r) { return r.report; }, "the CLI's text report")
      .def(
          "__getitem__",
          [](const py::object& self, const std::string& name) {
            const Result& r = self.cast<const Result&>();
            if (name == "time") return View(r.series.time(), self);
            const Channel* c = r.series.Find(name);
            if (c == nullptr) throw py::key_error(name);
            return View(c->values, self);
          },
          "the array of one channel (zero-copy)")
      .def("__contains__",
           [](const Result& r, const std::string& name) {
             return name == "time" || r.series.Find(name) != nullptr;
           })
      .def(
          "__len__", [](const Result& r) { return r.series.size(); }, "number of samples")
      .def("__repr__", [](const Result& r) {
        return "<emaphm.Result: " + std::to_string(r.series.channel_count()) + " channels x " +
               std::to_string(r.series.size()) + " samples>";
      });
}

void BindErrors(py::module_& m) {
  g_input_error = PyErr_NewExceptionWithDoc(
      "emaphm.InputError",
      "Bad input (file, option, data): the CLI's message (exit code 2 there).\n\n"
      "Attributes: file, line, column (1-based; None when unknown), key (the offending key or "
      "None), detail (the message without the location).",
      PyExc_ValueError, nullptr);
  m.add_object("InputError", py::handle(g_input_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
      exc.attr("file") = OptionalStr(e.mark().file);
      exc.attr("line") = OptionalInt(e.mark().line);
      exc.attr("column") = OptionalInt(e.mark().column);
      exc.attr("key") = OptionalStr(e.key());
      exc.attr("detail") = e.detail();
      PyErr_SetObject(g_input_error, exc.ptr());
    }
  });
}

void CallWithoutGil(const std::function<void(const std::function<void()>& check)>& work) {
  const std::thread::id caller = std::this_thread::get_id();
  const std::function<void()> check = [caller] {
    if (std::this_thread::get_id() != caller) return;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  py::gil_scoped_release release;
  work(check);
}

}  // namespace emaphm::python
