#pragma once
// The deposition's cell grid: cells over the die cross-section x height, grown upwards
// as the bed rises; each cell is a singly linked list through next_, so traversal order
// is deterministic. (The neighbour search of the compaction, neighbour_search.cpp, sorts
// a fixed set of particles into a grid of its own.)
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "deposition_vector.hpp"

namespace gcm::solver::detail {

class CellGrid {
 public:
  CellGrid(double die_radius, double edge, int capacity)
      : origin_(-die_radius), edge_(edge), next_(static_cast<std::size_t>(capacity), -1) {
    side_ = std::max(1, static_cast<int>(std::ceil(2.0 * die_radius / edge)));
  }

  void insert(int id, V3 x) {
    const int iz = layer(x.z);
    if (iz >= layers_) {
      layers_ = iz + 1;
      head_.resize(static_cast<std::size_t>(layers_) * side_ * side_, -1);
    }
    const std::size_t c = index(column(x.x), column(x.y), iz);
    next_[id] = head_[c];
    head_[c] = id;
  }

  // Calls visit(id) for every sphere whose centre may lie in the box [lo, hi].
  template <typename Visit>
  void visit(V3 lo, V3 hi, Visit&& visit_id) const {
    if (layers_ == 0 || hi.z < 0.0) return;
    const int x0 = column(lo.x);
    const int x1 = column(hi.x);
    const int y0 = column(lo.y);
    const int y1 = column(hi.y);
    const int z0 = std::min(layer(lo.z), layers_ - 1);
    const int z1 = std::min(layer(hi.z), layers_ - 1);
    for (int iz = z0; iz <= z1; ++iz) {
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          for (int id = head_[index(ix, iy, iz)]; id >= 0; id = next_[id]) visit_id(id);
        }
      }
    }
  }

  // Visits layer by layer from the top; visit_layer(iz) returns false to stop.
  template <typename VisitLayer, typename Visit>
  void visit_column_downwards(V3 lo, V3 hi, VisitLayer&& keep_going, Visit&& visit_id) const {
    if (layers_ == 0 || hi.z < 0.0) return;
    const int x0 = column(lo.x);
    const int x1 = column(hi.x);
    const int y0 = column(lo.y);
    const int y1 = column(hi.y);
    for (int iz = std::min(layer(hi.z), layers_ - 1); iz >= 0; --iz) {
      if (!keep_going(iz)) return;
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          for (int id = head_[index(ix, iy, iz)]; id >= 0; id = next_[id]) visit_id(id);
        }
      }
    }
  }

  double edge() const { return edge_; }

 private:
  int column(double v) const {
    const double k = std::floor((v - origin_) / edge_);
    return std::clamp(static_cast<int>(std::clamp(k, -1.0, 1e9)), 0, side_ - 1);
  }
  int layer(double z) const {
    const double k = std::floor(z / edge_);
    return static_cast<int>(std::clamp(k, 0.0, 1e9));
  }
  std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * side_ + iy) * side_ + ix;
  }

  double origin_;
  double edge_;
  int side_ = 1;
  int layers_ = 0;
  std::vector<int> head_;
  std::vector<int> next_;
};

}  // namespace gcm::solver::detail
