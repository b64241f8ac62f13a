// Influence operators of the elastic solids (docs/model.md §13, docs/theory.md "Solid
// bodies"): δ = C p + d p_DC on a body's surface grid. δ is the patch-mean radial surface
// displacement (positive away from the film: outward for the bore, inward for the piston),
// p the patch pressures, p_DC the chamber pressure on the body's chamber-side surfaces off the
// grid (the piston's end face, a hollow piston's bore). No deal.II here: pg_elastic_fe builds
// the data, this applies it.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "elastic/body.hpp"

namespace pg::elastic {

enum class OperatorForm {
  kCirculant,  // an axisymmetric body: C[(k,l),(i,j)] = c_lj[(k − i) mod n_theta]
  kDense,      // a general body: every column solved
};

struct OperatorData {
  OperatorForm form = OperatorForm::kDense;
  SurfaceGrid grid;
  // Circulant: c[(l n_axial + j) n_theta + k] = δ of patch (k, l) under a unit pressure on
  // patch (0, j). Dense: C[row n + col], n = grid.size(). [m/Pa]
  std::vector<double> coefficients;
  std::vector<double> chamber_response;  // d [m/Pa], grid.size() values
  std::vector<double> patch_area;        // A of each patch [m²] (the solid's own surface)
  // How it was built (from the cache: as when it was built).
  std::size_t cells = 0;
  std::size_t dofs = 0;
  double build_seconds = 0;
  std::string description;  // canonical_description() of the body

  /// C entry of either form [m/Pa].
  double at(int row, int col) const;
  /// The largest entry |C| (the largest displacement per pascal on one patch).
  double largest_coefficient() const;
  /// The whole dense matrix (row-major), from either form: for tests and the dense check.
  std::vector<double> dense() const;
};

/// Applies an operator: allocation-free after construction (FFTW plans and spectra for the
/// circulant form, made once here with FFTW_ESTIMATE).
class InfluenceOperator {
 public:
  explicit InfluenceOperator(OperatorData data);
  ~InfluenceOperator();
  InfluenceOperator(const InfluenceOperator&) = delete;
  InfluenceOperator& operator=(const InfluenceOperator&) = delete;
  InfluenceOperator(InfluenceOperator&&) noexcept;
  InfluenceOperator& operator=(InfluenceOperator&&) noexcept;

  const OperatorData& data() const { return data_; }
  const SurfaceGrid& grid() const { return data_.grid; }

  /// δ = C p + d p_DC over the grid (p, δ: grid().size() values, index k + n_theta l).
  void apply(std::span<const double> p, double chamber_pressure, std::span<double> delta);

 private:
  void apply_circulant(std::span<const double> p, std::span<double> delta);
  OperatorData data_;
  int n_modes_ = 0;                              // n_theta / 2 + 1
  std::vector<std::complex<double>> spectrum_;   // [(l n_modes + m) n_axial + j]
  std::vector<double> real_in_;                  // FFT work, n_theta × n_axial
  std::vector<std::complex<double>> modes_in_;   // n_modes × n_axial
  std::vector<std::complex<double>> modes_out_;  // n_modes × n_axial
  void* forward_ = nullptr;                      // fftw_plan
  void* backward_ = nullptr;
};

}  // namespace pg::elastic
