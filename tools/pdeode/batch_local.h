#pragma once
// `pdeode batch -j N` on one machine: N worker processes (fork), each carrying out one run after
// another as the parent hands them out over a pipe (a process per run cost 25 ms a run).
// Processes rather than threads: a run that crashes or aborts takes only its own worker down (the
// batch records the run failed, starts another worker and goes on), and nothing in the run path — plugins,
// expression parsers, the integrator — has to be thread-safe. (HDF5 is built thread-safe on
// Debian, but behind one global lock, which would serialise every write.)

#include "batch_progress.h"
#include "pdeode/batch/batch_plan.h"
#include "pdeode/batch/run_executor.h"

namespace pdeode {
class PluginRegistry;
}

namespace pdeode::cli {

/// The task of one planned run.
batch::RunTask TaskOf(const batch::BatchPlan& plan, const batch::PlannedRun& run);

/// Carries out the plan's runs that are to be run, `jobs` at a time; reports each to `progress`.
void RunLocally(const batch::BatchPlan& plan, int jobs, PluginRegistry& registry, BatchProgress& progress);

}  // namespace pdeode::cli
