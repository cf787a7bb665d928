#include "emaphm/io/hdf5.h"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/io/time_series_writer.h"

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

namespace {

// Chunked, extendible float64 dataset of length 0.
hid_t CreateExtendible(hid_t parent, const std::string& name, hsize_t chunk) {
  const hsize_t dims[1] = {0};
  const hsize_t maxdims[1] = {H5S_UNLIMITED};
  Handle space(H5Screate_simple(1, dims, maxdims), H5Sclose);
  Handle dcpl(DatasetCreateProps(), H5Pclose);
  const hsize_t chunk_dims[1] = {chunk};
  H5Pset_chunk(dcpl.get(), 1, chunk_dims);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  // No chunk cache: rows arrive in whole chunks (the writer's block is the chunk), which HDF5
  // then writes straight to the file instead of staging them in zero-filled cache buffers.
  Handle dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  H5Pset_chunk_cache(dapl.get(), 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
  return H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                    dapl.get());
}

class Hdf5Writer final : public TimeSeriesWriter {
 public:
  Hdf5Writer(const std::string& path, std::vector<ChannelSpec> channels,
             std::map<std::string, std::string> metadata, const WriterOptions& options)
      : out_(path), channels_(std::move(channels)), metadata_(std::move(metadata)) {
    QuietErrors quiet;  // failures become exceptions; no HDF5 error stack on stderr
    // The block (rows buffered between writes) is the chunk, capped by the expected rows so
    // that a short run does not allocate and touch a long run's buffer.
    block_ = std::max<std::size_t>(1, options.block_rows);
    if (options.expected_rows > 0) block_ = std::min(block_, options.expected_rows);
    const std::size_t chunk = block_;
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    file_ = H5Fcreate(out_.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
    Require(file_ >= 0, "cannot create '" + out_.target() + "'");
    WriteStringAttribute(file_, "format", kFormat);
    WriteStringAttribute(file_, "format_version", "1");
    datasets_.reserve(channels_.size() + 1);
    datasets_.push_back(CreateExtendible(file_, "time", chunk));
    Require(datasets_.back() >= 0, "create dataset time");
    WriteStringAttribute(datasets_.back(), "unit", "s");
    WriteStringAttribute(datasets_.back(), "description", "time since start of run");
    channels_group_ = CreateGroup(file_, "channels");
    Require(channels_group_ >= 0, "create group channels");
    for (const auto& c : channels_) {
      datasets_.push_back(CreateExtendible(channels_group_, c.name, chunk));
      Require(datasets_.back() >= 0, "create dataset " + c.name);
      WriteStringAttribute(datasets_.back(), "unit", c.unit);
      if (!c.description.empty()) WriteStringAttribute(datasets_.back(), "description", c.description);
    }
    // Every value is written before it is read (rows [0, buffered_) of each column): no fill.
    buffer_.reset(new double[datasets_.size() * block_]);
  }

  ~Hdf5Writer() override { Close(); }

  void AppendRow(double time, const double* values) override {
    const std::size_t n = channels_.size();
    buffer_[buffered_] = time;
    for (std::size_t c = 0; c < n; ++c) buffer_[(c + 1) * block_ + buffered_] = values[c];
    if (++buffered_ == block_) FlushBuffer();
  }

  void AppendColumns(std::size_t n, const double* time,
                     const std::vector<const double*>& columns) override {
    EMAPHM_CHECK(columns.size() == channels_.size(), "AppendColumns: wrong number of columns");
    FlushBuffer();
    if (n == 0) return;
    WriteSlab(0, time, n);
    for (std::size_t c = 0; c < columns.size(); ++c) WriteSlab(c + 1, columns[c], n);
    rows_ += n;
  }

  void Commit() override {
    QuietErrors quiet;
    FlushBuffer();
    std::string order;
    for (const auto& c : channels_) {
      order += c.name;
      order += '\n';
    }
    WriteStringDataset(file_, "channel_order", order);
    {
      Handle meta(CreateGroup(file_, "metadata"), H5Gclose);
      Require(meta.ok(), "create group metadata");
      for (const auto& [k, v] : metadata_) WriteStringDataset(meta.get(), k, v);
    }
    Require(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, "flush");
    Close();
    out_.Commit();
  }

  [[nodiscard]] std::size_t rows() const override { return rows_ + buffered_; }
  [[nodiscard]] const std::vector<ChannelSpec>& channels() const override { return channels_; }

 private:
  void WriteSlab(std::size_t d, const double* data, std::size_t n) {
    QuietErrors quiet;
    const hid_t ds = datasets_[d];
    const hsize_t start[1] = {static_cast<hsize_t>(rows_)};
    const hsize_t count[1] = {static_cast<hsize_t>(n)};
    const hsize_t extent[1] = {static_cast<hsize_t>(rows_ + n)};
    Require(H5Dset_extent(ds, extent) >= 0, "extend dataset");
    Handle file_space(H5Dget_space(ds), H5Sclose);
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    Handle mem_space(H5Screate_simple(1, count, nullptr), H5Sclose);
    Require(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                     data) >= 0,
            "write dataset");
  }

  void FlushBuffer() {
    if (buffered_ == 0) return;
    for (std::size_t d = 0; d < datasets_.size(); ++d) {
      WriteSlab(d, buffer_.get() + d * block_, buffered_);
    }
    rows_ += buffered_;
    buffered_ = 0;
  }

  void Close() {
    for (hid_t ds : datasets_) H5Dclose(ds);
    datasets_.clear();
    if (channels_group_ >= 0) H5Gclose(channels_group_);
    channels_group_ = -1;
    if (file_ >= 0) H5Fclose(file_);
    file_ = -1;
  }

  AtomicOutputFile out_;
  std::vector<ChannelSpec> channels_;
  std::map<std::string, std::string> metadata_;
  hid_t file_ = -1;
  hid_t channels_group_ = -1;
  std::vector<hid_t> datasets_;  // time, then one per channel
  std::size_t block_ = 1;
  std::unique_ptr<double[]> buffer_;  // column-major: dataset d at [d * block_, (d + 1) * block_)
  std::size_t buffered_ = 0;
  std::size_t rows_ = 0;  // rows written to the file
};

}  // namespace

std::unique_ptr<TimeSeriesWriter> OpenHdf5Writer(const std::string& path,
                                                 std::vector<ChannelSpec> channels,
                                                 std::map<std::string, std::string> metadata,
                                                 const WriterOptions& options) {
  return std::make_unique<Hdf5Writer>(path, std::move(channels), std::move(metadata), options);
}

void WriteTimeSeriesHdf5(const std::string& path, const TimeSeries& ts) {
  const std::string problem = ts.Validate();
  EMAPHM_CHECK(problem.empty(), problem);
  std::vector<ChannelSpec> specs;
  std::vector<const double*> columns;
  for (const auto& c : ts.channels()) {
    specs.push_back({c.name, c.unit, c.description});
    columns.push_back(c.values.data());
  }
  WriterOptions options;
  options.expected_rows = ts.size();
  auto writer = OpenHdf5Writer(path, std::move(specs), ts.metadata(), options);
  writer->AppendColumns(ts.size(), ts.time().data(), columns);
  writer->Commit();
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
