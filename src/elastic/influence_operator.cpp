#include "elastic/influence_operator.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

namespace {

// FFTW's planner (plan creation and destruction) is not thread-safe; its execution is. Runs
// in threads of one process (the Python module's sweeps) each plan their own operators.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

void destroy_plans(void*& forward, void*& backward) {
  const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  if (forward != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(forward));
  if (backward != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(backward));
  forward = nullptr;
  backward = nullptr;
}

}  // namespace

double OperatorData::at(int row, int col) const {
  const int n = grid.size();
  if (form == OperatorForm::kDense) {
    return coefficients[static_cast<std::size_t>(row) * n + col];
  }
  const int nt = grid.n_theta;
  const int k = row % nt;
  const int l = row / nt;
  const int i = col % nt;
  const int j = col / nt;
  const int shift = ((k - i) % nt + nt) % nt;
  return coefficients[(static_cast<std::size_t>(l) * grid.n_axial + j) * nt + shift];
}

double OperatorData::largest_coefficient() const {
  double m = 0;
  for (const double c : coefficients) m = std::max(m, std::abs(c));
  return m;
}

std::vector<double> OperatorData::dense() const {
  const int n = grid.size();
  std::vector<double> d(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) d[static_cast<std::size_t>(r) * n + c] = at(r, c);
  }
  return d;
}

namespace {

fftw_complex* as_fftw(std::vector<std::complex<double>>& v) {
  // std::complex<double> and fftw_complex share their layout (FFTW manual, §4.1.1).
  return reinterpret_cast<fftw_complex*>(
      v.data());  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}

}  // namespace

InfluenceOperator::InfluenceOperator(OperatorData data) : data_(std::move(data)) {
  const int n = data_.grid.size();
  const std::size_t expected =
      data_.form == OperatorForm::kDense
          ? static_cast<std::size_t>(n) * n
          : static_cast<std::size_t>(data_.grid.n_axial) * data_.grid.n_axial * data_.grid.n_theta;
  if (n <= 0 || data_.coefficients.size() != expected ||
      data_.chamber_response.size() != static_cast<std::size_t>(n)) {
    throw SolverError(fmt::format(
        "elastic operator: {} coefficients and {} chamber responses do not fit a {} × {} grid",
        data_.coefficients.size(), data_.chamber_response.size(), data_.grid.n_theta,
        data_.grid.n_axial));
  }
  if (data_.form == OperatorForm::kDense) return;
  const int nt = data_.grid.n_theta;
  const int na = data_.grid.n_axial;
  n_modes_ = nt / 2 + 1;
  real_in_.assign(static_cast<std::size_t>(nt) * na, 0.0);
  modes_in_.assign(static_cast<std::size_t>(n_modes_) * na, {});
  modes_out_.assign(static_cast<std::size_t>(n_modes_) * na, {});
  // na transforms of length nt: input block j at j nt (stride 1), output block j at j n_modes.
  int len = nt;
  std::unique_lock<std::mutex> planning(fftw_planner_mutex());
  forward_ = fftw_plan_many_dft_r2c(1, &len, na, real_in_.data(), nullptr, 1, nt,
                                    as_fftw(modes_in_), nullptr, 1, n_modes_, FFTW_ESTIMATE);
  backward_ = fftw_plan_many_dft_c2r(1, &len, na, as_fftw(modes_out_), nullptr, 1, n_modes_,
                                     real_in_.data(), nullptr, 1, nt, FFTW_ESTIMATE);
  planning.unlock();
  if (forward_ == nullptr || backward_ == nullptr) {
    throw SolverError("elastic operator: FFTW could not plan the circumferential transforms");
  }
  // The spectra of every column c_lj, laid out [(l n_modes + m) na + j] for the apply loop;
  // 1/nt (FFTW's unnormalised inverse) folded in.
  spectrum_.assign(static_cast<std::size_t>(na) * n_modes_ * na, {});
  for (int l = 0; l < na; ++l) {
    for (int j = 0; j < na; ++j) {
      std::copy_n(data_.coefficients.begin() + (static_cast<std::ptrdiff_t>(l) * na + j) * nt, nt,
                  real_in_.begin());
      fftw_execute(static_cast<fftw_plan>(forward_));
      for (int m = 0; m < n_modes_; ++m) {
        spectrum_[(static_cast<std::size_t>(l) * n_modes_ + m) * na + j] =
            modes_in_[m] / static_cast<double>(nt);
      }
    }
  }
}

InfluenceOperator::~InfluenceOperator() { destroy_plans(forward_, backward_); }

InfluenceOperator::InfluenceOperator(InfluenceOperator&& o) noexcept
    : data_(std::move(o.data_)),
      n_modes_(o.n_modes_),
      spectrum_(std::move(o.spectrum_)),
      real_in_(std::move(o.real_in_)),
      modes_in_(std::move(o.modes_in_)),
      modes_out_(std::move(o.modes_out_)),
      forward_(std::exchange(o.forward_, nullptr)),
      backward_(std::exchange(o.backward_, nullptr)) {}

InfluenceOperator& InfluenceOperator::operator=(InfluenceOperator&& o) noexcept {
  if (this != &o) {
    destroy_plans(forward_, backward_);
    data_ = std::move(o.data_);
    n_modes_ = o.n_modes_;
    spectrum_ = std::move(o.spectrum_);
    real_in_ = std::move(o.real_in_);
    modes_in_ = std::move(o.modes_in_);
    modes_out_ = std::move(o.modes_out_);
    forward_ = std::exchange(o.forward_, nullptr);
    backward_ = std::exchange(o.backward_, nullptr);
  }
  return *this;
}

void InfluenceOperator::apply_circulant(std::span<const double> p, std::span<double> delta) {
  const int nt = data_.grid.n_theta;
  const int na = data_.grid.n_axial;
  std::copy(p.begin(), p.end(), real_in_.begin());
  fftw_execute(static_cast<fftw_plan>(forward_));
  // Mode m of ring l: Σ_j ĉ_lj[m] p̂_j[m]; the inputs' mode m of ring j is at j n_modes + m.
  for (int l = 0; l < na; ++l) {
    for (int m = 0; m < n_modes_; ++m) {
      const std::complex<double>* s = &spectrum_[(static_cast<std::size_t>(l) * n_modes_ + m) * na];
      std::complex<double> acc{};
      for (int j = 0; j < na; ++j) {
        acc += s[j] * modes_in_[static_cast<std::size_t>(j) * n_modes_ + m];
      }
      modes_out_[static_cast<std::size_t>(l) * n_modes_ + m] = acc;
    }
  }
  fftw_execute(static_cast<fftw_plan>(backward_));
  std::copy_n(real_in_.begin(), static_cast<std::ptrdiff_t>(nt) * na, delta.begin());
}

void InfluenceOperator::apply(std::span<const double> p, double chamber_pressure,
                              std::span<double> delta) {
  const auto n = static_cast<std::size_t>(data_.grid.size());
  if (p.size() != n || delta.size() != n) {
    throw SolverError(
        fmt::format("elastic operator: {} pressures and {} displacements for {} "
                    "patches",
                    p.size(), delta.size(), n));
  }
  if (data_.form == OperatorForm::kCirculant) {
    apply_circulant(p, delta);
  } else {
    for (std::size_t r = 0; r < n; ++r) {
      const double* row = &data_.coefficients[r * n];
      double acc = 0;
      for (std::size_t c = 0; c < n; ++c) acc += row[c] * p[c];
      delta[r] = acc;
    }
  }
  if (chamber_pressure != 0) {
    for (std::size_t r = 0; r < n; ++r) delta[r] += data_.chamber_response[r] * chamber_pressure;
  }
}

}  // namespace pg::elastic
