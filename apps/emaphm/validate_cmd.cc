// Placeholder until the validate command lands: registers nothing.
#include "commands.h"

namespace emaphm::cli {
void RegisterValidate(CLI::App& /*app*/, int& /*exit_code*/) {}
}  // namespace emaphm::cli
