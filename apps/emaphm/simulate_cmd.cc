// Placeholder until the simulate command lands: registers nothing.
#include "commands.h"

namespace emaphm::cli {
void RegisterSimulate(CLI::App& /*app*/, int& /*exit_code*/) {}
}  // namespace emaphm::cli
