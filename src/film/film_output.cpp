#include "film/film_output.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "io/fields.hpp"

namespace pg::film {

namespace {
// A deformation field's value (fields built without one read 0).
double value(const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : 0.0; }
}  // namespace

std::string fields_csv(const FilmFields& f) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "theta [rad],zeta [m],h [m],p [Pa],p_contact [Pa],p_total [Pa],cavitated [1],"
                 "delta_bore [m],delta_piston [m]\n");
  for (int j = 0; j < f.n_rows; ++j) {
    for (int i = 0; i < f.n_theta; ++i) {
      const auto k = static_cast<std::size_t>(j) * static_cast<std::size_t>(f.n_theta) +
                     static_cast<std::size_t>(i);
      fmt::format_to(out, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{:.9g}\n",
                     f.theta[static_cast<std::size_t>(i)], f.zeta[static_cast<std::size_t>(j)],
                     f.h[k], f.p[k], f.p_contact[k], f.p[k] + f.p_contact[k],
                     static_cast<int>(f.cavitated[k]), value(f.delta_bore, k),
                     value(f.delta_piston, k));
    }
  }
  return fmt::to_string(b);
}

void write_field_vtu(const std::filesystem::path& file, const FilmFields& f, double radius,
                     bool wrapped) {
  const int cols = wrapped ? f.n_theta : f.n_theta + 1;
  std::vector<double> points;
  std::vector<int> tris;
  std::vector<io::NamedArray> data = {{"h", {}},           {"p", {}},         {"p_contact", {}},
                                      {"p_total", {}},     {"cavitated", {}}, {"delta_bore", {}},
                                      {"delta_piston", {}}};
  for (int j = 0; j < f.n_rows; ++j) {
    for (int c = 0; c < cols; ++c) {
      const int i = c % f.n_theta;
      // Node column angles (graded columns are not uniform); the seam column repeats θ_0 + 2π.
      const double theta =
          f.theta[static_cast<std::size_t>(i)] + (c == f.n_theta ? 2.0 * std::numbers::pi : 0.0);
      const double zeta = f.zeta[static_cast<std::size_t>(j)];
      if (wrapped) {
        points.insert(points.end(), {radius * std::sin(theta), radius * std::cos(theta), zeta});
      } else {
        points.insert(points.end(), {radius * theta, zeta, 0.0});
      }
      const auto k = static_cast<std::size_t>(j) * static_cast<std::size_t>(f.n_theta) +
                     static_cast<std::size_t>(i);
      data[0].values.push_back(f.h[k]);
      data[1].values.push_back(f.p[k]);
      data[2].values.push_back(f.p_contact[k]);
      data[3].values.push_back(f.p[k] + f.p_contact[k]);
      data[4].values.push_back(f.cavitated[k]);
      data[5].values.push_back(value(f.delta_bore, k));
      data[6].values.push_back(value(f.delta_piston, k));
    }
  }
  for (int j = 0; j + 1 < f.n_rows; ++j) {
    for (int i = 0; i < f.n_theta; ++i) {
      const int i1 = wrapped ? (i + 1) % f.n_theta : i + 1;
      const int a = j * cols + i;
      const int b = j * cols + i1;
      const int c = (j + 1) * cols + i1;
      const int d = (j + 1) * cols + i;
      tris.insert(tris.end(), {a, b, c, a, c, d});
    }
  }
  io::write_vtu(file, points, tris, data);
}

}  // namespace pg::film
