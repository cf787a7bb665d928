// The byte form of a run record: every field arrives bit-exact (NaN, infinities, signed zero,
// strings with NUL bytes, detections); the planned run comes from the receiver's plan; truncated,
// padded, foreign or out-of-plan bytes are refused with the offset named.
#include "emaphm/workflow/campaign_wire.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "emaphm/workflow/campaign_store.h"

namespace emaphm::workflow {
namespace {

std::vector<PlannedRun> Plan() {
  std::vector<PlannedRun> plan(3);
  for (int i = 0; i < 3; ++i) {
    plan[i].id = i;
    plan[i].name = "run" + std::to_string(i);
    plan[i].seed = 1000u + static_cast<uint64_t>(i);
    plan[i].parameters = {{"test.motor.resistance", 1.2 + i}};
  }
  return plan;
}

RunRecord Sample(const std::vector<PlannedRun>& plan) {
  RunRecord r;
  r.run = plan[2];
  r.envelope = "hot";
  r.status = RunStatus::kTimeout;
  r.message = std::string("a\0b", 3);
  r.wall_s = 0.125;
  r.simulate_s = 0.1;
  r.diagnose_s = -0.0;
  r.onset_s = std::numeric_limits<double>::quiet_NaN();
  r.expected_output = "winding_short";
  r.truth_severity = std::numeric_limits<double>::infinity();
  r.simulated_s = 4.999999999999999;
  r.detected = true;
  r.detection_delay_s = 0.1 + 0.2;
  r.isolated_output = "unknown";
  r.isolated_correct = false;
  r.isolation_delay_s = -std::numeric_limits<double>::infinity();
  r.estimated_severity = std::numeric_limits<double>::denorm_min();
  r.estimated_sigma = 1e308;
  r.false_alarms = 7;
  r.fault_free_s = 2.5;
  r.detections = {{"winding_short", 2.6, 3.1, -1.0, 0.97, 0.16, 0.01},
                  {"", std::nan(""), 0.0, 1.0, 0.0, 0.0, 0.0}};
  return r;
}

TEST(CampaignWire, RecordArrivesBitExact) {
  const std::vector<PlannedRun> plan = Plan();
  const RunRecord r = Sample(plan);
  const RunRecord back = DecodeRunRecord(EncodeRunRecord(r), plan);
  // The result tables hold every stored field at 17 digits (NaN printed as nan).
  EXPECT_EQ(ResultTablesText({back}), ResultTablesText({r}));
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.run.seed, 1002u);
  EXPECT_EQ(std::bit_cast<uint64_t>(back.diagnose_s), std::bit_cast<uint64_t>(-0.0));
  EXPECT_EQ(std::bit_cast<uint64_t>(back.onset_s), std::bit_cast<uint64_t>(r.onset_s));
  EXPECT_EQ(back.wall_s, 0.125);  // timings travel too (rank 0 stores them)
  ASSERT_EQ(back.detections.size(), 2u);
  EXPECT_EQ(back.detections[0].confirmed_s, 3.1);
  EXPECT_TRUE(std::isnan(back.detections[1].first_exceed_s));
}

TEST(CampaignWire, MalformedBytesAreRefused) {
  const std::vector<PlannedRun> plan = Plan();
  const std::string bytes = EncodeRunRecord(Sample(plan));
  const auto refused = [&](const std::string& b, const std::string& what) {
    try {
      (void)DecodeRunRecord(b, plan);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(bytes.substr(0, bytes.size() - 1), "truncated at byte");
  refused(bytes.substr(0, 3), "truncated at byte 0 of 3");
  refused(bytes + "x", "1 trailing bytes");
  refused("XXXX" + bytes.substr(4), "bad magic");
  std::string other = bytes;
  other[4] = 9;  // version
  refused(other, "version 9");
  // The plan of the receiver has two runs: id 2 is not in it.
  try {
    (void)DecodeRunRecord(bytes, std::vector<PlannedRun>(plan.begin(), plan.begin() + 2));
    ADD_FAILURE() << "accepted a run id outside the plan";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run id 2 is not in the plan of 2 runs"), std::string::npos);
  }
  // A detection count far beyond the bytes left is refused before allocating.
  RunRecord none = Sample(plan);
  none.detections.clear();
  std::string huge = EncodeRunRecord(none);
  huge[huge.size() - 1] = '\x7f';
  refused(huge, "detections do not fit");
}

}  // namespace
}  // namespace emaphm::workflow
