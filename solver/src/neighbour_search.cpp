#include "gcm/solver/neighbour_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "reduction.hpp"

namespace gcm::solver {
namespace {

// A dense grid of cells over the bounding box; particles sorted by cell.
struct CellGrid {
  Eigen::Vector3d origin;
  double edge = 0.0;
  std::array<int, 3> shape{1, 1, 1};
  std::vector<int> cell_start;  // cell c holds order[cell_start[c] .. cell_start[c+1])
  std::vector<int> order;       // particle indices sorted by cell

  std::array<int, 3> cell_of(const Eigen::Vector3d& x) const {
    std::array<int, 3> cell{};
    for (int axis = 0; axis < 3; ++axis) {
      const int k = static_cast<int>((x[axis] - origin[axis]) / edge);
      cell[axis] = std::clamp(k, 0, shape[axis] - 1);
    }
    return cell;
  }
  int index(const std::array<int, 3>& c) const {
    return (c[2] * shape[1] + c[1]) * shape[0] + c[0];
  }
};

CellGrid build_grid(const Eigen::Matrix3Xd& positions, double edge) {
  CellGrid grid;
  const int count = static_cast<int>(positions.cols());
  grid.edge = edge;
  grid.origin = positions.rowwise().minCoeff();
  const Eigen::Vector3d extent = positions.rowwise().maxCoeff() - grid.origin;
  // Cap the cell count so a few escaped particles cannot make the grid huge.
  const double max_cells_per_axis = std::max(1.0, 4.0 * std::cbrt(static_cast<double>(count)) + 8);
  for (int axis = 0; axis < 3; ++axis) {
    const double cells = std::floor(extent[axis] / edge) + 1.0;
    if (cells > max_cells_per_axis)
      grid.edge = std::max(grid.edge, extent[axis] / max_cells_per_axis);
  }
  for (int axis = 0; axis < 3; ++axis) {
    grid.shape[axis] = static_cast<int>(std::floor(extent[axis] / grid.edge)) + 1;
  }
  const int cell_count = grid.shape[0] * grid.shape[1] * grid.shape[2];
  std::vector<int> cell_of_particle(count);
  grid.cell_start.assign(cell_count + 1, 0);
  for (int p = 0; p < count; ++p) {
    cell_of_particle[p] = grid.index(grid.cell_of(positions.col(p)));
    ++grid.cell_start[cell_of_particle[p] + 1];
  }
  for (int c = 0; c < cell_count; ++c) grid.cell_start[c + 1] += grid.cell_start[c];
  grid.order.resize(count);
  std::vector<int> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
  for (int p = 0; p < count; ++p) grid.order[fill[cell_of_particle[p]]++] = p;
  return grid;
}

// Calls visit(j) for every j > i within the cut-off of i.
template <typename Visit>
void for_each_partner(const CellGrid& grid, const Eigen::Matrix3Xd& positions,
                      const Eigen::VectorXd& radii, double extra, int i, Visit&& visit) {
  const Eigen::Vector3d xi = positions.col(i);
  const auto home = grid.cell_of(xi);
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::array<int, 3> cell{home[0] + dx, home[1] + dy, home[2] + dz};
        bool inside = true;
        for (int axis = 0; axis < 3; ++axis)
          inside &= cell[axis] >= 0 && cell[axis] < grid.shape[axis];
        if (!inside) continue;
        const int c = grid.index(cell);
        for (int k = grid.cell_start[c]; k < grid.cell_start[c + 1]; ++k) {
          const int j = grid.order[k];
          if (j <= i) continue;
          const double reach = radii[i] + radii[j] + extra;
          if ((positions.col(j) - xi).squaredNorm() < reach * reach) visit(j);
        }
      }
    }
  }
}

}  // namespace

PairList find_pairs(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii, double extra) {
  PairList list;
  const int count = static_cast<int>(positions.cols());
  list.offsets.assign(count + 1, 0);
  if (count == 0) return list;
  const double max_radius = radii.maxCoeff();
  const CellGrid grid = build_grid(positions, 2.0 * max_radius + extra);

  // Two passes (count, then fill) keep the output order independent of threads.
  std::vector<int> counts(count, 0);
#pragma omp parallel for schedule(dynamic, 256) if (count >= detail::grain().parallel_min)
  for (int i = 0; i < count; ++i) {
    int n = 0;
    for_each_partner(grid, positions, radii, extra, i, [&](int) { ++n; });
    counts[i] = n;
  }
  for (int i = 0; i < count; ++i) list.offsets[i + 1] = list.offsets[i] + counts[i];
  list.partners.resize(list.offsets[count]);
#pragma omp parallel for schedule(dynamic, 256) if (count >= detail::grain().parallel_min)
  for (int i = 0; i < count; ++i) {
    int* out = list.partners.data() + list.offsets[i];
    int n = 0;
    for_each_partner(grid, positions, radii, extra, i, [&](int j) { out[n++] = j; });
    std::sort(out, out + n);
  }
  return list;
}

}  // namespace gcm::solver
