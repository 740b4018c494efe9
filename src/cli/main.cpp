// geppetto: the command line. Each subcommand lives in its own file; this one only dispatches.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/commands.h"

int main(int argc, char** argv) { return gp::cli::run(argc, argv); }
