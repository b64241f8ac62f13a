// Displacement-chamber pressure p_DC(φ) (docs/model.md §7).
#pragma once

#include "io/case.hpp"

namespace pg::pump {

/// p_DC as a function of shaft angle: the smooth profile (p_low in suction, p_high in
/// delivery, half-cosine ramps) or a periodic table, linearly interpolated.
class ChamberPressure {
 public:
  explicit ChamberPressure(const io::ChamberSpec& spec);

  /// Gauge pressure [Pa] at shaft angle φ [rad] (any real φ; periodic in 2π).
  double operator()(double shaft_angle) const;

 private:
  io::ChamberSpec spec_;
};

}  // namespace pg::pump
