#include "tuner/cli/cli.h"

int main(int argc, char** argv) { return ringtune::RunCli(argc, argv); }
