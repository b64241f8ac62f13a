// The elastic part of a film model (docs/model.md §13, docs/theory.md "Elastohydrodynamic
// gap"): which deformation enters h = h_rigid + δ_bore + δ_piston, and the immutable data it
// is computed from — the bodies' influence operators (finite_element) or the local Winkler
// compliances (local). Built once per case and shared by every workspace.
#pragma once

#include <filesystem>
#include <memory>

#include "elastic/influence_operator.hpp"
#include "io/case.hpp"

namespace pg::film {

struct GapElasticity {
  io::ElasticModel model = io::ElasticModel::kRigid;
  // local: δ_bore = k_b (p + p_c), δ_piston = k_p (p + p_c) at every film node [m/Pa].
  double bore_compliance = 0;
  double piston_compliance = 0;
  // finite_element: the bodies' operators (their grids in body-local axial coordinates).
  std::shared_ptr<const elastic::OperatorData> bushing;
  std::shared_ptr<const elastic::OperatorData> piston;
  bool remove_piston_rigid_motion = true;
};

/// The elastic part of case c, or nullptr for rigid bodies. finite_element reads both
/// operators from cache_dir and throws pg::InputError naming the file and the remedy when
/// one is missing, corrupt or built for other bodies (`pistongap run` builds them first;
/// `pistongap elastic CASE` does so on its own).
std::shared_ptr<const GapElasticity> make_gap_elasticity(const io::Case& c,
                                                         const std::filesystem::path& cache_dir);

}  // namespace pg::film
