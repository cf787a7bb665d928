// emaphm: command-line front of the ema-phm workbench. See README.md for a tour.
#include "run_cli.h"
#include "emaphm/core/atomic_file.h"

int main(int argc, char** argv) {
  emaphm::InstallTemporaryFileCleanup();  // Ctrl-C or kill leaves no hidden .name.tmpNNN files
  return emaphm::cli::RunCli(argc, argv);
}
