// Placeholder until the design command lands: registers nothing.
#include "commands.h"

namespace emaphm::cli {
void RegisterDesign(CLI::App& /*app*/, int& /*exit_code*/) {}
}  // namespace emaphm::cli
