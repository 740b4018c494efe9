#pragma once
// The geppetto command's subcommands. Exit status: 0 success, 1 bad input file, 2 bad usage.
namespace gp::cli {
int run(int argc, char** argv);
}
