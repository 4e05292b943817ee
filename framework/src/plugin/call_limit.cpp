#include "pdeode/plugin/call_limit.h"

#include <fmt/format.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

namespace pdeode {
namespace {

using Clock = std::chrono::steady_clock;

struct TimedCall {
  Clock::time_point start;
  std::string plugin;
  std::string call;
};

/// Never destroyed: the detached watchdog may still wait on it while static objects are torn down
/// at exit.
struct Watchdog {
  std::mutex mutex;
  std::condition_variable wake;
  std::map<unsigned long long, TimedCall> calls;  // calls may overlap (threads of a design)
  unsigned long long next_id = 1;
  pid_t running_in = 0;  // the process whose watchdog thread runs; a forked child has none
};

std::atomic<double> limit_seconds{0.0};
std::atomic<PluginCallExpiry> expiry_hook{nullptr};

Watchdog* watchdog_state = nullptr;

Watchdog& State() {
  static const bool created = [] {
    watchdog_state = new Watchdog;
    // fork() copies the mutex in whatever state another thread left it: hold it across the fork,
    // so that both sides start with it free, and let the child start its own watchdog.
    pthread_atfork([] { watchdog_state->mutex.lock(); }, [] { watchdog_state->mutex.unlock(); },
                   [] {
                     watchdog_state->calls.clear();
                     watchdog_state->running_in = 0;
                     watchdog_state->mutex.unlock();
                   });
    return true;
  }();
  static_cast<void>(created);
  return *watchdog_state;
}

[[noreturn]] void EndProcess(const TimedCall& call, double limit) {
  const std::string message = fmt::format(
      "plugin '{}': {} has not returned after {:g} s (--plugin-timeout); the plugin hangs, or the "
      "call needs more time than the limit allows",
      call.plugin, call.call, limit);
  if (const PluginCallExpiry hook = expiry_hook.load()) {
    hook(message);  // its owner reports it (a batch: in the run's row)
  } else {
    std::fprintf(stderr, "pdeode: error: %s\n", message.c_str());
  }
  std::fflush(stderr);
  std::_Exit(2);  // no destructors: the hung thread still owns whatever it holds
}

void Watch(Watchdog* watchdog) {
  std::unique_lock<std::mutex> lock(watchdog->mutex);
  for (;;) {
    const double limit = limit_seconds.load();
    if (limit > 0.0) {
      const auto now = Clock::now();
      for (const auto& [id, call] : watchdog->calls) {
        if (std::chrono::duration<double>(now - call.start).count() > limit) EndProcess(call, limit);
      }
    }
    // A tenth of the limit, at most a second: the process ends close to the limit it names.
    const double period = limit > 0.0 ? std::min(1.0, 0.1 * limit) : 1.0;
    watchdog->wake.wait_for(lock, std::chrono::duration<double>(period));
  }
}

}  // namespace

void SetPluginCallLimit(double seconds) { limit_seconds.store(seconds > 0.0 ? seconds : 0.0); }

double PluginCallLimit() { return limit_seconds.load(); }

void SetPluginCallExpiry(PluginCallExpiry hook) { expiry_hook.store(hook); }

PluginCallTimer::PluginCallTimer(const std::string& plugin, const std::string& call) {
  if (limit_seconds.load() <= 0.0) return;
  Watchdog& watchdog = State();
  std::lock_guard<std::mutex> lock(watchdog.mutex);
  if (watchdog.running_in != getpid()) {
    std::thread(Watch, &watchdog).detach();
    watchdog.running_in = getpid();
  }
  id_ = watchdog.next_id++;
  watchdog.calls.emplace(id_, TimedCall{Clock::now(), plugin, call});
}

PluginCallTimer::~PluginCallTimer() {
  if (id_ == 0) return;
  Watchdog& watchdog = State();
  std::lock_guard<std::mutex> lock(watchdog.mutex);
  watchdog.calls.erase(id_);
}

}  // namespace pdeode
