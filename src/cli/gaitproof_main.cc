// gaitproof: verifies a biped walking controller in closed loop against interchangeable
// plants, in seeded Monte Carlo campaigns watched by runtime monitors (cli/commands.h).
#include "cli/commands.h"

int main(int argc, char** argv) { return gaitproof::cli::Main(argc, argv); }
