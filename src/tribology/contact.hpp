// Greenwood–Tripp asperity contact (docs/model.md §5).
#pragma once

#include <vector>

namespace pg::tribology {

/// F_5/2 of the paper's fit: 4.4086e−5 (4 − H)^6.804 for H < 4, else 0 (docs/model.md §5).
double f52_fit(double H);

/// Exact Greenwood–Tripp integral F_n(H) = (2π)^(−1/2) ∫_H^∞ (s−H)^n e^(−s²/2) ds, evaluated
/// by Gauss–Legendre quadrature after the substitution s = H + u², which removes the
/// singular derivative at s = H. Accurate to ~1e−12 relative; used to build the table below
/// and by the tests. Not meant for the inner loop.
double greenwood_tripp_integral(double n, double H);

/// Exact F_5/2 by interpolation in a precomputed table of log F_5/2 (cubic Hermite, step
/// 0.01 on −1 ≤ H ≤ 8; relative error < 1e−6 there). Zero for H > 8, where F_5/2 < 1e−16.
/// For H < −1 it falls back to the quadrature.
double f52_exact(double H);

/// Which F_5/2 the contact law uses.
enum class F52Form { kFit, kExact };

double f52(double H, F52Form form);

/// Composite elastic modulus E' = 2 / ((1−ν1²)/E1 + (1−ν2²)/E2) (docs/model.md §5).
double composite_modulus(double E1, double nu1, double E2, double nu2);

/// Asperity contact pressure p_c = K E' F_5/2(h/σ) (docs/model.md §5), in Pa; ≥ 0.
/// `contact_modulus` is the product K·E'. Uses the true film thickness h (may be ≤ 0).
/// Zero when σ = 0 (smooth surfaces carry no asperity load).
double asperity_pressure(double h, double sigma, double contact_modulus, F52Form form);

}  // namespace pg::tribology
