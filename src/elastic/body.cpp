#include "elastic/body.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

double SurfaceGrid::dtheta() const { return 2.0 * std::numbers::pi / n_theta; }

namespace {

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("elastic: cannot read the solid mesh '{}'", path));
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  return fmt::format("{:016x} ({} bytes)", fnv1a64(bytes.data(), bytes.size()), bytes.size());
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("elastic " + what);
}

}  // namespace

std::string canonical_description(const BodySpec& b) {
  std::string s;
  s += fmt::format("body = {}\n", b.name());
  s += fmt::format("surface_radius = {:.17g}\n", b.surface_radius);
  s += fmt::format("outer_radius = {:.17g}\n", b.kind == BodyKind::kBushing ? b.outer_radius : 0);
  s += fmt::format("inner_radius = {:.17g}\n", b.kind == BodyKind::kPiston ? b.inner_radius : 0);
  s += fmt::format("length = {:.17g}\n", b.length);
  s += fmt::format("E = {:.17g}\nnu = {:.17g}\n", b.material.youngs_modulus,
                   b.material.poisson_ratio);
  if (b.kind == BodyKind::kBushing && b.support == BushingSupport::kBlockRing) {
    s += fmt::format("support = block_ring\nring_outer_radius = {:.17g}\n", b.ring_outer_radius);
    s += fmt::format("ring_E = {:.17g}\nring_nu = {:.17g}\n", b.ring_material.youngs_modulus,
                     b.ring_material.poisson_ratio);
  } else if (b.kind == BodyKind::kBushing) {
    s += "support = rigid_outer\n";
  }
  s += fmt::format("grid = {} x {}\n", b.grid_theta, b.grid_axial);
  s += fmt::format("degree = {}\n", b.degree);
  if (b.user_mesh.path.empty()) {
    s += fmt::format("cells_per_patch = {} x {}\nradial_cells = {}\n", b.cells_per_patch_theta,
                     b.cells_per_patch_axial, b.radial_cells);
  } else {
    s += fmt::format("mesh = {}\nmesh_digest = {}\n", b.user_mesh.path,
                     file_digest(b.user_mesh.path));
    s += fmt::format("mesh_tags = {} {}\nmesh_scale = {:.17g}\naxisymmetric = {}\n",
                     b.user_mesh.lubricated_tag, b.user_mesh.fixed_tag, b.user_mesh.length_scale,
                     b.user_mesh.axisymmetric);
  }
  return s;
}

void validate(const BodySpec& b) {
  const std::string who = b.name();
  require(std::isfinite(b.surface_radius) && b.surface_radius > 0,
          who + ": the surface radius must be positive");
  require(std::isfinite(b.length) && b.length > 0, who + ": the length must be positive");
  require(b.material.youngs_modulus > 0, who + ": Young's modulus must be positive");
  require(b.material.poisson_ratio > 0 && b.material.poisson_ratio < 0.5,
          who + ": the Poisson ratio must be in (0, 0.5)");
  if (b.kind == BodyKind::kBushing) {
    require(b.outer_radius > b.surface_radius,
            fmt::format("bushing: the outer radius ({:.6g} mm) must exceed the bore radius "
                        "R_c ({:.6g} mm)",
                        b.outer_radius * 1e3, b.surface_radius * 1e3));
    if (b.support == BushingSupport::kBlockRing) {
      require(b.ring_outer_radius > b.outer_radius,
              fmt::format("bushing: the block ring's outer radius ({:.6g} mm) must exceed the "
                          "bushing's outer radius ({:.6g} mm)",
                          b.ring_outer_radius * 1e3, b.outer_radius * 1e3));
      require(b.ring_material.youngs_modulus > 0 && b.ring_material.poisson_ratio > 0 &&
                  b.ring_material.poisson_ratio < 0.5,
              "bushing: the block ring's material needs E > 0 and ν in (0, 0.5)");
    }
  } else {
    require(b.inner_radius >= 0 && b.inner_radius < b.surface_radius,
            fmt::format("piston: the bore of a hollow piston ({:.6g} mm) must be below its "
                        "radius ({:.6g} mm)",
                        b.inner_radius * 1e3, b.surface_radius * 1e3));
  }
  require(b.grid_theta >= 4 && b.grid_axial >= 2,
          fmt::format("{}: the surface grid needs at least 4 × 2 patches (got {} × {})", who,
                      b.grid_theta, b.grid_axial));
  require(b.cells_per_patch_theta >= 1 && b.cells_per_patch_axial >= 1 && b.radial_cells >= 1,
          who + ": the solid mesh needs at least one cell per patch and through the wall");
  require(b.degree == 1 || b.degree == 2, who + ": the element degree must be 1 or 2");
  if (b.kind == BodyKind::kPiston && b.inner_radius == 0) {
    require(b.cells_per_patch_theta % 2 == 0,
            "piston: a solid piston's mesh needs an even number of cells per patch around "
            "(its core has one cell per two surface cells)");
  }
}

}  // namespace pg::elastic
