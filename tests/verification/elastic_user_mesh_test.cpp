// A user's solid mesh (docs/verification.md): the bushing meshed by gmsh (its C++ API, the
// library Debian's deal.II reads .msh files with) as hexahedra in millimetres, with physical
// tags on the bore and on the held outer surface, read through elastic.bushing_mesh's path
// into the same SolidModel. Its operator (dense, one solve per patch) must match the built-in
// bushing's within discretisation error: the difference falls under refinement of both.
#include <gtest/gtest.h>
#include <unistd.h>

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "elastic/influence_operator.hpp"
#include "elastic/solid_model.hpp"

namespace {

namespace fs = std::filesystem;
using pg::elastic::BodyKind;
using pg::elastic::BodySpec;
using pg::elastic::OperatorData;
using pg::elastic::OperatorForm;
using pg::elastic::SolidModel;

constexpr double kA = 8.0;   // mm
constexpr double kB = 11.0;  // mm
constexpr double kL = 16.0;  // mm

// A tube a ≤ r ≤ b, 0 ≤ z ≤ L in mm: four transfinite quarter-annuli of `around` × `radial`
// quads extruded in `axial` layers into hexahedra. Tags: 1 bore, 2 outer surface, 3 ends.
void write_gmsh_bushing(const fs::path& file, int around, int radial, int axial) {
  namespace geo = gmsh::model::geo;
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::model::add("bushing");
  const int centre = geo::addPoint(0, 0, 0);
  std::vector<int> inner(4);
  std::vector<int> outer(4);
  for (int q = 0; q < 4; ++q) {
    const double t = q * std::numbers::pi / 2;
    inner[q] = geo::addPoint(kA * std::cos(t), kA * std::sin(t), 0);
    outer[q] = geo::addPoint(kB * std::cos(t), kB * std::sin(t), 0);
  }
  std::vector<int> radial_lines(4);
  for (int q = 0; q < 4; ++q) radial_lines[q] = geo::addLine(inner[q], outer[q]);
  gmsh::vectorpair quarters;
  for (int q = 0; q < 4; ++q) {
    const int ai = geo::addCircleArc(inner[q], centre, inner[(q + 1) % 4]);
    const int ao = geo::addCircleArc(outer[q], centre, outer[(q + 1) % 4]);
    const int loop = geo::addCurveLoop({radial_lines[q], ao, -radial_lines[(q + 1) % 4], -ai});
    const int s = geo::addPlaneSurface({loop});
    geo::mesh::setTransfiniteCurve(ai, around / 4 + 1);
    geo::mesh::setTransfiniteCurve(ao, around / 4 + 1);
    geo::mesh::setTransfiniteSurface(s);
    geo::mesh::setRecombine(2, s);
    quarters.emplace_back(2, s);
  }
  for (int q = 0; q < 4; ++q) geo::mesh::setTransfiniteCurve(radial_lines[q], radial + 1);
  gmsh::vectorpair extruded;
  geo::extrude(quarters, 0, 0, kL, extruded, {axial}, {}, true);
  geo::synchronize();
  std::vector<int> bore;
  std::vector<int> held;
  std::vector<int> ends;
  std::vector<int> volumes;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
    const double r = std::max({std::abs(x0), std::abs(x1), std::abs(y0), std::abs(y1)});
    if (std::abs(z1 - z0) < 1e-9) {
      ends.push_back(tag);
    } else if (x1 - x0 < 1e-9 || y1 - y0 < 1e-9) {
      continue;  // a radial plane between two quarters: inside the body
    } else if (std::abs(r - kA) < 0.5) {
      bore.push_back(tag);
    } else {
      held.push_back(tag);
    }
  }
  gmsh::vectorpair vols;
  gmsh::model::getEntities(vols, 3);
  for (const auto& v : vols) volumes.push_back(v.second);
  gmsh::model::addPhysicalGroup(2, bore, 1);
  gmsh::model::addPhysicalGroup(2, held, 2);
  gmsh::model::addPhysicalGroup(2, ends, 3);
  gmsh::model::addPhysicalGroup(3, volumes, 4);
  gmsh::model::mesh::generate(3);
  gmsh::write(file.string());
  gmsh::finalize();
}

BodySpec builtin(int around, int axial, int radial) {
  BodySpec b;
  b.kind = BodyKind::kBushing;
  b.surface_radius = kA * 1e-3;
  b.outer_radius = kB * 1e-3;
  b.length = kL * 1e-3;
  b.material = {100e9, 0.34};
  b.grid_theta = 8;
  b.grid_axial = 4;
  b.cells_per_patch_theta = around / 8;
  b.cells_per_patch_axial = axial / 4;
  b.radial_cells = radial;
  return b;
}

BodySpec from_mesh(const fs::path& file, int around, int axial, int radial) {
  BodySpec b = builtin(around, axial, radial);
  b.user_mesh.path = file.string();
  b.user_mesh.lubricated_tag = 1;
  b.user_mesh.fixed_tag = 2;
  b.user_mesh.length_scale = 1e-3;  // the file is in millimetres
  return b;
}

double relative_difference(const OperatorData& a, const OperatorData& b) {
  const std::vector<double> da = a.dense();
  const std::vector<double> db = b.dense();
  double worst = 0;
  for (std::size_t i = 0; i < da.size(); ++i) worst = std::max(worst, std::abs(da[i] - db[i]));
  return worst / b.largest_coefficient();
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".msh");
}

}  // namespace

TEST(ElasticUserMesh, GmshBushingMatchesTheBuiltInOneWithinDiscretisation) {
  // The user mesh is read with a Q1 mapping (its faces are flat: the gmsh file holds only
  // vertices), the built-in one has the exact circles; both carry Q2 displacements. Their
  // operators differ by the faceting of the bore (chord error (1 − cos(π/n)) of the radius)
  // and the meshes' errors, all second order: doubling every count (16 → 32 cells around,
  // 4 → 8 along, 1 → 2 through the wall) must cut the largest difference at least by 3
  // (observed 4.3: 0.91 % → 0.21 % of the largest coefficient; 0.05 % at 64 around), and the
  // finer one is below 0.5 %.
  std::vector<double> diffs;
  for (const int f : {1, 2}) {
    const int around = 16 * f;
    const int axial = 4 * f;
    const int radial = f;
    const fs::path file = temp_file("pg_gmsh_bushing_" + std::to_string(f));
    write_gmsh_bushing(file, around, radial, axial);
    SolidModel user(from_mesh(file, around, axial, radial));
    SolidModel ref(builtin(around, axial, radial));
    const OperatorData du = user.build_operator(true);
    ASSERT_EQ(du.form, OperatorForm::kDense);
    EXPECT_EQ(du.cells, static_cast<std::size_t>(around * axial * radial));
    diffs.push_back(relative_difference(du, ref.build_operator(true)));
    fs::remove(file);
  }
  RecordProperty("difference_coarse", std::to_string(diffs[0]));
  RecordProperty("difference_fine", std::to_string(diffs[1]));
  EXPECT_GT(diffs[0] / diffs[1], 3.0) << diffs[0] << " " << diffs[1];
  EXPECT_LT(diffs[1], 0.005);
}

TEST(ElasticUserMesh, DeclaredCirculantOfASymmetricMeshEqualsItsDenseOperator) {
  // gmsh spaces the transfinite arcs' nodes evenly in angle, so this mesh is symmetric under
  // a rotation by one patch and the declared circulant form equals the dense one.
  const fs::path file = temp_file("pg_gmsh_bushing_sym");
  write_gmsh_bushing(file, 32, 2, 8);
  BodySpec spec = from_mesh(file, 32, 8, 2);
  spec.user_mesh.axisymmetric = true;
  SolidModel model(spec);
  const OperatorData circ = model.build_operator(false);
  ASSERT_EQ(circ.form, OperatorForm::kCirculant);
  // The node coordinates are gmsh's (cos and sin of each angle): symmetric to about 1e-15 of
  // the radius, so the operators agree to 1e-9 of the largest coefficient.
  EXPECT_LT(relative_difference(circ, model.build_operator(true)), 1e-9);
  fs::remove(file);
}

TEST(ElasticUserMesh, BadMeshesAreRefusedWithTheReason) {
  const fs::path file = temp_file("pg_gmsh_bushing_bad");
  write_gmsh_bushing(file, 16, 1, 4);
  BodySpec wrong_tag = from_mesh(file, 16, 4, 1);
  wrong_tag.user_mesh.fixed_tag = 7;
  try {
    SolidModel m(wrong_tag);
    FAIL() << "no error";
  } catch (const pg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tagged 7"), std::string::npos) << e.what();
  }
  BodySpec wrong_unit = from_mesh(file, 16, 4, 1);
  wrong_unit.user_mesh.length_scale = 1.0;  // read as metres: the bore is 8 m, not 8 mm
  try {
    SolidModel m(wrong_unit);
    FAIL() << "no error";
  } catch (const pg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("off the bore"), std::string::npos) << e.what();
  }
  fs::remove(file);
  BodySpec missing = from_mesh(file, 16, 4, 1);
  EXPECT_THROW(SolidModel{missing}, pg::InputError);
  const fs::path text =
      fs::temp_directory_path() / ("pg_not_a_mesh_" + std::to_string(::getpid()) + ".msh");
  {
    std::FILE* f = std::fopen(text.c_str(), "w");
    std::fputs("this is not a mesh\n", f);
    std::fclose(f);
  }
  EXPECT_THROW(SolidModel{from_mesh(text, 16, 4, 1)}, pg::InputError);
  fs::remove(text);
}
