#include "emaphm/workflow/campaign_wire.h"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace emaphm::workflow {

namespace {

constexpr uint32_t kMagic = 0x52414d45;  // "EMAR"
constexpr uint32_t kVersion = 1;

static_assert(std::endian::native == std::endian::little,
              "the run-record wire format is written for little-endian hosts");

class Writer {
 public:
  void U32(uint32_t v) { Raw(&v, sizeof v); }
  void I64(int64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Str(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    out_.append(s);
  }
  std::string Take() { return std::move(out_); }

 private:
  void Raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view b) : b_(b) {}
  uint32_t U32() { return Pod<uint32_t>(); }
  int64_t I64() { return Pod<int64_t>(); }
  double F64() { return Pod<double>(); }
  std::string Str() {
    const uint32_t n = U32();
    Need(n);
    std::string s(b_.substr(at_, n));
    at_ += n;
    return s;
  }
  void End() const {
    if (at_ != b_.size()) {
      throw std::runtime_error(
          fmt::format("run record: {} trailing bytes after offset {}", b_.size() - at_, at_));
    }
  }
  std::size_t at() const { return at_; }

 private:
  template <class T>
  T Pod() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  void Need(std::size_t n) const {
    if (b_.size() - at_ < n) {
      throw std::runtime_error(fmt::format("run record: truncated at byte {} of {} (needs {} more)",
                                           at_, b_.size(), n));
    }
  }
  std::string_view b_;
  std::size_t at_ = 0;
};

}  // namespace

std::string EncodeRunRecord(const RunRecord& r) {
  Writer w;
  w.U32(kMagic);
  w.U32(kVersion);
  w.I64(r.run.id);
  w.Str(r.envelope);
  w.U32(static_cast<uint32_t>(r.status));
  w.Str(r.message);
  for (double v : {r.wall_s, r.simulate_s, r.diagnose_s, r.onset_s}) w.F64(v);
  w.Str(r.expected_output);
  for (double v : {r.truth_severity, r.simulated_s}) w.F64(v);
  w.U32(r.detected ? 1 : 0);
  w.F64(r.detection_delay_s);
  w.Str(r.isolated_output);
  w.U32(r.isolated_correct ? 1 : 0);
  for (double v : {r.isolation_delay_s, r.estimated_severity, r.estimated_sigma}) w.F64(v);
  w.I64(r.false_alarms);
  w.F64(r.fault_free_s);
  w.U32(static_cast<uint32_t>(r.detections.size()));
  for (const Detection& d : r.detections) {
    w.Str(d.output);
    for (double v : {d.first_exceed_s, d.confirmed_s, d.cleared_s, d.confidence, d.severity,
                     d.severity_sigma}) {
      w.F64(v);
    }
  }
  return w.Take();
}

RunRecord DecodeRunRecord(std::string_view bytes, const std::vector<PlannedRun>& plan) {
  Reader in(bytes);
  if (in.U32() != kMagic) throw std::runtime_error("run record: not a run record (bad magic)");
  if (const uint32_t v = in.U32(); v != kVersion) {
    throw std::runtime_error(fmt::format("run record: version {} (this build reads {})", v, kVersion));
  }
  RunRecord r;
  const int64_t id = in.I64();
  if (id < 0 || id >= static_cast<int64_t>(plan.size()) || plan[static_cast<std::size_t>(id)].id != id) {
    throw std::runtime_error(
        fmt::format("run record: run id {} is not in the plan of {} runs", id, plan.size()));
  }
  r.run = plan[static_cast<std::size_t>(id)];
  r.envelope = in.Str();
  const uint32_t status = in.U32();
  if (status >= EnumNames(RunStatus{}).size()) {
    throw std::runtime_error(fmt::format("run record: unknown status {} at byte {}", status, in.at() - 4));
  }
  r.status = static_cast<RunStatus>(status);
  r.message = in.Str();
  for (double* v : {&r.wall_s, &r.simulate_s, &r.diagnose_s, &r.onset_s}) *v = in.F64();
  r.expected_output = in.Str();
  for (double* v : {&r.truth_severity, &r.simulated_s}) *v = in.F64();
  r.detected = in.U32() != 0;
  r.detection_delay_s = in.F64();
  r.isolated_output = in.Str();
  r.isolated_correct = in.U32() != 0;
  for (double* v : {&r.isolation_delay_s, &r.estimated_severity, &r.estimated_sigma}) *v = in.F64();
  r.false_alarms = static_cast<int>(in.I64());
  r.fault_free_s = in.F64();
  const uint32_t n = in.U32();
  // Each detection takes at least 4 + 6 * 8 bytes: a count beyond the bytes left is malformed
  // (and is refused before any allocation of that size).
  if (n > (bytes.size() - in.at()) / 52) {
    throw std::runtime_error(fmt::format("run record: {} detections do not fit in {} bytes", n,
                                         bytes.size() - in.at()));
  }
  r.detections.resize(n);
  for (Detection& d : r.detections) {
    d.output = in.Str();
    for (double* v : {&d.first_exceed_s, &d.confirmed_s, &d.cleared_s, &d.confidence, &d.severity,
                      &d.severity_sigma}) {
      *v = in.F64();
    }
  }
  in.End();
  return r;
}

}  // namespace emaphm::workflow
