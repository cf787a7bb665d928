#include "stream_output.h"

#include "emaphm/core/error.h"
#include "emaphm/ema/scenario.h"

namespace emaphm::cli {

StreamingOutput::StreamingOutput(std::string path, std::string format,
                                 std::vector<std::string> patterns,
                                 std::map<std::string, std::string> metadata,
                                 std::size_t expected_rows)
    : path_(std::move(path)),
      format_(std::move(format)),
      patterns_(std::move(patterns)),
      metadata_(std::move(metadata)),
      expected_rows_(expected_rows) {}

void StreamingOutput::OnStart(const sim::System& system) {
  const auto& outs = system.outputs();
  std::vector<std::string> names;
  for (const auto& o : outs) names.push_back(o.name);
  const auto keep = patterns_.empty() ? names : ema::SelectChannels(names, patterns_);
  std::vector<io::ChannelSpec> specs;
  selected_.clear();
  for (const auto& n : keep) {
    const int i = system.FindOutput(n);
    EMAPHM_CHECK(i >= 0, "selected channel is not an output");
    selected_.push_back(i);
    const auto& o = outs[static_cast<std::size_t>(i)];
    specs.push_back({o.name, o.unit, o.description});
  }
  row_.assign(selected_.size(), 0.0);
  io::WriterOptions options;
  options.expected_rows = expected_rows_;
  writer_ = format_ == "csv" ? io::OpenCsvWriter(path_, std::move(specs), metadata_, options)
                             : io::OpenHdf5Writer(path_, std::move(specs), metadata_, options);
}

void StreamingOutput::OnRow(double t, std::span<const double> outputs) {
  for (std::size_t c = 0; c < selected_.size(); ++c) {
    row_[c] = outputs[static_cast<std::size_t>(selected_[c])];
  }
  writer_->AppendRow(t, row_.data());
}

void StreamingOutput::Commit() {
  EMAPHM_CHECK(writer_ != nullptr, "StreamingOutput::Commit before the run started");
  writer_->Commit();
}

}  // namespace emaphm::cli
