// sbcorla: plan how a team of heterogeneous robots shares sensing and computation.

#include "commands.hpp"

int main(int argc, char** argv) { return sbcorla::cli::runCli(argc, argv); }
