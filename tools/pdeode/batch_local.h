#pragma once
// `pdeode batch -j N` on one machine: every run in a worker process of its own (fork), N at a
// time. Processes rather than threads: a run that crashes or aborts takes only its own process
// down (the batch records it failed and goes on), and nothing in the run path — plugins,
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
