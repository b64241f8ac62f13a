#include "elastic/solid_model.hpp"

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

namespace {

using namespace dealii;  // NOLINT(google-build-using-namespace): deal.II's own idiom, local

// Boundary ids of every body (docs/theory.md "Solid bodies").
constexpr types::boundary_id kLubricated = 0;
constexpr types::boundary_id kFixed = 1;
constexpr types::boundary_id kChamber = 2;
constexpr types::boundary_id kFree = 3;
// Material ids: the body, the block ring around a bushing, a solid piston's core (the body's
// material; flat geometry, no cylindrical manifold).
constexpr types::material_id kBodyMaterial = 0;
constexpr types::material_id kRingMaterial = 1;
constexpr types::material_id kCoreMaterial = 2;
constexpr types::manifold_id kCylinder = 1;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The cross-section: uniform in θ (Nc = grid_theta × cells_per_patch_theta cells around, so
// rotating by one patch maps the mesh onto itself), layers of cells through the wall. A solid
// piston's core is Nc/2 kites meeting on the axis, one per two surface cells.
void make_cross_section(const BodySpec& b, Triangulation<2>& t) {
  const int nc = b.grid_theta * b.cells_per_patch_theta;
  std::vector<Point<2>> vertices;
  std::vector<CellData<2>> cells;
  auto add_layers = [&](const std::vector<double>& inner, const std::vector<double>& radii_out,
                        int layers, types::material_id material, unsigned first_vertex) {
    // Vertex (q, t) of this block: t = 0 is `inner` (already added at first_vertex); radii
    // go linearly from inner[q] to radii_out[q].
    const auto base = static_cast<unsigned>(vertices.size());
    for (int layer = 1; layer <= layers; ++layer) {
      for (int q = 0; q < nc; ++q) {
        const double r = inner[q] + (radii_out[q] - inner[q]) * layer / layers;
        const double phi = kTwoPi * q / nc;
        vertices.emplace_back(r * std::cos(phi), r * std::sin(phi));
      }
    }
    auto v = [&](int q, int layer) {
      const int qq = q % nc;
      return layer == 0 ? first_vertex + qq : base + (layer - 1) * nc + qq;
    };
    for (int layer = 0; layer < layers; ++layer) {
      for (int q = 0; q < nc; ++q) {
        CellData<2> c;
        // ξ outward, η counter-clockwise: right-handed.
        c.vertices = {v(q, layer), v(q, layer + 1), v(q + 1, layer), v(q + 1, layer + 1)};
        c.material_id = material;
        cells.push_back(c);
      }
    }
    return base + (layers - 1) * nc;  // first vertex of the outer circle
  };
  auto add_circle = [&](const std::vector<double>& radii) {
    const auto base = static_cast<unsigned>(vertices.size());
    for (int q = 0; q < nc; ++q) {
      const double phi = kTwoPi * q / nc;
      vertices.emplace_back(radii[q] * std::cos(phi), radii[q] * std::sin(phi));
    }
    return base;
  };
  const auto uniform = [nc](double r) { return std::vector<double>(nc, r); };

  if (b.kind == BodyKind::kBushing) {
    const unsigned inner = add_circle(uniform(b.surface_radius));
    const unsigned outer = add_layers(uniform(b.surface_radius), uniform(b.outer_radius),
                                      b.radial_cells, kBodyMaterial, inner);
    if (b.support == BushingSupport::kBlockRing) {
      add_layers(uniform(b.outer_radius), uniform(b.ring_outer_radius), std::max(2, b.radial_cells),
                 kRingMaterial, outer);
    }
  } else if (b.inner_radius > 0) {
    const unsigned inner = add_circle(uniform(b.inner_radius));
    add_layers(uniform(b.inner_radius), uniform(b.surface_radius), b.radial_cells, kBodyMaterial,
               inner);
  } else {
    // Kites O, A_i, B_i, A_{i+1}: A on the patch-aligned even vertices at ρ = R/2, B between
    // them at ρ / cos α (the kite's angles at A are right angles), α = 2π / Nc.
    const double rho = 0.5 * b.surface_radius;
    const double alpha = kTwoPi / nc;
    std::vector<double> inner(nc);
    for (int q = 0; q < nc; ++q) inner[q] = q % 2 == 0 ? rho : rho / std::cos(alpha);
    vertices.emplace_back(0.0, 0.0);
    const unsigned ring = add_circle(inner);
    for (int i = 0; i < nc / 2; ++i) {
      CellData<2> c;
      c.vertices = {0U, ring + 2 * i, ring + (2 * i + 2) % nc, ring + 2 * i + 1};
      c.material_id = kCoreMaterial;
      cells.push_back(c);
    }
    add_layers(inner, uniform(b.surface_radius), b.radial_cells, kBodyMaterial, ring);
  }
  GridTools::consistently_order_cells(cells);
  t.create_triangulation(vertices, cells, SubCellData());
}

void classify_builtin_boundary(const BodySpec& b, Triangulation<3>& tria) {
  const double length = b.length;
  const double tol = 1e-9 * std::max(length, b.surface_radius);
  const double outer =
      b.kind == BodyKind::kBushing
          ? (b.support == BushingSupport::kBlockRing ? b.ring_outer_radius : b.outer_radius)
          : b.surface_radius;
  for (const auto& cell : tria.active_cell_iterators()) {
    if (cell->material_id() != kCoreMaterial) cell->set_all_manifold_ids(kCylinder);
  }
  for (const auto& cell : tria.active_cell_iterators()) {
    for (const unsigned f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      bool z0 = true;
      bool z1 = true;
      bool at_surface = true;
      bool at_outer = true;
      for (const unsigned v : face->vertex_indices()) {
        const Point<3>& x = face->vertex(v);
        const double r = std::hypot(x[0], x[1]);
        z0 = z0 && std::abs(x[2]) < tol;
        z1 = z1 && std::abs(x[2] - length) < tol;
        at_surface = at_surface && std::abs(r - b.surface_radius) < tol;
        at_outer = at_outer && std::abs(r - outer) < tol;
      }
      types::boundary_id id = kFree;
      const bool lateral = !z0 && !z1;
      if (at_surface && lateral) {
        id = kLubricated;
      } else if (b.kind == BodyKind::kBushing) {
        if (at_outer && lateral) id = kFixed;
      } else {
        // The head end is held by the ball joint; the chamber-side end face and a hollow
        // piston's bore carry p_DC.
        id = z0 ? kFixed : kChamber;
      }
      face->set_boundary_id(id);
    }
  }
}

void read_user_mesh(const BodySpec& b, Triangulation<3>& tria) {
  const UserMesh& m = b.user_mesh;
  if (!std::filesystem::exists(m.path)) {
    throw InputError(fmt::format("elastic.bushing_mesh: no such file '{}'", m.path));
  }
  GridIn<3> in;
  in.attach_triangulation(tria);
  try {
    // deal.II's own reader of gmsh's ASCII formats 2.2 and 4.1: it carries the physical tags
    // of boundary faces over as boundary ids (its gmsh-API reader, read_msh(file name), did
    // not in deal.II 9.4 with gmsh 4.8: every face came out as 0).
    std::ifstream file(m.path);
    in.read_msh(file);
  } catch (const std::exception& e) {
    throw InputError(
        fmt::format("elastic.bushing_mesh: cannot read '{}' as a gmsh mesh: {}", m.path, e.what()));
  }
  GridTools::scale(m.length_scale, tria);
  std::size_t lubricated = 0;
  std::size_t fixed = 0;
  std::map<int, std::size_t> tags;  // every boundary tag met, for the message
  const double tol_r = 0.01 * b.surface_radius;
  const double tol_z = 1e-6 * b.length + 1e-12;
  for (const auto& cell : tria.active_cell_iterators()) {
    if (cell->reference_cell() != ReferenceCells::Hexahedron) {
      throw InputError(
          fmt::format("elastic.bushing_mesh: '{}' has non-hexahedral cells; give a hexahedral mesh "
                      "(gmsh: Recombine and a transfinite or extruded volume)",
                      m.path));
    }
    cell->set_material_id(kBodyMaterial);
    for (const unsigned f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      const int tag = face->boundary_id();
      ++tags[tag];
      if (tag == m.lubricated_tag) {
        for (const unsigned v : face->vertex_indices()) {
          const Point<3>& x = face->vertex(v);
          if (std::abs(std::hypot(x[0], x[1]) - b.surface_radius) > tol_r || x[2] < -tol_z ||
              x[2] > b.length + tol_z) {
            throw InputError(fmt::format(
                "elastic.bushing_mesh: '{}': a face tagged {} (lubricated) has a vertex at "
                "r = {:.6g} mm, z = {:.6g} mm, off the bore r = R_c = {:.6g} mm, "
                "0 ≤ z ≤ L_cyl = {:.6g} mm (the bore's axis must be z, its case-side end at "
                "z = 0; see elastic.bushing_mesh_scale)",
                m.path, tag, std::hypot(x[0], x[1]) * 1e3, x[2] * 1e3, b.surface_radius * 1e3,
                b.length * 1e3));
          }
        }
        face->set_boundary_id(kLubricated);
        ++lubricated;
      } else if (tag == m.fixed_tag) {
        face->set_boundary_id(kFixed);
        ++fixed;
      } else {
        face->set_boundary_id(kFree);
      }
    }
  }
  if (lubricated == 0 || fixed == 0) {
    std::string found;
    for (const auto& [tag, count] : tags) {
      found += fmt::format("{}{} × {}", found.empty() ? "" : ", ", count, tag);
    }
    throw InputError(fmt::format(
        "elastic.bushing_mesh: '{}' has {} boundary faces tagged {} (lubricated, "
        "elastic.bushing_mesh_lubricated_tag) and {} tagged {} (held, "
        "elastic.bushing_mesh_fixed_tag); both must be present (its boundary faces by tag: {})",
        m.path, lubricated, m.lubricated_tag, fixed, m.fixed_tag, found.empty() ? "none" : found));
  }
}

// u·e_r at each output point: the radial displacement (positive outward).
class RadialDisplacement : public DataPostprocessorScalar<3> {
 public:
  RadialDisplacement()
      : DataPostprocessorScalar<3>("radial_displacement",
                                   update_values | update_quadrature_points) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& in,
                             std::vector<Vector<double>>& out) const override {
    for (std::size_t q = 0; q < in.solution_values.size(); ++q) {
      const Point<3>& x = in.evaluation_points[q];
      const double r = std::hypot(x[0], x[1]);
      out[q](0) =
          r > 0 ? (in.solution_values[q](0) * x[0] + in.solution_values[q](1) * x[1]) / r : 0.0;
    }
  }
};

}  // namespace

struct SolidModel::Impl {
  BodySpec spec;
  SolidStats stats;
  Triangulation<3> tria;
  FESystem<3> fe;
  MappingQ<3> mapping;
  DoFHandler<3> dofs;
  AffineConstraints<double> constraints;
  SparsityPattern pattern;
  SparseMatrix<double> stiffness;
  // The stiffness matrix is symmetric positive definite once the held dofs are eliminated
  // (their rows and columns are unit): CHOLMOD's supernodal Cholesky (SuiteSparse, which
  // deal.II's UMFPACK comes from; through Eigen's wrapper), 5-10x faster here than UMFPACK's
  // LU and with a much smaller factor (docs/performance.md).
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  Eigen::VectorXd rhs_e, u_e;
  // b_P: the load of a unit pressure on patch P, ∫_P N (−n) dA, as (dof, value) pairs.
  std::vector<std::vector<std::pair<types::global_dof_index, double>>> patch_loads;
  std::vector<double> area;
  Vector<double> chamber_load;
  Vector<double> rhs;
  Vector<double> u;

  explicit Impl(const BodySpec& b)
      : spec(b), fe(FE_Q<3>(b.degree), 3), mapping(b.user_mesh.path.empty() ? b.degree : 1) {}

  void mesh() {
    const auto t0 = std::chrono::steady_clock::now();
    if (spec.user_mesh.path.empty()) {
      Triangulation<2> section;
      make_cross_section(spec, section);
      const int nz = spec.grid_axial * spec.cells_per_patch_axial;
      std::vector<double> slices(nz + 1);
      for (int q = 0; q <= nz; ++q) slices[q] = spec.length * q / nz;
      GridGenerator::extrude_triangulation(section, slices, tria);
      tria.set_manifold(kCylinder, CylindricalManifold<3>(2));
      classify_builtin_boundary(spec, tria);
    } else {
      read_user_mesh(spec, tria);
    }
    stats.cells = tria.n_active_cells();
    stats.mesh_seconds = seconds_since(t0);
  }

  void assemble() {
    const auto t0 = std::chrono::steady_clock::now();
    dofs.reinit(tria);
    dofs.distribute_dofs(fe);
    stats.dofs = dofs.n_dofs();
    VectorTools::interpolate_boundary_values(mapping, dofs, kFixed, Functions::ZeroFunction<3>(3),
                                             constraints);
    constraints.close();
    DynamicSparsityPattern dsp(dofs.n_dofs());
    DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
    pattern.copy_from(dsp);
    stiffness.reinit(pattern);
    rhs.reinit(dofs.n_dofs());
    u.reinit(dofs.n_dofs());
    chamber_load.reinit(dofs.n_dofs());

    const QGauss<3> quadrature(spec.degree + 1);
    const QGauss<2> face_quadrature(spec.degree + 1);
    FEValues<3> fv(mapping, fe, quadrature, update_gradients | update_JxW_values);
    FEFaceValues<3> ffv(
        mapping, fe, face_quadrature,
        update_values | update_normal_vectors | update_JxW_values | update_quadrature_points);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> ke(n, n);
    Vector<double> zero(n);
    std::vector<types::global_dof_index> local(n);
    std::vector<unsigned> component(n);
    for (unsigned i = 0; i < n; ++i) component[i] = fe.system_to_component_index(i).first;
    const SurfaceGrid g = spec.grid();
    std::vector<std::map<types::global_dof_index, double>> loads(g.size());
    area.assign(g.size(), 0.0);
    std::vector<Tensor<1, 3>> grads(n);
    for (const auto& cell : dofs.active_cell_iterators()) {
      const Material& mat =
          cell->material_id() == kRingMaterial ? spec.ring_material : spec.material;
      const double lambda = mat.lame_lambda();
      const double mu = mat.shear_modulus();
      ke = 0;
      fv.reinit(cell);
      // a(u, v) = ∫ λ div u div v + 2 μ ε(u) : ε(v) dV (docs/theory.md).
      for (unsigned q = 0; q < quadrature.size(); ++q) {
        const double jxw = fv.JxW(q);
        for (unsigned i = 0; i < n; ++i) grads[i] = fv.shape_grad(i, q);
        for (unsigned i = 0; i < n; ++i) {
          const unsigned ci = component[i];
          const Tensor<1, 3>& gi = grads[i];
          for (unsigned j = 0; j < n; ++j) {
            const unsigned cj = component[j];
            const Tensor<1, 3>& gj = grads[j];
            ke(i, j) += (gi[ci] * gj[cj] * lambda + gi[cj] * gj[ci] * mu +
                         (ci == cj ? (gi * gj) * mu : 0.0)) *
                        jxw;
          }
        }
      }
      cell->get_dof_indices(local);
      constraints.distribute_local_to_global(ke, local, stiffness);
      // Surface loads: a unit pressure is the traction −n (n the body's outward normal).
      for (const unsigned f : cell->face_indices()) {
        const auto face = cell->face(f);
        if (!face->at_boundary()) continue;
        const auto id = face->boundary_id();
        if (id != kLubricated && id != kChamber) continue;
        ffv.reinit(cell, f);
        std::map<types::global_dof_index, double>* patch = nullptr;
        double* patch_area = nullptr;
        if (id == kLubricated) {
          const Point<3> c = face->center(true);
          double theta = std::atan2(c[1], c[0]);
          if (theta < 0) theta += kTwoPi;
          const int k = std::clamp(static_cast<int>(theta / g.dtheta()), 0, g.n_theta - 1);
          const int l = std::clamp(static_cast<int>(c[2] / g.ds()), 0, g.n_axial - 1);
          patch = &loads[k + g.n_theta * l];
          patch_area = &area[k + g.n_theta * l];
        }
        for (unsigned q = 0; q < face_quadrature.size(); ++q) {
          const Tensor<1, 3> normal = ffv.normal_vector(q);
          const double jxw = ffv.JxW(q);
          if (patch_area != nullptr) *patch_area += jxw;
          for (unsigned i = 0; i < n; ++i) {
            const double v = ffv.shape_value(i, q) * (-normal[component[i]]) * jxw;
            if (v == 0.0) continue;
            if (patch != nullptr) {
              (*patch)[local[i]] += v;
            } else {
              chamber_load(local[i]) += v;
            }
          }
        }
      }
    }
    patch_loads.assign(g.size(), {});
    for (int p = 0; p < g.size(); ++p) {
      if (area[p] <= 0) {
        throw InputError(fmt::format(
            "elastic: the {}'s patch ({}, {}) of the {} × {} surface grid holds no face of the "
            "solid mesh (the mesh is coarser than the grid)",
            spec.name(), p % g.n_theta, p / g.n_theta, g.n_theta, g.n_axial));
      }
      patch_loads[p].assign(loads[p].begin(), loads[p].end());
    }
    constraints.set_zero(chamber_load);
    stats.assembly_seconds = seconds_since(t0);

    const auto t1 = std::chrono::steady_clock::now();
    const auto nd = static_cast<Eigen::Index>(dofs.n_dofs());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(stiffness.n_nonzero_elements() / 2 + nd);
    for (types::global_dof_index row = 0; row < dofs.n_dofs(); ++row) {
      for (auto it = stiffness.begin(row); it != stiffness.end(row); ++it) {
        if (it->column() >= row) {
          entries.emplace_back(static_cast<Eigen::Index>(it->column()),
                               static_cast<Eigen::Index>(row), it->value());
        }
      }
    }
    Eigen::SparseMatrix<double> lower(nd, nd);
    lower.setFromTriplets(entries.begin(), entries.end());
    entries = {};
    stiffness.clear();
    cholesky.compute(lower);
    if (cholesky.info() != Eigen::Success) {
      throw SolverError(fmt::format(
          "elastic {} model: the stiffness matrix is not positive definite (CHOLMOD); is "
          "every rigid motion held?",
          spec.name()));
    }
    rhs_e.resize(nd);
    u_e.resize(nd);
    stats.factorisation_seconds = seconds_since(t1);
  }

  // u = K⁻¹ rhs (rhs zeroed on the held dofs first).
  void solve() {
    constraints.set_zero(rhs);
    std::copy(rhs.begin(), rhs.end(), rhs_e.data());
    u_e = cholesky.solve(rhs_e);
    std::copy(u_e.data(), u_e.data() + u_e.size(), u.begin());
    constraints.distribute(u);
  }

  void load_patch(int p, double scale) {
    for (const auto& [dof, v] : patch_loads[p]) rhs(dof) += scale * v;
  }

  // δ_P = (1/A_P) b_P · u for every patch.
  void observe(double* delta, std::ptrdiff_t stride) const {
    for (std::size_t p = 0; p < patch_loads.size(); ++p) {
      double acc = 0;
      for (const auto& [dof, v] : patch_loads[p]) acc += v * u(dof);
      delta[static_cast<std::ptrdiff_t>(p) * stride] = acc / area[p];
    }
  }

  void load_field(std::span<const double> patch_pressure, double chamber_pressure) {
    if (patch_pressure.size() != patch_loads.size()) {
      throw SolverError(fmt::format("elastic: {} patch pressures for {} patches",
                                    patch_pressure.size(), patch_loads.size()));
    }
    rhs = 0;
    for (std::size_t p = 0; p < patch_loads.size(); ++p) {
      load_patch(static_cast<int>(p), patch_pressure[p]);
    }
    if (chamber_pressure != 0) rhs.add(chamber_pressure, chamber_load);
  }
};

SolidModel::SolidModel(const BodySpec& spec) {
  validate(spec);
  try {
    impl_ = std::make_unique<Impl>(spec);
    impl_->mesh();
    impl_->assemble();
  } catch (const InputError&) {
    throw;
  } catch (const SolverError&) {
    throw;
  } catch (const std::exception& e) {
    throw SolverError(fmt::format("elastic {} model (deal.II): {}", spec.name(), e.what()));
  }
}

SolidModel::~SolidModel() = default;

const SolidStats& SolidModel::stats() const { return impl_->stats; }
const BodySpec& SolidModel::spec() const { return impl_->spec; }
const std::vector<double>& SolidModel::patch_areas() const { return impl_->area; }

OperatorData SolidModel::build_operator(bool dense, const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  const SurfaceGrid g = m.spec.grid();
  const int n = g.size();
  OperatorData d;
  d.grid = g;
  d.form = (dense || !m.spec.axisymmetric()) ? OperatorForm::kDense : OperatorForm::kCirculant;
  d.patch_area = m.area;
  d.cells = m.stats.cells;
  d.dofs = m.stats.dofs;
  d.description = canonical_description(m.spec);
  const int columns = d.form == OperatorForm::kDense ? n : g.n_axial;
  try {
    if (d.form == OperatorForm::kDense) {
      d.coefficients.assign(static_cast<std::size_t>(n) * n, 0.0);
      for (int col = 0; col < n; ++col) {
        m.rhs = 0;
        m.load_patch(col, 1.0);
        m.solve();
        m.observe(&d.coefficients[col], n);
        if (progress) progress(col + 1, columns + 1);
      }
    } else {
      // Column j: patch (0, j); its response at patch (k, l) is c[(l na + j) nt + k].
      const int nt = g.n_theta;
      const int na = g.n_axial;
      d.coefficients.assign(static_cast<std::size_t>(na) * na * nt, 0.0);
      std::vector<double> delta(n);
      for (int j = 0; j < na; ++j) {
        m.rhs = 0;
        m.load_patch(nt * j, 1.0);
        m.solve();
        m.observe(delta.data(), 1);
        for (int l = 0; l < na; ++l) {
          std::copy_n(delta.begin() + static_cast<std::ptrdiff_t>(l) * nt, nt,
                      d.coefficients.begin() + (static_cast<std::ptrdiff_t>(l) * na + j) * nt);
        }
        if (progress) progress(j + 1, columns + 1);
      }
    }
    d.chamber_response.assign(n, 0.0);
    if (m.chamber_load.l2_norm() > 0) {
      m.rhs = m.chamber_load;
      m.solve();
      m.observe(d.chamber_response.data(), 1);
    }
    if (progress) progress(columns + 1, columns + 1);
  } catch (const std::exception& e) {
    throw SolverError(fmt::format("elastic {} operator (deal.II): {}", m.spec.name(), e.what()));
  }
  d.build_seconds = m.stats.mesh_seconds + m.stats.assembly_seconds +
                    m.stats.factorisation_seconds + seconds_since(t0);
  return d;
}

std::vector<double> SolidModel::surface_displacement(std::span<const double> patch_pressure,
                                                     double chamber_pressure) {
  Impl& m = *impl_;
  m.load_field(patch_pressure, chamber_pressure);
  m.solve();
  std::vector<double> delta(m.patch_loads.size());
  m.observe(delta.data(), 1);
  return delta;
}

void SolidModel::write_vtu(const std::string& path, std::span<const double> patch_pressure,
                           double chamber_pressure) {
  Impl& m = *impl_;
  m.load_field(patch_pressure, chamber_pressure);
  m.solve();
  try {
    DataOut<3> out;
    out.attach_dof_handler(m.dofs);
    const std::vector<std::string> names(3, "displacement");
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds(
        3, DataComponentInterpretation::component_is_part_of_vector);
    out.add_data_vector(m.u, names, DataOut<3>::type_dof_data, kinds);
    const RadialDisplacement radial;
    out.add_data_vector(m.u, radial);
    Vector<float> material(m.tria.n_active_cells());
    for (const auto& cell : m.tria.active_cell_iterators()) {
      material(cell->active_cell_index()) = static_cast<float>(cell->material_id());
    }
    out.add_data_vector(material, "material", DataOut<3>::type_cell_data);
    out.build_patches(m.mapping, static_cast<unsigned>(m.spec.degree), DataOut<3>::curved_boundary);
    std::ofstream file(path);
    out.write_vtu(file);
    file.flush();
    if (!file) throw InputError(fmt::format("elastic: cannot write '{}'", path));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw SolverError(fmt::format("elastic VTU output (deal.II): {}", e.what()));
  }
}

}  // namespace pg::elastic
