#pragma once
// SIGINT and SIGTERM stop a run the same way: the first one sets the flag the executor polls
// (RunOptions::interrupt), so queued work is drained and the report, profile, trace and trial tables are still
// written; the verb then exits 128 + the signal number (130, 143), as shells report a process a signal ended. A
// second signal exits at once, without waiting for the drain.

#include <atomic>

namespace pushflow::cli {

// While one lives, SIGINT and SIGTERM set its flag. The handlers are installed even where the signal was inherited
// as ignored (a background job of a non-interactive shell ignores SIGINT), and the previous ones are restored at
// destruction. One at a time.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  const std::atomic<bool>* flag() const;  // for RunOptions::interrupt
  bool received() const;
  int signal_number() const;  // 0 while none arrived
  int exit_code() const;      // 128 + signal_number(), or 0
  const char* signal_name() const;  // "SIGINT", "SIGTERM", or ""
};

}  // namespace pushflow::cli
