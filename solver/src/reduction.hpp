#pragma once
// Sums whose round-off does not depend on the thread count: fixed chunks are summed
// in parallel, then the chunk sums in order. Results are bit-identical for 1 or N
// threads (docs/design.md §5: determinism).
#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace gcm::solver::detail {

// How work is split between threads. The defaults are the production values; tests
// shrink them (set_grain) so that a bed of a few dozen spheres runs every parallel
// branch and sums in several chunks, which the thread-count tests then compare bit
// for bit. Each loop reads the grain once, at its start.
struct Grain {
  // Items per partial sum (deterministic_sum) and particles per chunk of the contact
  // sums (mechanics.cpp): fixed, whatever the thread count, so the bits are too.
  int chunk = 2048;
  // Loops shorter than this run on one thread: a parallel region costs more than it
  // saves, and small packings would spend their time waiting for threads.
  int parallel_min = 4096;
  // Sums shorter than this run on one thread (the chunks, hence the bits, stay the same):
  // a chunk is about a microsecond of work, and a parallel region for two of them cost
  // more than it saved. The 400-sphere nonlocal example (its only sums of two chunks or
  // more are Anderson's dot products over the candidate contacts) took 3.7x longer on
  // two threads than on one under ASan.
  int parallel_sum_min = 8 * 2048;
};

inline Grain& grain_storage() {
  static Grain grain;
  return grain;
}
inline const Grain& grain() {
  return grain_storage();
}
// Tests only, between solves (not thread-safe). The chunk changes the round-off of every
// sum, so results match the defaults' only to round-off.
inline void set_grain(const Grain& grain) {
  if (grain.chunk < 1 || grain.parallel_min < 1 || grain.parallel_sum_min < 1) {
    throw std::invalid_argument("set_grain: every grain must be at least 1");
  }
  grain_storage() = grain;
}

template <typename Term>
double deterministic_sum(int count, Term&& term) {
  const int size = grain().chunk;
  const int chunks = (count + size - 1) / size;
  std::vector<double> partial(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (count >= grain().parallel_sum_min)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    double sum = 0.0;
    const int end = std::min(count, (chunk + 1) * size);
    for (int k = chunk * size; k < end; ++k) sum += term(k);
    partial[chunk] = sum;
  }
  double total = 0.0;
  for (double value : partial) total += value;
  return total;
}

inline double dot(const Eigen::Ref<const Eigen::VectorXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>& b) {
  return deterministic_sum(static_cast<int>(a.size()), [&](int k) { return a[k] * b[k]; });
}

}  // namespace gcm::solver::detail
