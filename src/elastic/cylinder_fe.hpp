// 3-D linear elasticity of a thick-walled cylinder by deal.II (docs/theory.md, "Elastic
// bodies"): the solid-mechanics kernel the influence operators of the bushing and piston are
// built on (issue 16), verified here against Lamé. Kept in its own target (pg_elastic_fe):
// deal.II and the libraries it brings (201 shared objects, about 0.5 s and 150 MB to load)
// are linked only where a solid is solved, never into the pistongap binary's every start.
#pragma once

#include <cstddef>
#include <vector>

#include "elastic/lame.hpp"

namespace pg::elastic {

/// How the ends z = 0 and z = L are held.
enum class CylinderEnds {
  kFree,         // traction-free (a long cylinder: plane strain far from the ends)
  kPlaneStrain,  // u_z = 0, free in-plane: the plane-strain slice, exact Lamé
};

struct CylinderFeOptions {
  double length = 0;                    // L [m]
  unsigned circumferential_cells = 12;  // cells around at refinement 0 (one through the wall)
  unsigned axial_cells = 1;             // cells along z at refinement 0
  unsigned refinements = 0;             // global refinements (each halves every cell edge)
  unsigned degree = 2;                  // Q2 elements and a Q2 mapping of the curved surfaces
  CylinderEnds ends = CylinderEnds::kFree;
};

struct CylinderFeResult {
  std::size_t cells = 0;
  std::size_t dofs = 0;
  std::vector<double> inner_radial_displacement;  // u_r [m] at the inner-surface nodes at z = L/2
  double radius = 0;                              // the r of those nodes (a) [m]
  double wall_time_s = 0;
};

/// Solves the cylinder (inner radius a, outer b) under a uniform internal pressure p [Pa]
/// with its outer surface fixed (u = 0) and the ends as `o.ends`; returns u_r at mid-length.
/// Throws pg::SolverError if deal.II fails.
CylinderFeResult solve_pressurised_cylinder(const ThickCylinder& c, double pressure,
                                            const CylinderFeOptions& o);

}  // namespace pg::elastic
