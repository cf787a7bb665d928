#include "emaphm/io/hdf5.h"

#include <hdf5.h>

#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"

namespace emaphm::io {

namespace {

constexpr const char* kFormat = "emaphm-timeseries";

// RAII for hid_t handles.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("HDF5 error: " + what);
}

// Silences HDF5's automatic error stack printing for the lifetime of the object.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

hid_t StringType(std::size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, n == 0 ? 1 : n);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  return t;
}

void WriteStringAttribute(hid_t obj, const char* name, const std::string& value) {
  Handle type(StringType(value.size()), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  Require(attr.ok(), fmt::format("create attribute {}", name));
  Require(H5Awrite(attr.get(), type.get(), value.empty() ? "" : value.data()) >= 0,
          fmt::format("write attribute {}", name));
}

std::string ReadStringAttribute(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return {};
  Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return {};
  const std::size_t n = H5Tget_size(type.get());
  std::string out(n, '\0');
  Handle mem(StringType(n), H5Tclose);
  if (H5Aread(attr.get(), mem.get(), out.data()) < 0) return {};
  out.resize(std::strlen(out.c_str()));
  return out;
}

hid_t DatasetCreateProps() {
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, false);  // no timestamps: same data, same bytes
  return dcpl;
}

void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& v,
                  const std::string& unit, const std::string& description) {
  const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle dcpl(DatasetCreateProps(), H5Pclose);
  Handle ds(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                       H5P_DEFAULT),
            H5Dclose);
  Require(ds.ok(), "create dataset " + name);
  if (!v.empty()) {
    Require(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0,
            "write dataset " + name);
  }
  WriteStringAttribute(ds.get(), "unit", unit);
  if (!description.empty()) WriteStringAttribute(ds.get(), "description", description);
}

void WriteStringDataset(hid_t parent, const std::string& name, const std::string& value) {
  Handle type(StringType(value.size()), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle dcpl(DatasetCreateProps(), H5Pclose);
  Handle ds(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                       H5P_DEFAULT),
            H5Dclose);
  Require(ds.ok(), "create dataset " + name);
  Require(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                   value.empty() ? "" : value.data()) >= 0,
          "write dataset " + name);
}

std::string ReadStringDataset(hid_t ds) {
  Handle type(H5Dget_type(ds), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return {};
  const std::size_t n = H5Tget_size(type.get());
  std::string out(n, '\0');
  Handle mem(StringType(n), H5Tclose);
  if (H5Dread(ds, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) return {};
  out.resize(std::strlen(out.c_str()));
  return out;
}

hid_t CreateGroup(hid_t parent, const char* name) {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), false);
  return H5Gcreate2(parent, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT);
}

std::vector<double> ReadDoubles(hid_t ds, const std::string& path, const std::string& name) {
  Handle space(H5Dget_space(ds), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != 1) {
    throw InputError(SourceMark{path, 0, 0}, name, "dataset is not one-dimensional");
  }
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  std::vector<double> v(dims[0]);
  if (dims[0] > 0 &&
      H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    throw InputError(SourceMark{path, 0, 0}, name, "cannot read dataset as numbers");
  }
  return v;
}

}  // namespace

bool IsHdf5File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0;
}

void WriteTimeSeriesHdf5(const std::string& path, const TimeSeries& ts) {
  const std::string problem = ts.Validate();
  EMAPHM_CHECK(problem.empty(), problem);
  AtomicOutputFile out(path);
  {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    Handle file(H5Fcreate(out.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                H5Fclose);
    Require(file.ok(), "create file " + out.temp_path());
    WriteStringAttribute(file.get(), "format", kFormat);
    WriteStringAttribute(file.get(), "format_version", "1");
    WriteDoubles(file.get(), "time", ts.time(), "s", "time since start of run");
    Handle chans(CreateGroup(file.get(), "channels"), H5Gclose);
    Require(chans.ok(), "create group channels");
    std::string order;
    for (const auto& c : ts.channels()) {
      WriteDoubles(chans.get(), c.name, c.values, c.unit, c.description);
      order += c.name;
      order += '\n';
    }
    WriteStringDataset(file.get(), "channel_order", order);
    Handle meta(CreateGroup(file.get(), "metadata"), H5Gclose);
    Require(meta.ok(), "create group metadata");
    for (const auto& [k, v] : ts.metadata()) WriteStringDataset(meta.get(), k, v);
    Require(H5Fflush(file.get(), H5F_SCOPE_GLOBAL) >= 0, "flush");
  }
  out.Commit();
}

TimeSeries ReadTimeSeriesHdf5(const std::string& path) {
  QuietErrors quiet;
  if (!IsHdf5File(path)) {
    throw InputError(SourceMark{path, 0, 0}, "", "not an HDF5 file (or cannot be opened)");
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw InputError(SourceMark{path, 0, 0}, "", "cannot open HDF5 file");
  TimeSeries ts;
  {
    if (H5Lexists(file.get(), "time", H5P_DEFAULT) <= 0) {
      throw InputError(SourceMark{path, 0, 0}, "/time", "missing dataset");
    }
    Handle t(H5Dopen2(file.get(), "time", H5P_DEFAULT), H5Dclose);
    ts.time() = ReadDoubles(t.get(), path, "/time");
  }
  if (H5Lexists(file.get(), "channels", H5P_DEFAULT) <= 0) {
    throw InputError(SourceMark{path, 0, 0}, "/channels", "missing group");
  }
  Handle chans(H5Gopen2(file.get(), "channels", H5P_DEFAULT), H5Gclose);
  std::vector<std::string> names;
  if (H5Lexists(file.get(), "channel_order", H5P_DEFAULT) > 0) {
    Handle o(H5Dopen2(file.get(), "channel_order", H5P_DEFAULT), H5Dclose);
    const std::string order = ReadStringDataset(o.get());
    std::size_t start = 0;
    while (start < order.size()) {
      const std::size_t nl = order.find('\n', start);
      const std::size_t end = nl == std::string::npos ? order.size() : nl;
      if (end > start) names.push_back(order.substr(start, end - start));
      start = end + 1;
    }
  } else {
    H5G_info_t info;
    H5Gget_info(chans.get(), &info);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char buf[1024];
      const ssize_t n = H5Lget_name_by_idx(chans.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, buf,
                                           sizeof buf, H5P_DEFAULT);
      if (n > 0) names.emplace_back(buf, static_cast<std::size_t>(n));
    }
  }
  for (const auto& name : names) {
    if (H5Lexists(chans.get(), name.c_str(), H5P_DEFAULT) <= 0) {
      throw InputError(SourceMark{path, 0, 0}, "/channels/" + name, "missing dataset");
    }
    Handle ds(H5Dopen2(chans.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    auto values = ReadDoubles(ds.get(), path, "/channels/" + name);
    if (values.size() != ts.size()) {
      throw InputError(SourceMark{path, 0, 0}, "/channels/" + name,
                       fmt::format("has {} samples but /time has {}", values.size(), ts.size()));
    }
    ts.Add(name, ReadStringAttribute(ds.get(), "unit"), ReadStringAttribute(ds.get(), "description"),
           std::move(values));
  }
  if (H5Lexists(file.get(), "metadata", H5P_DEFAULT) > 0) {
    Handle meta(H5Gopen2(file.get(), "metadata", H5P_DEFAULT), H5Gclose);
    H5G_info_t info;
    H5Gget_info(meta.get(), &info);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char buf[1024];
      const ssize_t n = H5Lget_name_by_idx(meta.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, buf,
                                           sizeof buf, H5P_DEFAULT);
      if (n <= 0) continue;
      const std::string key(buf, static_cast<std::size_t>(n));
      Handle ds(H5Dopen2(meta.get(), key.c_str(), H5P_DEFAULT), H5Dclose);
      ts.metadata()[key] = ReadStringDataset(ds.get());
    }
  }
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (!(ts.time()[i] > ts.time()[i - 1])) {
      throw InputError(SourceMark{path, 0, 0}, "/time",
                       fmt::format("time is not strictly increasing at sample {}", i));
    }
  }
  return ts;
}

}  // namespace emaphm::io
