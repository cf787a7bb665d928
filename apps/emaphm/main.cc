// emaphm: command-line front of the ema-phm workbench. See README.md for a tour.
#include "commands.h"

int main(int argc, char** argv) { return emaphm::cli::RunCli(argc, argv); }
