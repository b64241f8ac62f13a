// Patir–Cheng flow and shear-stress factors and the Wu–Zheng contact factor (docs/model.md §4).
// All functions take the film-thickness ratio H = h/σ (σ the composite roughness) and are
// clamped at each fit's lower validity bound; the clamps are listed in docs/theory.md.
#pragma once

#include <array>

namespace pg::tribology {

/// Peklenik numbers γ_s for which Patir–Cheng give coefficients (docs/model.md §4 table).
inline constexpr std::array<double, 7> kPeklenikNumbers = {1.0 / 9.0, 1.0 / 6.0, 1.0 / 3.0, 1.0,
                                                           3.0,       6.0,       9.0};

/// Coefficients of the Patir–Cheng fits for one Peklenik number (one row of docs/model.md §4).
struct FactorCoefficients {
  double gamma_s;
  double C, r, h_min_flow;    // pressure-flow factor φx and its validity bound
  double A1, a1, a2, a3, A2;  // shear-flow factor Φs
  double A3, a4, a5, a6;      // shear-stress factor Φfs
  double D, s;                // shear-stress factor Φfp
};

/// Index of γ_s in kPeklenikNumbers (relative tolerance 1e-3), or -1.
int peklenik_index(double gamma_s);

/// The coefficient row for γ_s; throws std::invalid_argument if γ_s is not in the table.
const FactorCoefficients& coefficients(double gamma_s);

/// Lower bound of H applied by every Patir–Cheng shear fit (Φs, Φfs, Φfp, Φf): 0.5.
inline constexpr double kShearFitMinH = 0.5;

/// Pressure-flow factor φx(H, γ_s) (docs/model.md §4). H clamped at the row's bound.
double pressure_flow_x(double H, const FactorCoefficients& c);

/// Pressure-flow factor φy(H, γ_s) = φx(H, 1/γ_s) (docs/model.md §4).
double pressure_flow_y(double H, const FactorCoefficients& c);

/// Shear-flow factor Φs(H) of one rough surface (docs/model.md §4), before the variance ratio.
double shear_flow(double H, const FactorCoefficients& c);

/// dΦs/dH (docs/model.md §4), zero below the clamp (where Φs is held constant). Used for the
/// shear-flow term σ∇φs = (V_r1 − V_r2) Φs'(H) ∇h of the Reynolds source.
double shear_flow_derivative(double H, const FactorCoefficients& c);

/// Shear-stress factor Φf(H) (docs/model.md §4, isotropic, independent of γ_s).
double shear_stress_f(double H);

/// Shear-stress factor Φfs(H) (docs/model.md §4), before the variance ratio.
double shear_stress_fs(double H, const FactorCoefficients& c);

/// Shear-stress factor Φfp(H) (docs/model.md §4).
double shear_stress_fp(double H, const FactorCoefficients& c);

/// Wu–Zheng contact factor φc(H) (docs/model.md §4): 1 for H ≥ 3, clamped at H = 0 below.
double contact_factor(double H);

/// Mean gap for Gaussian heights divided by σ: h_T/σ = H Φ_N(H) + ϕ_N(H) (docs/model.md §6).
/// Exact for every H (no clamp); tends to H for H ≳ 3 and to ϕ_N(H) → 0 for H → −∞.
double mean_gap_ratio(double H);

/// Variance-ratio difference V_r1 − V_r2 = (σ1² − σ2²)/σ² that multiplies Φs and Φfs
/// (docs/model.md §3). Surface 1 is the piston, surface 2 the bore. Zero when both are smooth.
double variance_ratio_difference(double sigma_piston, double sigma_bore);

/// Composite roughness σ = √(σ1² + σ2²) (docs/model.md §3).
double composite_roughness(double sigma_piston, double sigma_bore);

}  // namespace pg::tribology
