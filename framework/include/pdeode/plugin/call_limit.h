#pragma once
/// @file
/// A bound on the time one call into plugin code may take. Plugin code runs in the host's
/// process, so a plugin that never returns (an endless loop, a sleep, a deadlock) cannot be
/// interrupted and unwound; the only bounded answer is to end the process with one line that
/// names the plugin and the call (exit 2, like any refused input: the run file it was writing is
/// not marked complete). The command line sets the limit (`--plugin-timeout`); a library user
/// (the Python module) has none by default, since ending an interpreter is not theirs to decide.

#include <string>

namespace pdeode {

/// Seconds one plugin call may take; 0 means no limit (the default).
void SetPluginCallLimit(double seconds);
double PluginCallLimit();

/// Called on the watchdog's thread with the error line (no "pdeode: error: " prefix, no newline)
/// just before the process ends, e.g. by a batch's worker to pass it on as its run's failure.
/// nullptr: none (the default).
using PluginCallExpiry = void (*)(const std::string& message);
void SetPluginCallExpiry(PluginCallExpiry hook);

/// Times one plugin call for as long as it lives. When the limit passes before it is destroyed,
/// a watchdog thread prints "pdeode: error: plugin '<plugin>': <call> has not returned after
/// <limit> s ..." to stderr and ends the process with status 2. Cheap when no limit is set.
/// Works in forked children (batch workers): the watchdog is started again there.
class PluginCallTimer {
 public:
  PluginCallTimer(const std::string& plugin, const std::string& call);
  ~PluginCallTimer();
  PluginCallTimer(const PluginCallTimer&) = delete;
  PluginCallTimer& operator=(const PluginCallTimer&) = delete;

 private:
  unsigned long long id_ = 0;  // 0: not timed
};

}  // namespace pdeode
