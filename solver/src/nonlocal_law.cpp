#include "gcm/solver/nonlocal_law.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <span>

#include "gcm/solver/hertz.hpp"
#include "reduction.hpp"

namespace gcm::solver {

// A's row for contact c lists its couplings seen from its first particle, then from its
// second, each in the order of that particle's incidence list. Positions are fixed during
// a solve, so A is built once per call; C_p(c,k) = C_p(k,c), so each pair of contacts at a
// particle is computed once and written into both rows (half the square roots and
// divisions; the build was 40 % of a nonlocal run's time at one build per FIRE iteration).
void NonlocalLaw::build_compliance(const ContactNetwork& network, Compliance& coupling) const {
  const double min_half_angle_sine = options_.min_half_angle_sine;
  const int count = network.size();
  const int particles = network.particle_count();
  auto others = [&](int p) { return static_cast<int>(network.contacts_of(p).size()) - 1; };
  coupling.offset.assign(count + 1, 0);
  for (int c = 0; c < count; ++c) {
    const int second = network.second[c];
    coupling.offset[c + 1] =
        coupling.offset[c] + others(network.first[c]) + (is_wall(second) ? 0 : others(second));
  }
  // Where the entries of contact c seen from its end p start.
  auto segment = [&](int c, int p) {
    return coupling.offset[c] + (p == network.first[c] ? 0 : others(network.first[c]));
  };
  coupling.contact.resize(coupling.offset[count]);
  coupling.value.resize(coupling.offset[count]);
  int clamped = 0;
#pragma omp parallel for schedule(static) reduction(+ : clamped) if (count >= detail::kParallelMin)
  for (int p = 0; p < particles; ++p) {
    const std::span<const int> incident = network.contacts_of(p);
    const int size = static_cast<int>(incident.size());
    for (int a = 0; a < size; ++a) {
      const int c = incident[a];
      const Eigen::Vector3d dc = network.direction(c, p);
      const int row_c = segment(c, p);
      for (int b = a + 1; b < size; ++b) {
        const int k = incident[b];
        // s = sin(theta/2) = |d_c - d_k| / 2 for unit directions: no trigonometry.
        double s = 0.5 * (dc - network.direction(k, p)).norm();
        if (s < min_half_angle_sine) {
          s = min_half_angle_sine;
          clamped += 2;
        }
        const double value = nonlocal_compliance(network.material[p], network.radius[p], s);
        // Row c skips c itself (at a < b); row k skips k (at b > a).
        const int in_c = row_c + b - 1;
        const int in_k = segment(k, p) + a;
        coupling.contact[in_c] = k;
        coupling.value[in_c] = value;
        coupling.contact[in_k] = c;
        coupling.value[in_k] = value;
      }
    }
  }
  coupling.clamped = clamped;
  coupling.min_half_angle_sine = min_half_angle_sine;
}

NonlocalSummary NonlocalLaw::solve_nonlocal(const ContactNetwork& network,
                                            std::vector<double>& nonlocal, double tolerance) const {
  const int count = network.size();
  nonlocal.resize(count, 0.0);
  NonlocalSummary summary;
  if (count == 0) return summary;
  build_compliance(network, work_.coupling);
  const Compliance& coupling = work_.coupling;
  summary.clamped_angles = coupling.clamped;
  const double mean_radius = network.radius.mean();
  const double divergence_limit = options_.divergence_radii * mean_radius;
  // Only ever looser than the law's own; NaN, infinite or negative requests fall back to it.
  const double stop =
      tolerance > options_.tolerance && std::isfinite(tolerance) ? tolerance : options_.tolerance;

  Eigen::VectorXd& force = work_.force;
  force.resize(count);
  // T(gNL) = A P(g + gNL).
  auto apply = [&](const Eigen::VectorXd& g_nonlocal, Eigen::VectorXd& image) {
#pragma omp parallel for schedule(static) if (count >= detail::kParallelMin)
    for (int c = 0; c < count; ++c) {
      force[c] = hertz_force(network.hertz[c], network.gap[c] + g_nonlocal[c]);
    }
#pragma omp parallel for schedule(static) if (count >= detail::kParallelMin)
    for (int c = 0; c < count; ++c) {
      double sum = 0.0;
      for (int e = coupling.offset[c]; e < coupling.offset[c + 1]; ++e) {
        sum += coupling.value[e] * force[coupling.contact[e]];
      }
      image[c] = sum;
    }
  };

  Eigen::VectorXd& current = work_.current;
  current = Eigen::Map<const Eigen::VectorXd>(nonlocal.data(), count);
  Eigen::VectorXd &image = work_.image, &residual = work_.residual;
  Eigen::VectorXd &previous_image = work_.previous_image,
                  &previous_residual = work_.previous_residual;
  image.resize(count);
  residual.resize(count);
  previous_image.resize(count);
  previous_residual.resize(count);
  const int depth = options_.anderson_depth;
  Eigen::MatrixXd &delta_residual = work_.delta_residual, &delta_image = work_.delta_image;
  delta_residual.resize(count, std::max(depth, 1));
  delta_image.resize(count, std::max(depth, 1));
  int history = 0;  // columns in use
  int next = 0;     // ring-buffer slot to write
  // Gram matrix of the delta_residual columns in use: only the row of the newest column
  // changes from one iteration to the next.
  Eigen::MatrixXd& gram = work_.gram;
  gram.resize(std::max(depth, 1), std::max(depth, 1));
  auto column_dot = [&](const double* a, const double* b) {
    return detail::deterministic_sum(count, [&](int k) { return a[k] * b[k]; });
  };
  double best = INFINITY;

  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    apply(current, image);
    summary.iterations = iteration;
    if (!image.allFinite() || image.cwiseAbs().maxCoeff() > divergence_limit) {
      summary.converged = false;
      summary.message = fmt::format(
          "no nonlocal equilibrium: the fixed point diverged (|gNL| above {} R after {} "
          "iterations)",
          options_.divergence_radii, iteration);
      return summary;
    }
    residual = image - current;
    double largest_overlap = 0.0;
    for (int c = 0; c < count; ++c) {
      largest_overlap = std::max(largest_overlap, network.gap[c] + image[c]);
    }
    const double scale = std::max(largest_overlap, 1e-15 * mean_radius);
    const double change = residual.cwiseAbs().maxCoeff() / scale;
    summary.change = change;
    if (change <= stop) {
      Eigen::Map<Eigen::VectorXd>(nonlocal.data(), count) = image;
      return summary;
    }
    const double norm = residual.cwiseAbs().maxCoeff();
    if (norm > 100.0 * best) {  // Anderson went astray: restart its history
      history = 0;
      next = 0;  // the columns in use are always 0 .. history - 1
    }
    best = std::min(best, norm);

    if (depth == 0) {
      current += options_.relaxation * residual;
      continue;
    }
    if (iteration > 1) {
      delta_residual.col(next) = residual - previous_residual;
      delta_image.col(next) = image - previous_image;
      history = std::min(history + 1, depth);
      const double* newest = delta_residual.col(next).data();
      for (int b = 0; b < history; ++b) {
        gram(next, b) = gram(b, next) = column_dot(newest, delta_residual.col(b).data());
      }
      next = (next + 1) % depth;
    }
    previous_residual = residual;
    previous_image = image;
    if (history == 0) {
      current += options_.relaxation * residual;
      continue;
    }
    // Type-II Anderson: gamma = argmin |f - dF gamma|, x <- T(x) - dG gamma, from the
    // normal equations of the small history (history x history). A QR of the tall
    // count x history block copied it and allocated its workspace at every iteration:
    // on the 40,000-sphere benchmark bed the allocations (page faults, memset) were about
    // half of the fixed point's time. The products are chunked sums: bit-identical for
    // any thread count.
    Eigen::VectorXd projection(history);
    for (int a = 0; a < history; ++a) {
      projection[a] = column_dot(delta_residual.col(a).data(), residual.data());
    }
    const Eigen::VectorXd weights =
        gram.topLeftCorner(history, history).colPivHouseholderQr().solve(projection);
#pragma omp parallel for schedule(static) if (count >= detail::kParallelMin)
    for (int c = 0; c < count; ++c) {
      double correction = 0.0;
      for (int a = 0; a < history; ++a) correction += delta_image(c, a) * weights[a];
      current[c] = image[c] - correction;
    }
  }
  summary.converged = false;
  summary.message = fmt::format(
      "no nonlocal equilibrium: the fixed point did not converge in {} iterations (last relative "
      "change {:.3g})",
      options_.max_iterations, summary.change);
  return summary;
}

}  // namespace gcm::solver
