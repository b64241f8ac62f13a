#include "dynamics/periodic_orbit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/error.hpp"

namespace pg::dynamics {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Newton steps longer than this many state scales (max norm) are shortened to it: from the
// concentric start the orbit lies within about one clearance, and a longer step only
// leaves the region where the map's linearisation means anything.
constexpr double kMaxNewtonStep = 2.0;
// Backtracking of a Newton step that does not reduce the residual: halve at most this often,
// then fall back to one plain iteration.
constexpr int kMaxHalvings = 2;
// An Anderson step whose residual grows by more than this factor drops the history.
constexpr double kAndersonGrowth = 2.0;

VectorXd scaled(const std::vector<double>& v, const std::vector<double>& s) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i] / s[i];
  return out;
}

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

class Solver {
 public:
  Solver(PeriodMap& map, const PeriodicOptions& o,
         const std::function<void(const PeriodRecord&)>& on_period)
      : map_(map),
        o_(o),
        on_period_(on_period),
        n_(map.size()),
        scales_(map.scales()),
        monodromy_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_)) {}

  PeriodicSolution run(const std::vector<double>& y0) {
    switch (o_.method) {
      case io::PeriodicMethod::kIterate:
        iterate_or_anderson(y0, false);
        break;
      case io::PeriodicMethod::kAnderson:
        iterate_or_anderson(y0, true);
        break;
      case io::PeriodicMethod::kShooting:
        shooting(y0);
        break;
    }
    return std::move(s_);
  }

 private:
  // One period from x; `restart` as PeriodMap::map. Records it; returns its change.
  double period(const std::vector<double>& x, std::vector<double>& g, bool restart, bool sens,
                const std::string& step, bool record = true) {
    ++s_.periods;
    const int k = s_.periods;
    g = x;
    map_.map(k, g, restart || sens, sens ? monodromy_.data() : nullptr);
    s_.last_period = k;
    if (sens) ++s_.sensitivity_periods;
    PeriodRecord r;
    r.period = k;
    r.change = map_.change(k, x, g);
    r.step = step;
    r.sensitivities = sens;
    if (record) emit(r);
    return r.change;
  }

  void emit(const PeriodRecord& r) {
    s_.history.push_back(r);
    if (on_period_) on_period_(r);
  }

  void accept(const std::vector<double>& x, const std::vector<double>& g, bool sens) {
    s_.start = x;
    s_.end = g;
    s_.starts.push_back(x);
    s_.ends.push_back(g);
    if (sens) {
      s_.monodromy = monodromy_;
    } else {
      s_.monodromy.clear();
    }
  }

  // With Floquet multipliers wanted, the sensitivities ride along the period predicted to be
  // the last: where the previous change times the last contraction is below the tolerance.
  bool predict_last(double change_prev, double change_prev2) const {
    if (!o_.floquet || change_prev < 0) return false;
    if (change_prev < o_.tolerance) return true;
    if (change_prev2 <= 0) return false;
    const double rho = change_prev / change_prev2;
    return rho < 1.0 && change_prev * rho < o_.tolerance;
  }

  // Plain iteration (anderson = false) or Anderson acceleration of the period map.
  void iterate_or_anderson(const std::vector<double>& y0, bool anderson) {
    std::vector<double> x = y0, g;
    std::vector<std::vector<double>> dF, dG;  // differences of residuals and of images
    VectorXd f_prev;
    std::vector<double> g_prev;
    double change_prev = -1, change_prev2 = -1;
    bool restart = true;
    std::string step = "start";
    while (s_.periods < o_.max_periods) {
      const bool sens = predict_last(change_prev, change_prev2);
      double change = 0;
      try {
        change = period(x, g, restart, sens, step);
      } catch (const SolverError& e) {
        if (step != "anderson") throw;
        // The extrapolated state could not be integrated: plain iteration from the last image.
        s_.notes.push_back(
            fmt::format("period {}: the Anderson state failed ({}); iterating "
                        "from the last period's end",
                        s_.periods, e.what()));
        PeriodRecord r;
        r.period = s_.periods;
        r.change = -1;
        r.step = step;
        r.accepted = false;
        emit(r);
        dF.clear();
        dG.clear();
        x = g_prev;
        restart = true;
        step = "iterate (fallback)";
        continue;
      }
      accept(x, g, sens);
      if (change < o_.tolerance && s_.periods > 1) {
        s_.converged = true;
        if (o_.floquet && !sens && s_.periods < o_.max_periods) {
          // The converged period had no sensitivities: one more, from its end, with them.
          std::vector<double> gs;
          const double c2 = period(g, gs, true, true, "floquet");
          accept(g, gs, true);
          s_.converged = c2 < o_.tolerance;
        }
        return;
      }
      const VectorXd f = scaled(g, scales_) - scaled(x, scales_);
      change_prev2 = change_prev;
      change_prev = change;
      if (!anderson) {
        x = g;
        restart = false;
        step = "iterate";
        continue;
      }
      if (!g_prev.empty()) {
        if (f.norm() > kAndersonGrowth * f_prev.norm()) {
          dF.clear();
          dG.clear();
          s_.notes.push_back(
              fmt::format("period {}: the residual grew {:.3g}×; Anderson history dropped",
                          s_.periods, f.norm() / f_prev.norm()));
        } else {
          std::vector<double> df(static_cast<std::size_t>(n_));
          for (int i = 0; i < n_; ++i) df[static_cast<std::size_t>(i)] = f(i) - f_prev(i);
          dF.push_back(std::move(df));
          dG.push_back(difference(g, g_prev));
          if (static_cast<int>(dF.size()) > o_.anderson_depth) {
            dF.erase(dF.begin());
            dG.erase(dG.begin());
          }
        }
      }
      f_prev = f;
      g_prev = g;
      if (dF.empty()) {
        x = g;
        restart = false;
        step = "iterate";
        continue;
      }
      // γ = argmin |f − ΔF γ|, x = g − ΔG γ (Anderson's type II, undamped).
      const auto m = static_cast<Eigen::Index>(dF.size());
      MatrixXd a(n_, m);
      for (Eigen::Index j = 0; j < m; ++j) {
        for (int i = 0; i < n_; ++i) {
          a(i, j) = dF[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
        }
      }
      const VectorXd gamma = a.colPivHouseholderQr().solve(f);
      x = g;
      for (Eigen::Index j = 0; j < m; ++j) {
        for (int i = 0; i < n_; ++i) {
          x[static_cast<std::size_t>(i)] -=
              dG[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] * gamma(j);
        }
      }
      restart = true;
      step = "anderson";
    }
  }

  // Newton's method on G(x) − x = 0 with the monodromy of each period.
  void shooting(const std::vector<double>& y0) {
    std::vector<double> x = y0, g;
    double change = period(x, g, true, true, "start");
    accept(x, g, true);
    std::vector<double> trial, g_trial;
    while (s_.periods < o_.max_periods) {
      if (change < o_.tolerance && s_.periods > 1) {
        s_.converged = true;
        return;
      }
      if (change < o_.tolerance) {
        // Periodic from the start already: one confirming period (the measure wants two).
        const std::vector<double> xs = g;
        change = period(xs, g_trial, true, true, "iterate");
        accept(xs, g_trial, true);
        x = xs;
        g = g_trial;
        continue;
      }
      // (M − I) d = −(G(x) − x), in scaled states.
      const std::vector<double> mono = s_.monodromy;
      MatrixXd j(n_, n_);
      for (int c = 0; c < n_; ++c) {
        for (int r = 0; r < n_; ++r) {
          j(r, c) = mono[static_cast<std::size_t>(r) +
                         static_cast<std::size_t>(n_) * static_cast<std::size_t>(c)] *
                        scales_[static_cast<std::size_t>(c)] /
                        scales_[static_cast<std::size_t>(r)] -
                    (r == c ? 1.0 : 0.0);
        }
      }
      const VectorXd f = scaled(g, scales_) - scaled(x, scales_);
      VectorXd d = j.colPivHouseholderQr().solve(-f);
      if (!d.allFinite()) d = f;  // a singular M − I: the plain step
      const double len = d.lpNorm<Eigen::Infinity>();
      if (len > kMaxNewtonStep) d *= kMaxNewtonStep / len;
      ++s_.newton_iterations;
      double lambda = 1.0;
      bool accepted = false;
      for (int h = 0; h <= kMaxHalvings && s_.periods < o_.max_periods; ++h, lambda *= 0.5) {
        trial = x;
        for (int i = 0; i < n_; ++i) {
          trial[static_cast<std::size_t>(i)] +=
              lambda * d(i) * scales_[static_cast<std::size_t>(i)];
        }
        double c_trial = 0;
        try {
          c_trial =
              period(trial, g_trial, true, true,
                     lambda == 1.0 ? "newton" : fmt::format("newton (λ = {})", lambda), false);
        } catch (const SolverError& e) {
          s_.notes.push_back(fmt::format("period {}: the Newton state failed to integrate ({})",
                                         s_.periods, e.what()));
          PeriodRecord r{s_.periods, -1, "newton", true, false};
          emit(r);
          continue;
        }
        const VectorXd f_trial = scaled(g_trial, scales_) - scaled(trial, scales_);
        const bool decrease = f_trial.norm() < (1.0 - 1e-4 * lambda) * f.norm();
        PeriodRecord r;
        r.period = s_.periods;
        r.change = c_trial;
        r.step = lambda == 1.0 ? "newton" : fmt::format("newton (λ = {})", lambda);
        r.sensitivities = true;
        r.accepted = decrease || c_trial < o_.tolerance;
        emit(r);
        if (r.accepted) {
          x = trial;
          g = g_trial;
          change = c_trial;
          accept(x, g, true);
          accepted = true;
          break;
        }
      }
      if (accepted || s_.periods >= o_.max_periods) continue;
      // No decrease along the Newton direction: one plain iteration from the last image.
      s_.notes.push_back(
          fmt::format("period {}: no residual decrease along the Newton step; one plain iteration",
                      s_.periods));
      const std::vector<double> xs = s_.end;
      change = period(xs, g, true, true, "iterate (fallback)");
      x = xs;
      accept(x, g, true);
    }
  }

  PeriodMap& map_;
  const PeriodicOptions& o_;
  const std::function<void(const PeriodRecord&)>& on_period_;
  int n_;
  std::vector<double> scales_;
  std::vector<double> monodromy_;
  PeriodicSolution s_;
};

}  // namespace

PeriodicSolution solve_periodic(PeriodMap& map, const std::vector<double>& y0,
                                const PeriodicOptions& options,
                                const std::function<void(const PeriodRecord&)>& on_period) {
  if (static_cast<int>(y0.size()) != map.size()) {
    throw std::invalid_argument("solve_periodic: initial state of the wrong size");
  }
  Solver solver(map, options, on_period);
  return solver.run(y0);
}

std::string to_string(FloquetVerdict v) {
  switch (v) {
    case FloquetVerdict::kStable:
      return "stable";
    case FloquetVerdict::kMarginal:
      return "marginal";
    case FloquetVerdict::kUnstable:
      return "unstable";
    case FloquetVerdict::kUndetermined:
      return "undetermined";
  }
  return "unstable";
}

FloquetMultiplier make_multiplier(std::complex<double> mu) {
  FloquetMultiplier m;
  m.value = mu;
  m.modulus = std::abs(mu);
  m.frequency_ratio = std::abs(std::arg(mu)) / (2.0 * std::numbers::pi);
  return m;
}

namespace {
// The verdict of the largest modulus (kMarginalBand).
FloquetVerdict verdict_of(double largest) {
  if (largest > 1.0 + kMarginalBand) return FloquetVerdict::kUnstable;
  if (largest < 1.0 - kMarginalBand) return FloquetVerdict::kStable;
  return FloquetVerdict::kMarginal;
}

void sort_by_modulus(std::vector<FloquetMultiplier>& m) {
  std::stable_sort(m.begin(), m.end(), [](const FloquetMultiplier& a, const FloquetMultiplier& b) {
    return a.modulus > b.modulus;
  });
}
}  // namespace

FloquetAnalysis analyse_monodromy(int n, const std::vector<double>& monodromy) {
  if (monodromy.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n)) {
    throw std::invalid_argument("analyse_monodromy: matrix of the wrong size");
  }
  const Eigen::Map<const MatrixXd> m(monodromy.data(), n, n);
  Eigen::EigenSolver<MatrixXd> es(m, true);
  if (es.info() != Eigen::Success) {
    throw SolverError("Floquet analysis: eigenvalues did not converge");
  }
  FloquetAnalysis a;
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  const auto& ev = es.eigenvalues();
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return std::abs(ev(x)) > std::abs(ev(y)); });
  for (const int i : order) a.multipliers.push_back(make_multiplier(ev(i)));
  // eigenvectors() returns its matrix by value: keep it before taking a column.
  const Eigen::MatrixXcd vectors = es.eigenvectors();
  const auto v = vectors.col(order.front());
  for (int i = 0; i < n; ++i) a.dominant_mode.push_back(v(i));
  const double top = a.multipliers.front().modulus;
  a.verdict = verdict_of(top);
  return a;
}

FloquetAnalysis estimate_floquet(const std::vector<std::vector<double>>& starts,
                                 const std::vector<std::vector<double>>& ends,
                                 const std::vector<double>& scales, int depth) {
  FloquetAnalysis out;
  const int k = static_cast<int>(std::min(starts.size(), ends.size()));
  const int m = std::min(depth, k - 1);
  if (m < 1) return out;
  const auto n = static_cast<Eigen::Index>(scales.size());
  MatrixXd dx(n, m), dg(n, m);
  for (int j = 0; j < m; ++j) {
    const std::size_t a = static_cast<std::size_t>(k - m - 1) + static_cast<std::size_t>(j);
    for (Eigen::Index r = 0; r < n; ++r) {
      const auto ur = static_cast<std::size_t>(r);
      dx(r, j) = (starts[a + 1][ur] - starts[a][ur]) / scales[ur];
      dg(r, j) = (ends[a + 1][ur] - ends[a][ur]) / scales[ur];
    }
  }
  if (dx.norm() == 0.0) return out;
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(dx);
  if (qr.rank() == 0) return out;
  const MatrixXd h = qr.solve(dg);
  Eigen::EigenSolver<MatrixXd> es(h, true);
  if (es.info() != Eigen::Success) return out;
  Eigen::Index top = 0;
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    out.multipliers.push_back(make_multiplier(es.eigenvalues()(i)));
    if (std::abs(es.eigenvalues()(i)) > std::abs(es.eigenvalues()(top))) top = i;
  }
  sort_by_modulus(out.multipliers);
  const Eigen::MatrixXcd vectors = es.eigenvectors();  // by value (see analyse_monodromy)
  const Eigen::VectorXcd mode = dx.cast<std::complex<double>>() * vectors.col(top);
  for (Eigen::Index r = 0; r < n; ++r) {
    out.dominant_mode.push_back(mode(r) * scales[static_cast<std::size_t>(r)]);
  }
  const double topm = out.multipliers.front().modulus;
  out.verdict = verdict_of(topm);
  return out;
}

}  // namespace pg::dynamics
