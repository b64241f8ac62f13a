#include "sim/periodic_report.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>

#include <fmt/format.h>

namespace pg::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::array<const char*, 4> kMicroNames = {"e_x", "e_y", "θ_x", "θ_y"};

// Thresholds of the diagnosis (docs/theory.md "Periodic orbits"): an amplitude ratio per
// revolution outside 1 ± kGrowthBand is growth or decay; a frequency farther than
// kHarmonicBand from a whole shaft order is not a harmonic of the revolution; a two-
// revolution change below kDoublingRatio of the one-revolution change is period doubling.
constexpr double kGrowthBand = 0.02;
constexpr double kHarmonicBand = 0.05;
constexpr double kDoublingRatio = 0.2;

std::string multiplier_text(const dynamics::FloquetMultiplier& m) {
  if (std::abs(m.value.imag()) < 1e-9 * std::max(1.0, m.modulus)) {
    return fmt::format("{:.4g} (real)", m.value.real());
  }
  return fmt::format("{:.4g} (|μ|, complex: frequency {:.3f} of the shaft speed, modulo 1)",
                     m.modulus, m.frequency_ratio);
}
}  // namespace

Stability analyse_stability(const io::Case& c, const dynamics::MicroMotionModel& model,
                            const std::vector<double>& y0, const dynamics::FloquetAnalysis& a,
                            const std::string& source) {
  const int n = model.state_size();
  Stability s;
  s.source = source;
  s.multipliers = a.multipliers;
  s.verdict = a.verdict;
  // The mode in piston terms: micro_position is smooth in y, so its derivative along the
  // real and imaginary parts of the eigenvector (by differences) maps the mode.
  std::vector<double> scales(static_cast<std::size_t>(n));
  model.state_scales(scales.data());
  double vmax = 0;
  for (int i = 0; i < n; ++i) {
    vmax = std::max(vmax, std::abs(a.dominant_mode[static_cast<std::size_t>(i)]) /
                              scales[static_cast<std::size_t>(i)]);
  }
  const double eps = vmax > 0 ? 1e-6 / vmax : 0.0;
  const auto p0 = model.micro_position(0.0, y0.data());
  std::array<std::complex<double>, 4> d{};
  for (int part = 0; part < 2 && eps > 0; ++part) {
    std::vector<double> y = y0;
    for (int i = 0; i < n; ++i) {
      const auto v = a.dominant_mode[static_cast<std::size_t>(i)];
      y[static_cast<std::size_t>(i)] += eps * (part == 0 ? v.real() : v.imag());
    }
    const auto p1 = model.micro_position(0.0, y.data());
    for (std::size_t k = 0; k < 4; ++k) {
      const double dk = (p1[k] - p0[k]) / eps;
      d[k] += part == 0 ? std::complex<double>(dk, 0) : std::complex<double>(0, dk);
    }
  }
  const auto edges = model.pump().kinematics().edges(0.0);
  const double cl = c.bore.clearance;
  const double tilt_scale = cl / std::max(edges.length, 1e-12);
  std::array<double, 4> m{};
  for (std::size_t k = 0; k < 4; ++k) m[k] = std::abs(d[k]) / (k < 2 ? cl : tilt_scale);
  auto edge_amp = [&](double zeta) {
    const auto ex = d[0] + zeta * d[3];
    const auto ey = d[1] - zeta * d[2];
    return std::sqrt(std::norm(ex) + std::norm(ey)) / cl;
  };
  std::array<double, 2> e{edge_amp(edges.outer), edge_amp(edges.inner)};
  const double mm = *std::max_element(m.begin(), m.end());
  const double em = std::max(e[0], e[1]);
  for (auto& x : m) x = mm > 0 ? x / mm : 0.0;
  for (auto& x : e) x = em > 0 ? x / em : 0.0;
  s.mode = m;
  s.mode_edges = e;
  std::string coords;
  for (std::size_t k = 0; k < 4; ++k) {
    if (m[k] >= 0.5) coords += (coords.empty() ? "" : ", ") + std::string(kMicroNames[k]);
  }
  if (a.verdict == dynamics::FloquetVerdict::kUndetermined) {
    s.description = fmt::format(
        "undetermined: the multiplier estimated from the revolutions, {}, contradicts their "
        "convergence (the estimate sees only the modes they excited); periodic.stability = "
        "\"floquet\" computes the multipliers",
        multiplier_text(a.multipliers.front()));
    return s;
  }
  const double ratio = e[0] > 0 && e[1] > 0 ? std::min(e[0], e[1]) / std::max(e[0], e[1]) : 0.0;
  s.description =
      fmt::format("{} ({}): largest multiplier {}{}; its mode moves mostly {}, {} at the {} edge{}",
                  dynamics::to_string(a.verdict),
                  source == "monodromy" ? "Floquet multipliers of the monodromy matrix"
                                        : "multipliers estimated from the revolutions",
                  multiplier_text(a.multipliers.front()),
                  a.verdict == dynamics::FloquetVerdict::kUnstable
                      ? fmt::format(", growing ×{:.3f} a revolution", a.multipliers.front().modulus)
                      : std::string(),
                  coords, ratio > 0.8 ? "about equally" : "most",
                  e[0] >= e[1] ? "outer (case-side)" : "inner (chamber-side)",
                  ratio > 0.8 ? " as at the other" : "");
  return s;
}

Diagnosis diagnose(const io::Case& c, const std::vector<double>& changes,
                   const std::vector<dynamics::FloquetMultiplier>& estimated,
                   const std::vector<TailSample>& tail) {
  Diagnosis d;
  d.estimated = estimated;
  // Contraction over the last (up to four) revolutions.
  bool monotone = true;
  double log_sum = 0;
  int ratios = 0;
  for (std::size_t i = changes.size() >= 5 ? changes.size() - 4 : 1; i < changes.size(); ++i) {
    if (changes[i - 1] <= 0) continue;
    const double r = changes[i] / changes[i - 1];
    monotone = monotone && r < 1.0;
    log_sum += std::log(std::max(r, 1e-300));
    ++ratios;
  }
  d.contraction = ratios > 0 ? std::exp(log_sum / ratios) : 0.0;
  if (monotone && d.contraction > 0 && d.contraction < 1 && !changes.empty()) {
    d.revolutions_needed = static_cast<int>(
        std::ceil(std::log(c.periodic.tolerance / changes.back()) / std::log(d.contraction)));
  }
  // The non-periodic part of the motion: each kept revolution minus their mean at the same
  // sample, at either edge.
  std::map<int, std::vector<const TailSample*>> revs;
  for (const auto& t : tail) revs[t.revolution].push_back(&t);
  std::vector<std::vector<const TailSample*>> full;
  std::size_t samples = 0;
  for (auto& [k, v] : revs) samples = std::max(samples, v.size());
  for (auto& [k, v] : revs) {
    if (v.size() == samples) full.push_back(v);
  }
  const std::size_t nk = full.size();
  bool doubling = false;
  if (nk >= 3 && samples > 0) {
    std::array<std::vector<std::complex<double>>, 2> mean;
    for (int e = 0; e < 2; ++e) mean[static_cast<std::size_t>(e)].assign(samples, 0.0);
    for (const auto& v : full) {
      for (std::size_t j = 0; j < samples; ++j) {
        for (std::size_t e = 0; e < 2; ++e) {
          mean[e][j] += std::complex<double>(v[j]->edges[2 * e], v[j]->edges[2 * e + 1]) /
                        static_cast<double>(nk);
        }
      }
    }
    auto dev = [&](std::size_t k, std::size_t j, std::size_t e) {
      return std::complex<double>(full[k][j]->edges[2 * e], full[k][j]->edges[2 * e + 1]) -
             mean[e][j];
    };
    std::array<std::vector<double>, 2> amp;
    for (std::size_t e = 0; e < 2; ++e) {
      for (std::size_t k = 0; k < nk; ++k) {
        double a = 0;
        for (std::size_t j = 0; j < samples; ++j) a = std::max(a, std::abs(dev(k, j, e)));
        amp[e].push_back(a);
      }
    }
    const std::size_t end = amp[1].back() > amp[0].back() ? 1 : 0;
    d.end = end == 0 ? "outer" : "inner";
    d.amplitude = amp[end].back();
    // Growth over the last (up to) four kept revolutions: a transient that passes near an
    // unstable orbit first decays and then grows, and the recent trend is what matters.
    const std::size_t first = nk > 4 ? nk - 4 : 0;
    d.growth = amp[end][first] > 0 ? std::pow(amp[end].back() / amp[end][first],
                                              1.0 / static_cast<double>(nk - 1 - first))
                                   : 1.0;
    // Its frequency: the largest peak of the DFT of the deviation over all kept samples,
    // scanned in shaft orders in [−2, 2] (a precession +x → +y is positive).
    double best = -1, best_f = 0;
    const double total = static_cast<double>(nk * samples);
    for (int step = -400; step <= 400; ++step) {
      const double f = step * 0.005;
      std::complex<double> z = 0;
      for (std::size_t k = 0; k < nk; ++k) {
        for (std::size_t j = 0; j < samples; ++j) {
          const double turns =
              static_cast<double>(k) + static_cast<double>(j) / static_cast<double>(samples);
          z += dev(k, j, end) * std::polar(1.0, -kTwoPi * f * turns);
        }
      }
      if (std::abs(z) / total > best) {
        best = std::abs(z) / total;
        best_f = f;
      }
    }
    d.frequency_ratio = best_f;
    // Period doubling: revolution k like k − 2 but unlike k − 1.
    if (nk >= 4) {
      double one = 0, two = 0;
      for (std::size_t j = 0; j < samples; ++j) {
        one = std::max(one, std::abs(dev(nk - 1, j, end) - dev(nk - 2, j, end)));
        two = std::max(two, std::abs(dev(nk - 1, j, end) - dev(nk - 3, j, end)));
      }
      doubling = one > 0 && two < kDoublingRatio * one;
    }
  }
  const double frac = std::abs(d.frequency_ratio - std::round(d.frequency_ratio));
  // Removing the mean over the kept revolutions at each sample takes out the whole orders
  // exactly, so a non-periodic motion without a frequency of its own (a slow drift) peaks
  // at about one window bin, 1/nk, from a whole order: a whirl must lie farther than that.
  const bool whirl = nk >= 3 && frac > std::max(kHarmonicBand, 1.5 / static_cast<double>(nk));
  // Decaying: the change (geometric mean of its last four ratios) or the non-periodic
  // amplitude falls by more than the band a revolution.
  const bool change_decays = d.contraction > 0 && d.contraction < 1 - kGrowthBand;
  const bool decaying = change_decays || (nk >= 3 && d.growth < 1 - kGrowthBand);
  const bool converging = monotone && d.contraction < 1 && d.contraction > 0;
  // A decaying motion is a slow approach to the orbit (alternating from revolution to
  // revolution where the multiplier is real and negative), whatever its shape; period
  // doubling is a two-revolution motion that does not decay.
  if (converging || decaying) {
    d.kind = whirl ? "decaying whirl" : "slow convergence";
    const double rho = change_decays || converging ? d.contraction : d.growth;
    if (!changes.empty() && rho > 0 && rho < 1) {
      d.contraction = rho;
      d.revolutions_needed = static_cast<int>(
          std::ceil(std::log(c.periodic.tolerance / changes.back()) / std::log(rho)));
    }
  } else if (doubling) {
    d.kind = "period doubling";
  } else if (nk >= 3 && d.growth > 1 + kGrowthBand) {
    d.kind = "growing whirl";
  } else if (whirl) {
    d.kind = "sustained whirl";
  } else if (ratios == 0 && nk < 3) {
    d.kind = "too few revolutions";  // one change, no tail: nothing to call a trend
  } else {
    d.kind = "irregular";
  }
  std::string t = fmt::format("{}: ", d.kind);
  if (d.kind == "slow convergence" || (d.kind == "decaying whirl" && d.revolutions_needed > 0)) {
    t += fmt::format(
        "the motion decays by {:.3f} per revolution; about {} more revolutions to "
        "ε = {}",
        d.contraction, std::max(d.revolutions_needed, 1), c.periodic.tolerance);
  } else if (d.kind == "period doubling") {
    t += "each revolution repeats the one before the last, not the last";
  } else if (d.kind == "too few revolutions") {
    t += fmt::format(
        "{} revolution(s) give no trend (last change {:.3g}); allow more "
        "(periodic.max_revolutions)",
        changes.size(), changes.empty() ? 0.0 : changes.back());
  } else {
    t += fmt::format("the change per revolution goes {:.3f}× a revolution", d.contraction);
  }
  if (nk >= 3) {
    t += fmt::format(
        "; the non-periodic motion is largest at the {} edge, {:.3g} um (amplitude × {:.3f} a "
        "revolution), at {:.3f} of the shaft speed ({} precession)",
        d.end == "outer" ? "outer (case-side)" : "inner (chamber-side)", d.amplitude * 1e6,
        d.growth, std::abs(d.frequency_ratio), d.frequency_ratio >= 0 ? "forward" : "backward");
  }
  if (!d.estimated.empty()) {
    t += fmt::format("; estimated multiplier of the revolution map {}",
                     multiplier_text(d.estimated.front()));
  }
  d.text = t;
  return d;
}

std::string tail_csv(const std::vector<TailSample>& tail) {
  std::string out =
      "revolution,shaft_angle_deg,eccentricity_x,eccentricity_y,tilt_x,tilt_y,"
      "eccentricity_x_outer,eccentricity_y_outer,eccentricity_x_inner,eccentricity_y_inner\n";
  for (const auto& s : tail) {
    out +=
        fmt::format("{},{:.6g},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
                    s.revolution, s.shaft_angle * 180.0 / std::numbers::pi, s.micro[0], s.micro[1],
                    s.micro[2], s.micro[3], s.edges[0], s.edges[1], s.edges[2], s.edges[3]);
  }
  return out;
}

}  // namespace pg::sim
