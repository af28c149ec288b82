#pragma once
// What every rank but 0 of an mpirun does in the commands that spread a study's runs
// (experiment, tune): it runs what rank 0 hands out, and nothing else.

#include "interrupt.hpp"
#include "sbcorla/cluster/distributed_study.hpp"

namespace sbcorla::cli {

/// Serves rank 0's runs until it says stop, when this process is not rank 0 (Ctrl-C
/// abandons the run in flight). Returns whether it did: the command is then done.
inline bool servedRankZero(const MpiWorld& world) {
  if (world.leader()) return false;
  const StopOnSignal signals;
  serveRuns(world, signals.flag());
  return true;
}

}  // namespace sbcorla::cli
