// Between the film mesh and a body's surface grid (docs/theory.md "Solid bodies", transfer):
// film pressure → patch pressures as the patch means of the film's nodal field interpolated
// bilinearly (exact integrals of the hat functions, so the load on every patch is the film's
// load on it); patch displacements → film nodes by bilinear interpolation between patch
// centres, periodic in θ, constant beyond the first and last ring of centres. The film's
// columns and rows move from one call to the next; the weights are rebuilt every call into
// buffers sized once here (allocation-free).
#pragma once

#include <span>
#include <vector>

#include "elastic/body.hpp"

namespace pg::elastic {

class SurfaceTransfer {
 public:
  /// For films of up to max_theta columns and max_rows rows.
  SurfaceTransfer(const SurfaceGrid& grid, int max_theta, int max_rows);

  /// theta: the film's column angles, strictly increasing in [0, 2π); s: its rows' axial
  /// coordinates in the body's frame, strictly increasing; p: nodal pressures, row-major in s
  /// (s.size() × theta.size()). Where a patch reaches beyond the rows, the pressure is
  /// p_before (s < s.front()) or p_after (s > s.back()). patch_p: grid.size() values.
  void to_patches(std::span<const double> theta, std::span<const double> s,
                  std::span<const double> p, double p_before, double p_after,
                  std::span<double> patch_p);

  /// delta: grid.size() patch values; film: s.size() × theta.size(), row-major in s.
  void to_film(std::span<const double> delta, std::span<const double> theta,
               std::span<const double> s, std::span<double> film);

  const SurfaceGrid& grid() const { return grid_; }

 private:
  void check(std::span<const double> theta, std::span<const double> s) const;
  SurfaceGrid grid_;
  int max_theta_;
  int max_rows_;
  std::vector<double> w_theta_;  // [k max_theta + i]: mean of column i's hat over patch k
  std::vector<int> first_theta_,
      count_theta_;                     // columns touching patch k: first (unwrapped), count
  std::vector<double> w_s_;             // [l max_rows + j]: mean of row j's hat over ring l
  std::vector<double> before_, after_;  // fraction of ring l before the first / after the last row
  std::vector<int> first_s_, count_s_;
  std::vector<double> rows_;  // [j n_theta + k]: the film rows reduced to patch columns
  // The same weights as flat (index, weight) lists per patch column / ring.
  std::vector<std::size_t> theta_begin_;
  std::vector<int> theta_index_;
  std::vector<double> theta_weight_;
  std::vector<std::size_t> s_begin_;
  std::vector<int> s_index_;
  std::vector<double> s_weight_;
  std::vector<int> col0_, col1_;  // to_film: the patch columns around each film column
  std::vector<double> colf_;
};

}  // namespace pg::elastic
