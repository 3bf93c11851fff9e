// SIGINT and SIGTERM handled by one function while a StopSignals lives, and the handlers that
// were there before put back after it: how a run (sim/runner.cpp) and a sweep (app/sweep.cpp)
// hear that they are asked to stop. The handler must be async-signal-safe (set an atomic flag).
#pragma once

#include <csignal>

namespace bolus {

class StopSignals {
  public:
    explicit StopSignals(void (*handler)(int))
        : interrupt_(std::signal(SIGINT, handler)), terminate_(std::signal(SIGTERM, handler)) {}
    ~StopSignals() {
        std::signal(SIGINT, interrupt_ == SIG_ERR ? SIG_DFL : interrupt_);
        std::signal(SIGTERM, terminate_ == SIG_ERR ? SIG_DFL : terminate_);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    void (*interrupt_)(int);
    void (*terminate_)(int);
};

}  // namespace bolus
