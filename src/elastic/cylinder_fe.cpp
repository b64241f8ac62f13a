#include "elastic/cylinder_fe.hpp"

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

namespace {

constexpr dealii::types::boundary_id kInner = 0;
constexpr dealii::types::boundary_id kOuter = 1;
constexpr dealii::types::boundary_id kEnds = 2;

CylinderFeResult solve(const ThickCylinder& c, double pressure, const CylinderFeOptions& o) {
  using namespace dealii;  // NOLINT(google-build-using-namespace): deal.II's own idiom, local
  const auto start = std::chrono::steady_clock::now();
  const double a = c.inner_radius;
  const double b = c.outer_radius;
  const double length = o.length;
  Triangulation<3> tria;
  // One cell through the wall, `circumferential_cells` around, a CylindricalManifold on every
  // cell, so refinement and the Q2 mapping follow the cylinders.
  GridGenerator::cylinder_shell(tria, length, a, b, o.circumferential_cells, o.axial_cells);
  for (const auto& cell : tria.active_cell_iterators()) {
    for (const unsigned f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const Point<3> x = cell->face(f)->center();
      const double tol = 1e-9 * length;
      if (std::abs(x[2]) < tol || std::abs(x[2] - length) < tol) {
        cell->face(f)->set_boundary_id(kEnds);
      } else {
        cell->face(f)->set_boundary_id(std::hypot(x[0], x[1]) < 0.5 * (a + b) ? kInner : kOuter);
      }
    }
  }
  tria.refine_global(o.refinements);

  const FESystem<3> fe(FE_Q<3>(o.degree), 3);
  const MappingQ<3> mapping(o.degree);
  DoFHandler<3> dofs(tria);
  dofs.distribute_dofs(fe);

  AffineConstraints<double> constraints;
  VectorTools::interpolate_boundary_values(mapping, dofs, kOuter, Functions::ZeroFunction<3>(3),
                                           constraints);
  if (o.ends == CylinderEnds::kPlaneStrain) {
    VectorTools::interpolate_boundary_values(mapping, dofs, kEnds, Functions::ZeroFunction<3>(3),
                                             constraints,
                                             fe.component_mask(FEValuesExtractors::Scalar(2)));
  }
  constraints.close();

  DynamicSparsityPattern dsp(dofs.n_dofs());
  DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
  SparsityPattern pattern;
  pattern.copy_from(dsp);
  SparseMatrix<double> stiffness(pattern);
  Vector<double> rhs(dofs.n_dofs());
  Vector<double> u(dofs.n_dofs());

  const double lambda = c.material.lame_lambda();
  const double mu = c.material.shear_modulus();
  const QGauss<3> quadrature(o.degree + 1);
  const QGauss<2> face_quadrature(o.degree + 1);
  FEValues<3> fv(mapping, fe, quadrature, update_gradients | update_JxW_values);
  FEFaceValues<3> ffv(mapping, fe, face_quadrature,
                      update_values | update_normal_vectors | update_JxW_values);
  const unsigned n = fe.n_dofs_per_cell();
  FullMatrix<double> ke(n, n);
  Vector<double> fe_rhs(n);
  std::vector<types::global_dof_index> local(n);
  for (const auto& cell : dofs.active_cell_iterators()) {
    ke = 0;
    fe_rhs = 0;
    fv.reinit(cell);
    // Linear elasticity, a(u, v) = ∫ λ div u div v + 2 μ ε(u) : ε(v) (docs/theory.md).
    for (unsigned q = 0; q < quadrature.size(); ++q) {
      for (unsigned i = 0; i < n; ++i) {
        const unsigned ci = fe.system_to_component_index(i).first;
        const Tensor<1, 3> gi = fv.shape_grad(i, q);
        for (unsigned j = 0; j < n; ++j) {
          const unsigned cj = fe.system_to_component_index(j).first;
          const Tensor<1, 3> gj = fv.shape_grad(j, q);
          ke(i, j) +=
              (gi[ci] * gj[cj] * lambda + gi[cj] * gj[ci] * mu + (ci == cj ? gi * gj * mu : 0.0)) *
              fv.JxW(q);
        }
      }
    }
    // The internal pressure: traction −p n on the inner surface (n the body's outward normal).
    for (const unsigned f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kInner) continue;
      ffv.reinit(cell, f);
      for (unsigned q = 0; q < face_quadrature.size(); ++q) {
        const Tensor<1, 3> normal = ffv.normal_vector(q);
        for (unsigned i = 0; i < n; ++i) {
          const unsigned ci = fe.system_to_component_index(i).first;
          fe_rhs(i) += ffv.shape_value(i, q) * (-pressure * normal[ci]) * ffv.JxW(q);
        }
      }
    }
    cell->get_dof_indices(local);
    constraints.distribute_local_to_global(ke, fe_rhs, local, stiffness, rhs);
  }

  SparseDirectUMFPACK direct;
  direct.initialize(stiffness);
  direct.vmult(u, rhs);
  constraints.distribute(u);

  CylinderFeResult r;
  r.cells = tria.n_active_cells();
  r.dofs = dofs.n_dofs();
  // u_r at the nodes of the inner surface at mid-length (the Q2 mapping puts them on the
  // cylinder r = a itself): the x and y components of each node, paired by position.
  r.radius = a;
  std::vector<Point<3>> at(dofs.n_dofs());
  DoFTools::map_dofs_to_support_points(mapping, dofs, at);
  const IndexSet x_dofs =
      DoFTools::extract_dofs(dofs, fe.component_mask(FEValuesExtractors::Scalar(0)));
  const IndexSet y_dofs =
      DoFTools::extract_dofs(dofs, fe.component_mask(FEValuesExtractors::Scalar(1)));
  const double tol = 1e-9 * b;
  auto on_inner_mid = [&](types::global_dof_index i) {
    return std::abs(std::hypot(at[i][0], at[i][1]) - a) < tol &&
           std::abs(at[i][2] - 0.5 * length) < tol;
  };
  std::vector<types::global_dof_index> ys;
  for (const auto j : y_dofs) {
    if (on_inner_mid(j)) ys.push_back(j);
  }
  for (const auto i : x_dofs) {
    if (!on_inner_mid(i)) continue;
    for (const auto j : ys) {
      if (at[i].distance(at[j]) < tol) {
        const double theta = std::atan2(at[i][1], at[i][0]);
        r.inner_radial_displacement.push_back(u[i] * std::cos(theta) + u[j] * std::sin(theta));
        break;
      }
    }
  }
  if (r.inner_radial_displacement.empty()) {
    throw SolverError(
        "elastic cylinder solve: no node on the inner surface at mid-length "
        "(give an even number of axial cells, or one)");
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

CylinderFeResult solve_pressurised_cylinder(const ThickCylinder& c, double pressure,
                                            const CylinderFeOptions& o) {
  try {
    return solve(c, pressure, o);
  } catch (const std::exception& e) {
    throw SolverError(fmt::format("elastic cylinder solve failed (deal.II): {}", e.what()));
  }
}

}  // namespace pg::elastic
