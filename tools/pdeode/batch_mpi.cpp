#include "batch_mpi.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "batch_local.h"
#include "pdeode/batch/run_executor.h"
#include "pdeode/core/error.h"

#if PDEODE_WITH_MPI
#include <mpi.h>
#endif

namespace pdeode::cli {

bool MpiWorld::Launched() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

#if !PDEODE_WITH_MPI

bool MpiWorld::Available() { return false; }
MpiWorld::MpiWorld() {
  throw InputError(
      "this pdeode was built without MPI (find_package(MPI) failed); install "
      "libopenmpi-dev and rebuild, or run 'pdeode batch -j N' without mpirun");
}
MpiWorld::~MpiWorld() = default;
void MpiWorld::DistributeRuns(const batch::BatchPlan&, PluginRegistry&, BatchProgress&) {}
void MpiWorld::StopWorkers() {}
void MpiWorld::ServeRuns(PluginRegistry*, const std::string&) {}
void MpiWorld::Abort() { std::abort(); }

#else

namespace {

enum Tag : int {
  kRequest = 1,  ///< rank > 0 -> 0: "give me a run"; carries the result of the previous one
  kTask = 2,     ///< 0 -> rank: a serialised run
  kStop = 3,     ///< 0 -> rank: no runs left
};

// Fields are separated by NUL, which no argument, path or scenario text can contain (a scenario
// with a NUL byte is refused when it is read: YAML allows none).
std::string Join(const std::vector<std::string>& fields) {
  std::string text;
  for (const auto& field : fields) text += field + '\0';
  return text;
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\0', start)) != std::string::npos; start = end + 1) {
    fields.push_back(text.substr(start, end - start));
  }
  return fields;
}

/// Paths travel absolute: a rank's working folder need not be rank 0's.
std::string SerializeTask(std::size_t index, const batch::RunTask& task) {
  namespace fs = std::filesystem;
  std::vector<std::string> fields = {std::to_string(index), task.id,
                                     fs::absolute(task.scenario_file).string(),
                                     fs::absolute(task.output).string(), fs::absolute(task.log).string(),
                                     task.strict ? "strict" : "lenient", task.scenario_text};
  fields.insert(fields.end(), task.overrides.begin(), task.overrides.end());
  return Join(fields);
}

std::pair<std::size_t, batch::RunTask> DeserializeTask(const std::string& text) {
  const auto fields = Split(text);
  PDEODE_DEMAND(fields.size() >= 7);
  batch::RunTask task{fields[1], fields[2], {fields.begin() + 7, fields.end()}, fields[3], fields[4],
                      fields[5] == "strict", fields[6]};
  return {std::stoul(fields[0]), task};
}

struct Finished {
  std::size_t index;
  batch::RunOutcome outcome;
};

std::string SerializeResult(const Finished& finished) {
  return Join({std::to_string(finished.index), finished.outcome.complete ? "1" : "0",
               fmt::format("{}", finished.outcome.seconds), finished.outcome.message});
}

Finished DeserializeResult(const std::string& text) {
  const auto fields = Split(text);
  PDEODE_DEMAND(fields.size() == 4);
  Finished finished;
  finished.index = std::stoul(fields[0]);
  finished.outcome.complete = fields[1] == "1";
  finished.outcome.seconds = std::stod(fields[2]);
  finished.outcome.message = fields[3];
  return finished;
}

void Send(const std::string& payload, int destination, int tag) {
  MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

/// Waits for a message by polling: a blocking MPI_Recv spins a core at 100% in Open MPI, which
/// on a small machine takes the core away from the runs.
std::string Receive(int source, int tag, MPI_Status* status) {
  int ready = 0;
  while (MPI_Iprobe(source, tag, MPI_COMM_WORLD, &ready, status), ready == 0) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  int count = 0;
  MPI_Get_count(status, MPI_CHAR, &count);
  std::string payload(static_cast<std::size_t>(count), '\0');
  MPI_Recv(payload.data(), count, MPI_CHAR, status->MPI_SOURCE, status->MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return payload;
}

/// The runs still to hand out, shared by rank 0's main thread and its run thread.
class WorkQueue {
 public:
  explicit WorkQueue(const batch::BatchPlan& plan) {
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (plan.runs[i].run) pending_.push_back(i);
    }
  }
  bool Take(std::size_t* index) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.empty()) return false;
    *index = pending_.front();
    pending_.pop_front();
    return true;
  }
  void Report(Finished finished) {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished_.push_back(std::move(finished));
  }
  std::vector<Finished> DrainFinished() {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Finished> drained(finished_.begin(), finished_.end());
    finished_.clear();
    return drained;
  }

 private:
  std::mutex mutex_;
  std::deque<std::size_t> pending_;
  std::deque<Finished> finished_;
};

/// Open MPI's default point-to-point layer is chosen by probing every transport it was built with
/// (UCX, libfabric, PSM, ...): 0.2 s a rank on a machine that has none of them. A batch sends a run
/// index and a record of a few hundred bytes per run, so when every rank is on this node the plain
/// ob1 layer over shared memory serves it as well. Across nodes the site's configuration (its
/// openmpi-mca-params.conf, which an environment variable would override) decides; so does a
/// choice the user made (`--mca pml`, OMPI_MCA_pml, which mpirun passes on). docs/batch.md.
void PreferPlainPointToPoint() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* local_size = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const bool one_node = size != nullptr && local_size != nullptr && std::string(size) == local_size;
  if (one_node && std::getenv("OMPI_MCA_pml") == nullptr) setenv("OMPI_MCA_pml", "ob1", 0);
}

}  // namespace

bool MpiWorld::Available() { return true; }

MpiWorld::MpiWorld() {
  PreferPlainPointToPoint();
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  threads_ = provided >= MPI_THREAD_FUNNELED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

void MpiWorld::StopWorkers() {
  for (int rank = 1; rank < size_; ++rank) {
    MPI_Status status;
    Receive(rank, kRequest, &status);  // each rank asks once before it learns there is no work
    Send("", rank, kStop);
  }
}

void MpiWorld::ServeRuns(PluginRegistry* registry, const std::string& problem) {
  std::string result;  // of the previous run; empty for the first request
  while (true) {
    Send(result, 0, kRequest);
    MPI_Status status;
    const std::string payload = Receive(0, MPI_ANY_TAG, &status);
    if (status.MPI_TAG == kStop) return;
    const auto [index, task] = DeserializeTask(payload);
    batch::RunOutcome outcome;
    if (registry != nullptr) {
      outcome = batch::ExecuteRun(task, *registry);
    } else {
      outcome.message = fmt::format("MPI rank {}: {}", rank_, problem);
      try {
        batch::FinishFailedRun(task, outcome.message);
      } catch (const Error&) {
        // Rank 0 reports the message; the missing file makes a rerun do the run again.
      }
    }
    result = SerializeResult({index, outcome});
  }
}

void MpiWorld::Abort() {
  MPI_Abort(MPI_COMM_WORLD, 3);
  std::abort();  // MPI_Abort does not return
}

void MpiWorld::DistributeRuns(const batch::BatchPlan& plan, PluginRegistry& registry,
                              BatchProgress& progress) {
  WorkQueue queue(plan);
  const auto report = [&](const Finished& finished) {
    const auto& run = plan.runs[finished.index];
    progress.Finished(run.sweep_run.id, finished.outcome.complete, finished.outcome.seconds,
                      finished.outcome.message);
  };
  // Rank 0's own share, in a thread: only this thread touches HDF5 and the registry meanwhile.
  std::atomic<bool> local_done{false};
  const auto work = [&]() {
    for (std::size_t index; queue.Take(&index);) {
      queue.Report({index, batch::ExecuteRun(TaskOf(plan, plan.runs[index]), registry)});
    }
    local_done = true;
  };
  if (size_ == 1 && !threads_) {  // alone and without threads: no one to coordinate, just run
    for (std::size_t index; queue.Take(&index);) {
      report({index, batch::ExecuteRun(TaskOf(plan, plan.runs[index]), registry)});
    }
    return;
  }
  std::thread local_worker;
  if (threads_) local_worker = std::thread(work);

  int serving = size_ - 1;  // ranks not yet told to stop
  while (serving > 0 || (local_worker.joinable() && !local_done)) {
    for (const auto& finished : queue.DrainFinished()) report(finished);  // progress as it happens
    int ready = 0;
    MPI_Status status;
    if (serving > 0) MPI_Iprobe(MPI_ANY_SOURCE, kRequest, MPI_COMM_WORLD, &ready, &status);
    if (ready == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    const std::string payload = Receive(status.MPI_SOURCE, kRequest, &status);
    if (!payload.empty()) report(DeserializeResult(payload));
    std::size_t index = 0;
    if (queue.Take(&index)) {
      Send(SerializeTask(index, TaskOf(plan, plan.runs[index])), status.MPI_SOURCE, kTask);
    } else {
      Send("", status.MPI_SOURCE, kStop);
      --serving;
    }
  }
  if (local_worker.joinable()) local_worker.join();
  for (const auto& finished : queue.DrainFinished()) report(finished);
}

#endif

}  // namespace pdeode::cli
