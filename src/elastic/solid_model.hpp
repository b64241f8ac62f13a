// A body's 3-D linear-elastic finite-element model (docs/theory.md "Solid bodies"): its mesh
// (built-in bushing or piston, or a user's gmsh mesh), the stiffness matrix factorised once
// (UMFPACK), and the loads of its surface patches. From it: the influence operator (one
// solve per axial ring of an axisymmetric body, one per patch otherwise), direct solves of
// any patch-pressure field (the superposition check) and VTU fields for ParaView. deal.II
// lives behind this header (pg_elastic_fe only).
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "elastic/influence_operator.hpp"

namespace pg::elastic {

struct SolidStats {
  std::size_t cells = 0;
  std::size_t dofs = 0;
  double mesh_seconds = 0;
  double assembly_seconds = 0;
  double factorisation_seconds = 0;
};

class SolidModel {
 public:
  /// Meshes, assembles and factorises. Throws pg::InputError for a bad spec or user mesh,
  /// pg::SolverError if deal.II fails.
  explicit SolidModel(const BodySpec& spec);
  ~SolidModel();
  SolidModel(const SolidModel&) = delete;
  SolidModel& operator=(const SolidModel&) = delete;

  const SolidStats& stats() const;
  const BodySpec& spec() const;
  /// The patch areas A of the solid's own surface [m²].
  const std::vector<double>& patch_areas() const;

  /// The operator: circulant for an axisymmetric body unless `dense`, else dense.
  /// `progress(done, total)` after each solve.
  OperatorData build_operator(bool dense = false,
                              const std::function<void(int, int)>& progress = {});

  /// Patch-mean surface displacements δ (as the operator's) under patch pressures p and the
  /// chamber pressure, by one direct solve.
  std::vector<double> surface_displacement(std::span<const double> patch_pressure,
                                           double chamber_pressure);

  /// Writes the displacement field (and its radial part) under this load as VTU.
  void write_vtu(const std::string& path, std::span<const double> patch_pressure,
                 double chamber_pressure);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pg::elastic
