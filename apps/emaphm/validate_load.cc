#include "validate_load.h"

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/io/cranfield_import.h"
#include "emaphm/validation/cycle.h"

namespace emaphm::cli {

LoadedRigCycles LoadRigCycleDirectory(const std::string& directory, const io::ChannelMap* map,
                                      bool skip_bad_cycles,
                                      const validation::FeatureOptions& features) {
  LoadedRigCycles out;
  for (const std::string& path : io::ListCranfieldFiles(directory)) {
    const io::RecordedCyclesFile file = io::ReadCranfieldFile(path, map);
    for (const TimeSeries& ts : file.cycles) {
      const validation::RigCycle cycle = validation::RigCycleFromTimeSeries(ts);
      try {
        out.records.push_back(validation::MakeCycleRecord(cycle, {}, features));
      } catch (const InputError& e) {
        if (!skip_bad_cycles) throw;
        ++out.skipped;
        out.skip_log += fmt::format("  {}\n", e.what());
      }
    }
  }
  return out;
}

}  // namespace emaphm::cli
