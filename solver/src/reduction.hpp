#pragma once
// Sums whose round-off does not depend on the thread count: fixed chunks are summed
// in parallel, then the chunk sums in order. Results are bit-identical for 1 or N
// threads (DESIGN.md: determinism).
#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace gcm::solver::detail {

inline constexpr int kChunk = 2048;
// Loops shorter than this run on one thread: a parallel region costs more than it
// saves, and small packings would spend their time waiting for threads.
inline constexpr int kParallelMin = 4096;
// Sums shorter than this run on one thread (the chunks, hence the bits, stay the same):
// a chunk is about a microsecond of work, and a parallel region for two of them cost
// more than it saved. The 400-sphere nonlocal example (its only sums of two chunks or
// more are Anderson's dot products over the candidate contacts) took 3.7x longer on two
// threads than on one under ASan.
inline constexpr int kParallelSumMin = 8 * kChunk;

template <typename Term>
double deterministic_sum(int count, Term&& term) {
  const int chunks = (count + kChunk - 1) / kChunk;
  std::vector<double> partial(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (count >= kParallelSumMin)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    double sum = 0.0;
    const int end = std::min(count, (chunk + 1) * kChunk);
    for (int k = chunk * kChunk; k < end; ++k) sum += term(k);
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
