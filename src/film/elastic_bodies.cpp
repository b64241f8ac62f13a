#include "film/elastic_bodies.hpp"

namespace pg::film {

namespace {

void common(const io::Case& c, elastic::BodySpec& b) {
  const io::ElasticSpec& e = c.elastic;
  b.grid_theta = e.grid_circumferential;
  b.grid_axial = e.grid_axial;
  b.cells_per_patch_theta = e.cells_per_patch_circumferential;
  b.cells_per_patch_axial = e.cells_per_patch_axial;
  b.degree = 2;
}

}  // namespace

elastic::BodySpec bushing_body(const io::Case& c) {
  const io::ElasticSpec& e = c.elastic;
  elastic::BodySpec b;
  b.kind = elastic::BodyKind::kBushing;
  b.surface_radius = c.piston.radius + c.bore.clearance;
  b.outer_radius = e.bushing_outer_radius.value_or(b.surface_radius + 3e-3);
  b.length = c.bore.cylinder_length;
  b.material = {c.surfaces.bore_youngs_modulus, c.surfaces.bore_poisson};
  if (e.bushing_support == io::BushingSupportChoice::kBlockRing) {
    b.support = elastic::BushingSupport::kBlockRing;
    b.ring_outer_radius = e.block_ring_outer_radius.value_or(b.outer_radius + 10e-3);
    b.ring_material = {e.block_youngs_modulus, e.block_poisson};
  }
  common(c, b);
  b.radial_cells = e.bushing_radial_cells;
  if (!e.bushing_mesh.empty()) {
    b.user_mesh.path = e.bushing_mesh_resolved;
    b.user_mesh.lubricated_tag = e.bushing_mesh_lubricated_tag;
    b.user_mesh.fixed_tag = e.bushing_mesh_fixed_tag;
    b.user_mesh.length_scale = e.bushing_mesh_unit;
    b.user_mesh.axisymmetric = e.bushing_mesh_operator == io::UserMeshOperator::kCirculant;
  }
  return b;
}

elastic::BodySpec piston_body(const io::Case& c) {
  const io::ElasticSpec& e = c.elastic;
  elastic::BodySpec b;
  b.kind = elastic::BodyKind::kPiston;
  b.surface_radius = c.piston.radius;
  b.inner_radius = e.piston_bore_radius;
  b.length = c.piston.length;
  b.material = {c.surfaces.piston_youngs_modulus, c.surfaces.piston_poisson};
  common(c, b);
  b.radial_cells = e.piston_radial_cells;
  return b;
}

}  // namespace pg::film
