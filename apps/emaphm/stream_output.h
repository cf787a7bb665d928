#pragma once
// Edge glue between the simulator and the file writers: a sim::LogObserver that streams the
// selected outputs of every logged row to an io::TimeSeriesWriter (HDF5 or CSV), so a
// simulation of any length writes its file with one block of rows in memory. The file appears
// only on Commit() (after a successful run).

#include <cstddef>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "emaphm/io/time_series_writer.h"
#include "emaphm/sim/simulator.h"

namespace emaphm::cli {

class StreamingOutput final : public sim::LogObserver {
 public:
  /// `format` is "hdf5" or "csv"; `patterns` select channels by glob (empty = all outputs).
  /// The writer is opened at OnStart (when the system's outputs are known).
  StreamingOutput(std::string path, std::string format, std::vector<std::string> patterns,
                  std::map<std::string, std::string> metadata, std::size_t expected_rows);

  void OnStart(const sim::System& system) override;
  void OnRow(double t, std::span<const double> outputs) override;

  /// Finishes the file and moves it into place.
  void Commit();
  [[nodiscard]] std::size_t rows() const { return writer_ ? writer_->rows() : 0; }
  [[nodiscard]] std::size_t channels() const { return selected_.size(); }

 private:
  std::string path_, format_;
  std::vector<std::string> patterns_;
  std::map<std::string, std::string> metadata_;
  std::size_t expected_rows_;
  std::vector<int> selected_;  // output indices
  std::vector<double> row_;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

}  // namespace emaphm::cli
