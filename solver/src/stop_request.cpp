#include "gcm/solver/stop_request.hpp"

#include <atomic>

namespace gcm::solver {
namespace {

std::atomic<bool> stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler sets it");

}  // namespace

void request_stop() noexcept {
  stop.store(true, std::memory_order_relaxed);
}

bool stop_requested() noexcept {
  return stop.load(std::memory_order_relaxed);
}

void clear_stop_request() noexcept {
  stop.store(false, std::memory_order_relaxed);
}

}  // namespace gcm::solver
