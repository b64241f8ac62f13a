// Tabulated roughness factors for the film solver's inner loop (docs/model.md §4): one lookup
// gives every factor the film needs at a quadrature point. Piecewise cubic in H on a grid
// of step 1/32 that contains every switch point of the fits (0.5, 0.75, 1, 3, 5, 7, 12), so
// each cubic interpolates one branch only and the fits' published jumps are kept exactly.
// Interpolation error is below 1e−6 relative (unit-tested); beyond H = 40 the exact
// formulas are used.
#pragma once

#include <array>
#include <vector>

#include "tribology/flow_factors.hpp"

namespace pg::tribology {

struct Factors {
  double phi_x;   // pressure-flow factor φx
  double phi_y;   // pressure-flow factor φy
  double phi_c;   // contact factor φc
  double dphi_s;  // dΦs/dH (before the variance ratio)
  double phi_f;   // shear-stress factor Φf
  double phi_fs;  // shear-stress factor Φfs (before the variance ratio)
  double phi_fp;  // shear-stress factor Φfp
};

class FactorTable {
 public:
  explicit FactorTable(const FactorCoefficients& c);

  /// All factors at H (H < 0 behaves as the clamped formulas do).
  Factors at(double H) const;
  /// The same, and their derivatives d/dH into `slope` from the same cubics (0 below H = 0,
  /// where the factors are clamped; central differences of the formulas beyond the table):
  /// the coupled film's Newton step (docs/theory.md, coupled solver).
  Factors at(double H, Factors& slope) const;

  /// The same from the exact formulas (reference for tests, and beyond the table).
  Factors exact(double H) const;

  static constexpr double kMaxH = 40.0;
  static constexpr int kPerUnit = 32;

 private:
  static constexpr int kFunctions = 7;
  static constexpr int kIntervals = static_cast<int>(kMaxH) * kPerUnit;
  const FactorCoefficients* coeffs_;
  const FactorCoefficients* coeffs_y_;
  // Per interval, per function: cubic coefficients in t ∈ [0, 1].
  std::vector<std::array<std::array<double, 4>, kFunctions>> cubic_;
  struct Cell {
    const std::array<std::array<double, 4>, kFunctions>* cubics;
    double t;
  };
  Cell cell(double H) const;
  static Factors values(const Cell& c);  // the factors from the cell's cubics
};

}  // namespace pg::tribology
