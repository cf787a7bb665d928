// Placeholder until the diagnose command lands: registers nothing.
#include "commands.h"

namespace emaphm::cli {
void RegisterDiagnose(CLI::App& /*app*/, int& /*exit_code*/) {}
}  // namespace emaphm::cli
