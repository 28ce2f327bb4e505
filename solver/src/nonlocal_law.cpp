#include "gcm/solver/nonlocal_law.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <span>

#include "gcm/core/law_reader.hpp"
#include "gcm/solver/hertz.hpp"
#include "reduction.hpp"

namespace gcm::solver {

std::unique_ptr<ContactLaw> NonlocalLaw::make(const LawConfig& section) {
  const LawReader reader(section, {"tolerance", "max_iterations", "anderson_depth", "relaxation",
                                   "near_gap", "min_half_angle_sine", "divergence_radii"});
  NonlocalOptions options;
  reader.read("tolerance", options.tolerance);
  reader.read("max_iterations", options.max_iterations);
  reader.read("anderson_depth", options.anderson_depth);
  reader.read("relaxation", options.relaxation);
  reader.read("near_gap", options.near_gap);
  reader.read("min_half_angle_sine", options.min_half_angle_sine);
  reader.read("divergence_radii", options.divergence_radii);
  reader.check(options.validate());
  return std::make_unique<NonlocalLaw>(options);
}

std::vector<LawSetting> NonlocalLaw::settings() const {
  return {{"tolerance", options_.tolerance},
          {"max_iterations", std::int64_t{options_.max_iterations}},
          {"anderson_depth", std::int64_t{options_.anderson_depth}},
          {"relaxation", options_.relaxation},
          {"near_gap", options_.near_gap},
          {"min_half_angle_sine", options_.min_half_angle_sine},
          {"divergence_radii", options_.divergence_radii}};
}

// The couplings of each particle p, C_p(c_a, c_b) for a < b in p's incidence order, row
// by row: the pair's value once, written in order. The half-angle is computed from the
// contacts' unit directions, s = sin(theta/2) = |d_a - d_b| / 2, with no trigonometry.
void NonlocalLaw::build_pairs(const ContactNetwork& network, PairCompliance& pairs) const {
  const double min_half_angle_sine = options_.min_half_angle_sine;
  const int particles = network.particle_count();
  pairs.offset.resize(particles + 1);
  int total = 0, max_degree = 0;
  pairs.offset[0] = 0;
  for (int p = 0; p < particles; ++p) {
    const int degree = network.incidence_offset[p + 1] - network.incidence_offset[p];
    total += degree * (degree - 1) / 2;
    pairs.offset[p + 1] = total;
    max_degree = std::max(max_degree, degree);
  }
  pairs.max_degree = max_degree;
  pairs.value.resize(pairs.offset[particles]);
  int clamped = 0;
#pragma omp parallel if (particles >= detail::grain().parallel_min)
  {
    // p's contact directions, one array per coordinate: the inner loop is then
    // contiguous, and the compiler vectorises its square roots and divisions.
    std::vector<double> x(pairs.max_degree), y(pairs.max_degree), z(pairs.max_degree);
#pragma omp for schedule(static) reduction(+ : clamped)
    for (int p = 0; p < particles; ++p) {
      const int begin = network.incidence_offset[p];
      const int degree = network.incidence_offset[p + 1] - begin;
      for (int a = 0; a < degree; ++a) {
        // direction(c, p) = -normal[c] where p is c's first end.
        const Eigen::Vector3d& normal = network.normal[network.incidence[begin + a]];
        const double sign = -network.incidence_sign[begin + a];
        x[a] = sign * normal.x();
        y[a] = sign * normal.y();
        z[a] = sign * normal.z();
      }
      const Material material = network.material[p];  // a copy: no aliasing with `value`
      const double radius = network.radius[p];
      double* value = pairs.value.data() + pairs.offset[p];
      const double *xs = x.data(), *ys = y.data(), *zs = z.data();
      for (int a = 0; a < degree; ++a) {
        int below = 0;
        const double xa = xs[a], ya = ys[a], za = zs[a];
#pragma omp simd reduction(+ : below)
        for (int b = a + 1; b < degree; ++b) {
          const double dx = xa - xs[b], dy = ya - ys[b], dz = za - zs[b];
          const double s = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz);
          below += s < min_half_angle_sine;
          value[b - a - 1] =
              nonlocal_compliance(material, radius, std::max(s, min_half_angle_sine));
        }
        value += degree - a - 1;
        clamped += 2 * below;  // two entries of A per pair
      }
    }
  }
  pairs.clamped = clamped;
}

// A's row for contact c lists its couplings seen from its first particle, then from its
// second, each in the order of that particle's incidence list: the pairs of each
// particle, each value written into both of its rows.
void NonlocalLaw::build_compliance(const ContactNetwork& network, Compliance& coupling) const {
  PairCompliance& pairs = work_.pairs;
  build_pairs(network, pairs);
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
#pragma omp parallel for schedule(static) if (count >= detail::grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    const std::span<const int> incident = network.contacts_of(p);
    const int size = static_cast<int>(incident.size());
    const double* value = pairs.value.data() + pairs.offset[p];
    for (int a = 0; a < size; ++a) {
      const int c = incident[a];
      const int row_c = segment(c, p);
      for (int b = a + 1; b < size; ++b, ++value) {
        const int k = incident[b];
        // Row c skips c itself (at a < b); row k skips k (at b > a).
        const int in_c = row_c + b - 1;
        const int in_k = segment(k, p) + a;
        coupling.contact[in_c] = k;
        coupling.value[in_c] = *value;
        coupling.contact[in_k] = c;
        coupling.value[in_k] = *value;
      }
    }
  }
  coupling.clamped = pairs.clamped;
  coupling.min_half_angle_sine = options_.min_half_angle_sine;
}

NonlocalSummary NonlocalLaw::solve_nonlocal(const ContactNetwork& network,
                                            std::vector<double>& nonlocal, double tolerance) const {
  const int count = network.size();
  const int particles = network.particle_count();
  nonlocal.resize(count, 0.0);
  NonlocalSummary summary;
  if (count == 0) return summary;
  PairCompliance& pairs = work_.pairs;
  build_pairs(network, pairs);
  summary.clamped_angles = pairs.clamped;
  const double mean_radius = network.radius.mean();
  const double divergence_limit = options_.divergence_radii * mean_radius;
  // Only ever looser than the law's own; NaN, infinite or negative requests fall back to it.
  const double stop =
      tolerance > options_.tolerance && std::isfinite(tolerance) ? tolerance : options_.tolerance;

  Eigen::VectorXd &force = work_.force, &at_first = work_.at_first, &at_second = work_.at_second;
  force.resize(count);
  at_first.resize(count);    // every contact is in its first particle's list: all written
  at_second.setZero(count);  // wall contacts have no second sum
  const bool parallel = count >= detail::grain().parallel_min;
  // T(gNL) = A P(g + gNL), particle by particle: the pair (a, b) at p adds C_p(a, b) P_b to
  // a's sum at p and C_p(a, b) P_a to b's; a contact's image is its first end's sum plus
  // its second's. Each (contact, end) sum has one writer, so the result is the same bits
  // for any thread count. Each value is read once, in order (A stored by rows read every
  // value twice, with its index, and cost as much to build as a product).
  auto apply = [&](const Eigen::VectorXd& g_nonlocal, Eigen::VectorXd& image) {
    // The law's force in blocks of contacts: one virtual call per block, not per contact.
    constexpr int kBlock = 1024;
    const int blocks = (count + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static) if (parallel)
    for (int block = 0; block < blocks; ++block) {
      network.normal_force().forces(network.coefficient.data(), network.gap.data(),
                                    g_nonlocal.data(), block * kBlock,
                                    std::min(count, (block + 1) * kBlock), force.data());
    }
#pragma omp parallel if (parallel)
    {
      std::vector<double> local_force(pairs.max_degree), local_sum(pairs.max_degree);
#pragma omp for schedule(static)
      for (int p = 0; p < particles; ++p) {
        const int begin = network.incidence_offset[p];
        const int degree = network.incidence_offset[p + 1] - begin;
        for (int a = 0; a < degree; ++a) {
          local_force[a] = force[network.incidence[begin + a]];
          local_sum[a] = 0.0;
        }
        const double* value = pairs.value.data() + pairs.offset[p];
        for (int a = 0; a < degree; ++a) {
          const double force_a = local_force[a];
          double sum = local_sum[a];
          for (int b = a + 1; b < degree; ++b, ++value) {
            sum += *value * local_force[b];
            local_sum[b] += *value * force_a;
          }
          local_sum[a] = sum;
        }
        for (int a = 0; a < degree; ++a) {
          const int c = network.incidence[begin + a];
          (network.incidence_sign[begin + a] > 0.0 ? at_first : at_second)[c] = local_sum[a];
        }
      }
    }
#pragma omp parallel for schedule(static) if (parallel)
    for (int c = 0; c < count; ++c) image[c] = at_first[c] + at_second[c];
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
#pragma omp parallel for schedule(static) if (count >= detail::grain().parallel_min)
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
