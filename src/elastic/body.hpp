// The description of one elastic solid (docs/model.md §13, docs/theory.md "Solid bodies"): its
// geometry, material, support, solid mesh and the surface grid its influence operator lives
// on. Plain data, SI, no deal.II: the film side, the cache and the CLI read it; pg_elastic_fe
// meshes and solves it.
#pragma once

#include <cstdint>
#include <string>

#include "core/hash.hpp"
#include "elastic/lame.hpp"

namespace pg::elastic {

enum class BodyKind {
  kBushing,  // the bore: lubricated surface inside (r = R_c), block-fixed z
  kPiston,   // the piston: lubricated surface outside (r = R_p), piston-fixed ζ
};

enum class BushingSupport {
  kRigidOuter,  // outer surface r = b held (u = 0) by a rigid block
  kBlockRing,   // embedded in a ring of block material b ≤ r ≤ c, held at r = c
};

/// The lubricated surface's patches: n_theta × n_axial equal patches of the cylinder r = R,
/// θ ∈ [0, 2π), axial coordinate s ∈ [s0, s0 + length). Patch (k, l) is centred at
/// θ_k = (k + ½) Δθ, s_l = s0 + (l + ½) Δs; index k + n_theta l.
struct SurfaceGrid {
  int n_theta = 0;
  int n_axial = 0;
  double radius = 0;  // R [m]
  double s0 = 0;      // axial coordinate of the surface's first end [m] (block z or piston ζ)
  double length = 0;  // [m]
  int size() const { return n_theta * n_axial; }
  double dtheta() const;
  double ds() const { return length / n_axial; }
  double patch_area() const { return radius * dtheta() * ds(); }
  double theta_centre(int k) const { return (k + 0.5) * dtheta(); }
  double s_centre(int l) const { return s0 + (l + 0.5) * ds(); }
};

/// A user's solid mesh (gmsh .msh) for the bushing: the lubricated surface (a cylinder
/// r = R_c along z) and the held surface carry physical tags; other boundaries are free.
struct UserMesh {
  std::string path;  // absolute, resolved against the case file
  int lubricated_tag = 1;
  int fixed_tag = 2;
  bool axisymmetric = false;   // declared: the operator is stored circulant (one column per ring)
  double length_scale = 1e-3;  // mesh coordinates × this = metres (gmsh files are usually in mm)
};

struct BodySpec {
  BodyKind kind = BodyKind::kBushing;
  // Geometry. Bushing: surface_radius = R_c (inner), outer_radius = b. Piston:
  // surface_radius = R_p (outer), inner_radius = bore of a hollow piston (0: solid).
  double surface_radius = 0;
  double outer_radius = 0;
  double inner_radius = 0;
  // L_cyl or L_p [m]. The solid's own axial coordinate s runs from 0 at its case-side end
  // (the bushing's edge at z_case, the piston's head end at ζ = −l_hc) to `length`; the film
  // transfer adds the offset, so the operator does not change when the block moves.
  double length = 0;
  Material material;
  BushingSupport support = BushingSupport::kRigidOuter;
  double ring_outer_radius = 0;  // c, with kBlockRing
  Material ring_material;        // with kBlockRing
  // The surface grid of the operator.
  int grid_theta = 32;
  int grid_axial = 24;
  // The solid mesh (built-in geometries): cells per patch around and along, cells through
  // the wall (bushing, hollow piston; the ring of a solid piston's outer layer), Q degree.
  int cells_per_patch_theta = 2;
  int cells_per_patch_axial = 1;
  int radial_cells = 2;
  int degree = 2;
  UserMesh user_mesh;  // used when user_mesh.path is not empty (bushing only)

  SurfaceGrid grid() const { return {grid_theta, grid_axial, surface_radius, 0.0, length}; }
  bool axisymmetric() const { return user_mesh.path.empty() || user_mesh.axisymmetric; }
  const char* name() const { return kind == BodyKind::kBushing ? "bushing" : "piston"; }
};

/// Every input that changes the operator, one line each with full precision (the user mesh
/// by its path and the FNV-1a of its bytes): the cache key's text.
std::string canonical_description(const BodySpec& b);

/// Checks a spec's numbers (positive radii in order, grid ≥ 2 × 1, mesh counts ≥ 1, the
/// solid piston's even cell count around): throws pg::InputError naming the quantity.
void validate(const BodySpec& b);

}  // namespace pg::elastic
