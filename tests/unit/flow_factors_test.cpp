// docs/model.md §4: reference values, continuity at the switch points, clamps and limits.
#include "tribology/flow_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace t = pg::tribology;

namespace {

// docs/model.md §4 tabulates to 5 decimals, so a correct implementation is within 5e-6 of each
// entry; 1e-5 leaves room for that rounding only.
constexpr double kReferenceTol = 1e-5;

struct Reference {
  double H, phi_x, phi_s, phi_f, phi_fs, phi_fp, phi_c;
};
constexpr Reference kReference[] = {
    {1, 0.48591, 0.79559, 1.63659, 1.14677, 0.27641, 0.84105},
    {2, 0.70635, 0.72659, 1.74598, 0.73207, 0.62601, 0.97785},
    {3, 0.83226, 0.55320, 1.16667, 0.29961, 0.80670, 1.00000},
    {5, 0.94527, 0.32257, 1.04458, 0.04855, 0.94836, 1.00000},
};

}  // namespace

TEST(FlowFactors, MatchModelTableForIsotropicRoughness) {
  const auto& c = t::coefficients(1.0);
  for (const auto& r : kReference) {
    SCOPED_TRACE(r.H);
    EXPECT_NEAR(t::pressure_flow_x(r.H, c), r.phi_x, kReferenceTol);
    EXPECT_NEAR(t::pressure_flow_y(r.H, c), r.phi_x, kReferenceTol);  // γ_s = 1: φy = φx
    EXPECT_NEAR(t::shear_flow(r.H, c), r.phi_s, kReferenceTol);
    EXPECT_NEAR(t::shear_stress_f(r.H), r.phi_f, kReferenceTol);
    EXPECT_NEAR(t::shear_stress_fs(r.H, c), r.phi_fs, kReferenceTol);
    EXPECT_NEAR(t::shear_stress_fp(r.H, c), r.phi_fp, kReferenceTol);
    EXPECT_NEAR(t::contact_factor(r.H), r.phi_c, kReferenceTol);
  }
}

TEST(FlowFactors, PhiYIsPhiXOfTheReciprocalPeklenikNumber) {
  for (double g : t::kPeklenikNumbers) {
    const auto& c = t::coefficients(g);
    const auto& inv = t::coefficients(1.0 / g);
    for (double H : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      EXPECT_DOUBLE_EQ(t::pressure_flow_y(H, c), t::pressure_flow_x(H, inv)) << g << " " << H;
    }
  }
}

TEST(FlowFactors, LongitudinalRoughnessBlocksCircumferentialFlowLess) {
  // γ_s > 1 (ridges along x) gives φx > 1; γ_s < 1 gives φx < 1 (Patir & Cheng 1978 Fig. 5).
  EXPECT_GT(t::pressure_flow_x(1.0, t::coefficients(9.0)), 1.0);
  EXPECT_LT(t::pressure_flow_x(1.0, t::coefficients(1.0 / 9.0)), 1.0);
}

TEST(FlowFactors, UnknownPeklenikNumberIsRejected) {
  EXPECT_THROW(t::coefficients(2.0), std::invalid_argument);
  EXPECT_EQ(t::peklenik_index(0.1111), 0);  // 1/9 to four digits is accepted
}

TEST(FlowFactors, ClampedBelowTheFitValidityBound) {
  for (double g : t::kPeklenikNumbers) {
    const auto& c = t::coefficients(g);
    EXPECT_DOUBLE_EQ(t::pressure_flow_x(0.01, c), t::pressure_flow_x(c.h_min_flow, c));
    EXPECT_DOUBLE_EQ(t::shear_flow(0.1, c), t::shear_flow(t::kShearFitMinH, c));
    EXPECT_DOUBLE_EQ(t::shear_stress_fs(0.0, c), t::shear_stress_fs(t::kShearFitMinH, c));
    EXPECT_DOUBLE_EQ(t::shear_stress_fp(-1.0, c), t::shear_stress_fp(t::kShearFitMinH, c));
    EXPECT_GT(t::pressure_flow_x(0.0, c), 0.0);  // flow factors stay positive when clamped
  }
  EXPECT_DOUBLE_EQ(t::shear_stress_f(0.0), t::shear_stress_f(t::kShearFitMinH));
  EXPECT_DOUBLE_EQ(t::contact_factor(-2.0), t::contact_factor(0.0));
}

// Jumps of the published fits at their switch points. Each bound is the jump the fits
// themselves have (computed from docs/model.md §4 coefficients) rounded up; pistongap keeps the
// published fits and documents the jumps (docs/theory.md).
TEST(FlowFactors, JumpsAtSwitchPointsAreBounded) {
  constexpr double eps = 1e-9;
  // Φf: both branches give 7/6 at H = 3 exactly (analytically continuous).
  constexpr double kPhiFJump = 1e-9;
  EXPECT_NEAR(t::shear_stress_f(3.0 - eps), t::shear_stress_f(3.0 + eps), kPhiFJump);
  // Φf: closed form against the series at H = 12 (numerically continuous).
  constexpr double kPhiFSeriesJump = 1e-10;
  EXPECT_NEAR(t::shear_stress_f(12.0 - eps), t::shear_stress_f(12.0 + eps), kPhiFSeriesJump);
  // φc: the Wu–Zheng cubic gives exp(0.0015) at H = 3 against 1 above: jump 1.5e-3.
  constexpr double kPhiCJump = 2e-3;
  EXPECT_NEAR(t::contact_factor(3.0 - eps), t::contact_factor(3.0 + eps), kPhiCJump);
  for (double g : t::kPeklenikNumbers) {
    const auto& c = t::coefficients(g);
    SCOPED_TRACE(g);
    // Φs at H = 5: the two Patir–Cheng fits differ by up to 1.2e-2 (γ_s = 9 the largest).
    constexpr double kPhiSJump = 1.5e-2;
    EXPECT_NEAR(t::shear_flow(5.0, c), t::shear_flow(5.0 + eps, c), kPhiSJump);
    // Φfs drops to 0 at H = 7 from ≈ 0.013 (γ_s = 1) or less: the fit's own cut-off.
    constexpr double kPhiFsJump = 0.03;
    EXPECT_NEAR(t::shear_stress_fs(7.0 - eps, c), t::shear_stress_fs(7.0, c), kPhiFsJump);
  }
}

TEST(FlowFactors, ThickFilmLimitIsSmoothReynolds) {
  // H → ∞: φx, φy, Φf, Φfp, φc → 1 and Φs, Φfs → 0; at H = 50 the fits are within 1e-4 of
  // the limit (φx: C e^(−25 r); Φs: e^(−12.5); Φf: 1/(9 z²) = 3.6e-3 at z = 16.7 → 1e-2 tol).
  constexpr double kLimitTol = 1e-4;
  constexpr double kPhiFLimitTol = 4e-3;  // Φf − 1 ≈ 1/(9 z²) decays only algebraically
  for (double g : t::kPeklenikNumbers) {
    const auto& c = t::coefficients(g);
    const double H = 50.0;
    if (g <= 1.0) {
      EXPECT_NEAR(t::pressure_flow_x(H, c), 1.0, kLimitTol);
    }
    EXPECT_NEAR(t::shear_flow(H, c), 0.0, kLimitTol);
    EXPECT_EQ(t::shear_stress_fs(H, c), 0.0);
    EXPECT_NEAR(t::shear_stress_fp(H, c), 1.0, kLimitTol);
  }
  EXPECT_NEAR(t::shear_stress_f(50.0), 1.0, kPhiFLimitTol);
  EXPECT_NEAR(t::shear_stress_f(1e6), 1.0, 1e-12);  // the series stays exact at huge H
  EXPECT_EQ(t::contact_factor(50.0), 1.0);
}

TEST(FlowFactors, MeanGapRatio) {
  // h_T/σ = H Φ_N(H) + ϕ_N(H): at H = 0 it is ϕ_N(0) = 1/√(2π); for large H it is H.
  constexpr double kTol = 1e-14;
  EXPECT_NEAR(t::mean_gap_ratio(0.0), 1.0 / std::sqrt(2.0 * M_PI), kTol);
  EXPECT_NEAR(t::mean_gap_ratio(10.0), 10.0, 1e-12);
  EXPECT_GT(t::mean_gap_ratio(-3.0), 0.0);
  EXPECT_LT(t::mean_gap_ratio(-3.0), 1e-3);
}

TEST(FlowFactors, VarianceRatioOfThePapersSurfaces) {
  // docs/model.md §3: σ_piston = 0.165 µm, σ_cyl = 0.815 µm give V_r1 − V_r2 = −0.921.
  EXPECT_NEAR(t::variance_ratio_difference(0.165e-6, 0.815e-6), -0.921, 5e-4);
  EXPECT_NEAR(t::composite_roughness(0.165e-6, 0.815e-6), 0.83153e-6, 1e-11);
  EXPECT_EQ(t::variance_ratio_difference(0.0, 0.0), 0.0);
}

TEST(FlowFactors, ShearFlowDerivativeMatchesFiniteDifferences) {
  // Central differences with step 1e-6 have truncation error ~1e-12 · Φs''' and round-off
  // ~1e-10: 1e-7 absolute is a safe bound.
  constexpr double kFdTol = 1e-7;
  constexpr double d = 1e-6;
  for (double g : t::kPeklenikNumbers) {
    const auto& c = t::coefficients(g);
    for (double H : {0.6, 1.0, 2.5, 4.9, 5.1, 8.0, 20.0}) {
      const double fd = (t::shear_flow(H + d, c) - t::shear_flow(H - d, c)) / (2 * d);
      EXPECT_NEAR(t::shear_flow_derivative(H, c), fd, kFdTol) << g << " " << H;
    }
    EXPECT_EQ(t::shear_flow_derivative(0.3, c), 0.0);  // clamped region: Φs constant
  }
}

#include "tribology/factor_table.hpp"

TEST(FactorTable, MatchesTheFormulasAndKeepsTheirJumps) {
  // The film solver's table must reproduce the formulas to 1e-6 relative (the steepest
  // case, φy = 1 + 0.87 H^-1.5 near H = 0.5 for γ_s = 1/9, is at 2e-7), far below the
  // verification tolerances (≥ 1e-3).
  constexpr double kTableRelTol = 1e-6;
  for (double g : t::kPeklenikNumbers) {
    const t::FactorTable table(t::coefficients(g));
    for (double H = -0.5; H < 45.0; H += 0.00731) {
      const t::Factors a = table.at(H);
      const t::Factors e = table.exact(H);
      ASSERT_NEAR(a.phi_x, e.phi_x, kTableRelTol * std::max(1.0, std::abs(e.phi_x)))
          << g << " " << H;
      ASSERT_NEAR(a.phi_y, e.phi_y, kTableRelTol * std::max(1.0, std::abs(e.phi_y)))
          << g << " " << H;
      ASSERT_NEAR(a.phi_c, e.phi_c, kTableRelTol * std::max(1.0, std::abs(e.phi_c)))
          << g << " " << H;
      ASSERT_NEAR(a.dphi_s, e.dphi_s, kTableRelTol * std::max(1.0, std::abs(e.dphi_s)))
          << g << " " << H;
      ASSERT_NEAR(a.phi_f, e.phi_f, kTableRelTol * std::max(1.0, std::abs(e.phi_f)))
          << g << " " << H;
      ASSERT_NEAR(a.phi_fs, e.phi_fs, kTableRelTol * std::max(1.0, std::abs(e.phi_fs)))
          << g << " " << H;
      ASSERT_NEAR(a.phi_fp, e.phi_fp, kTableRelTol * std::max(1.0, std::abs(e.phi_fp)))
          << g << " " << H;
    }
    // The jump of Φfs at H = 7 and of φc at H = 3 stay where the formulas put them.
    EXPECT_EQ(table.at(7.0 + 1e-12).phi_fs, 0.0);
    EXPECT_NEAR(table.at(7.0 - 1e-9).phi_fs, t::shear_stress_fs(7.0 - 1e-9, t::coefficients(g)),
                kTableRelTol);
    EXPECT_EQ(table.at(3.0 + 1e-9).phi_c, 1.0);
  }
}

// The slopes d/dH that the coupled film's Newton step uses (FactorTable::at(H, slope)): the
// values bit for bit at(H)'s, the slopes those of the formulas by central differences
// (step 1e−4, error ~1e−8 of the curvature), away from the switch points where the formulas
// jump (H = 3, 5, 7 and the fits' clamp at 0.5, ±0.01). 1e−4 relative: the cubic's
// derivative error is that of an interpolant of spacing 1/32, ~(1/32)³ f⁗/24 against f′,
// measured 4.1e−5 at worst (H = 0.56, the steep φ near the fits' clamp; 1.2e−6 for γ = 1); 0
// below H = 0, where the factors are clamped.
TEST(FactorTable, SlopesAreTheFormulasDerivatives) {
  constexpr double kSlopeRelTol = 1e-4;
  constexpr double kDh = 1e-4;
  const auto near_switch = [](double H) {
    for (const double s : {0.5, 3.0, 5.0, 7.0}) {
      if (std::abs(H - s) < 0.01) return true;
    }
    return false;
  };
  for (double g : t::kPeklenikNumbers) {
    const t::FactorTable table(t::coefficients(g));
    for (double H = 0.2; H < 39.9; H += 0.0173) {
      if (near_switch(H)) continue;
      t::Factors slope{};
      const t::Factors a = table.at(H, slope);
      const t::Factors plain = table.at(H);
      ASSERT_EQ(a.phi_x, plain.phi_x);
      ASSERT_EQ(a.phi_c, plain.phi_c);
      ASSERT_EQ(a.phi_fp, plain.phi_fp);
      const t::Factors up = table.exact(H + kDh);
      const t::Factors dn = table.exact(H - kDh);
      const auto expect = [&](double got, double u, double d, const char* what) {
        const double want = (u - d) / (2.0 * kDh);
        ASSERT_NEAR(got, want, kSlopeRelTol * std::max(1.0, std::abs(want)))
            << what << " " << g << " " << H;
      };
      expect(slope.phi_x, up.phi_x, dn.phi_x, "phi_x");
      expect(slope.phi_y, up.phi_y, dn.phi_y, "phi_y");
      expect(slope.phi_c, up.phi_c, dn.phi_c, "phi_c");
      expect(slope.dphi_s, up.dphi_s, dn.dphi_s, "dphi_s");
    }
    t::Factors clamped{};
    table.at(-0.3, clamped);
    EXPECT_EQ(clamped.phi_x, 0.0);
    EXPECT_EQ(clamped.phi_c, 0.0);
  }
}
