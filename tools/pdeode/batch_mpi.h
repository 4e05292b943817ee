#pragma once
// `mpirun -n P pdeode batch ...`: the runs spread over the ranks with dynamic load balancing.
// Rank 0 plans the batch, hands out one run at a time to whichever rank asks next and writes the
// summary; between messages it carries out runs itself in a second thread (its main thread does
// all MPI calls: MPI_THREAD_FUNNELED). Every rank writes its runs' files into the output folder,
// which must therefore be visible to every rank (a shared file system on a cluster).
//
// MPI is initialised only when the process was started by an MPI launcher (mpirun, mpiexec,
// srun), which is detected from its environment: a plain `pdeode batch`, and every other
// command, never touches MPI (a singleton MPI_Init is slow and fragile in containers).

#include <memory>
#include <string>

#include "batch_progress.h"
#include "pdeode/batch/batch_plan.h"

namespace pdeode {
class PluginRegistry;
}

namespace pdeode::cli {

class MpiWorld {
 public:
  /// True when an MPI launcher started this process (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK).
  static bool Launched();
  /// Whether this build can use MPI.
  static bool Available();
  /// MPI_Init_thread. @throws InputError when this build has no MPI.
  MpiWorld();
  ~MpiWorld();  ///< MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Rank 0: carries out the plan's runs over all ranks (itself included, when MPI allows a
  /// second thread) and returns when every run has finished and every rank was told to stop.
  void DistributeRuns(const batch::BatchPlan& plan, PluginRegistry& registry, BatchProgress& progress);
  /// Rank 0, when planning failed: tells every other rank to stop.
  void StopWorkers();
  /// Ranks > 0: asks rank 0 for runs and carries them out until told to stop. Without a
  /// registry (its plugins could not be loaded on this rank: `problem`), every run it is given
  /// is recorded failed with that reason, so that rank 0 never waits for a rank that left.
  void ServeRuns(PluginRegistry* registry, const std::string& problem);
  /// Ends every rank at once (rank 0, after an unexpected error while ranks are working).
  [[noreturn]] void Abort();

 private:
  int rank_{0};
  int size_{1};
  bool threads_{false};  ///< MPI_THREAD_FUNNELED provided: rank 0 may run runs in a thread
};

}  // namespace pdeode::cli
