#pragma once
// Loading a directory of recorded rig-cycle CSV files into validation records (validate_load.cc).

#include <string>
#include <vector>

#include "emaphm/io/channel_map.h"
#include "emaphm/validation/rig_validation.h"

namespace emaphm::cli {

struct LoadedRigCycles {
  std::vector<validation::CycleRecord> records;
  int skipped = 0;
  std::string skip_log;  ///< one line per skipped cycle
};

/// Reads every *.csv of `directory` (io::ReadCranfieldFile), segments each cycle and computes
/// its features. An unusable cycle throws its InputError unless `skip_bad_cycles`, in which case
/// it is counted and logged.
[[nodiscard]] LoadedRigCycles LoadRigCycleDirectory(const std::string& directory,
                                                    const io::ChannelMap* map, bool skip_bad_cycles,
                                                    const validation::FeatureOptions& features);

}  // namespace emaphm::cli
