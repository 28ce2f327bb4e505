#pragma once
// A request from outside to stop the solver (gcm-simulate's SIGINT and SIGTERM handler):
// solves poll it once per Newton or FIRE iteration and end with Termination::interrupted,
// so that a run stops within one iteration and says why instead of dying mid-step.

namespace gcm::solver {

/// Asks every running and later solve to stop. Async-signal-safe (a lock-free atomic
/// store), so a signal handler may call it.
void request_stop() noexcept;

/// True once request_stop() was called (and until clear_stop_request()).
bool stop_requested() noexcept;

/// Withdraws the request (tests; a program that goes on after an interruption).
void clear_stop_request() noexcept;

}  // namespace gcm::solver
