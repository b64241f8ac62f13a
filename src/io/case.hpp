// The immutable description of a run (docs/model.md §10 lists what the paper's case holds).
// Every value is SI. Built only by io::load_case(); never modified afterwards.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "tribology/contact.hpp"

namespace pg::io {

enum class MeshMethod { kSnapped, kMapped };
enum class Cavitation { kNone, kClip, kReynolds };
enum class DynamicsModel { kDynamic, kQuasistatic };
enum class ChamberModel { kProfile, kTable };
enum class ContactFriction { kVector, kComponentwise };

struct PistonSpec {
  double radius = 0;       // R_p [m]
  double length = 0;       // L_p [m]
  double head_to_com = 0;  // l_hc [m], head (ball centre) to centre of mass
  double mass = 0;         // m_p [kg]
  double inertia_x = 0;    // J_px about the COM [kg m^2]
  double inertia_y = 0;    // J_py about the COM [kg m^2]
  bool inertia_x_given = false;
  bool inertia_y_given = false;
};

struct BoreSpec {
  double clearance = 0;        // c = R_c − R_p [m]
  double cylinder_length = 0;  // L_cyl, guiding length of the bushing [m]
  // Block position: exactly one of the two is given (docs/model.md §2.1, §10).
  std::optional<double> min_overlap;     // L_min at ODC at the case's tilt [m]
  std::optional<double> block_position;  // z_case, case-side bushing edge [m]
};

struct PumpSpec {
  double pitch_radius = 0;   // R_pitch [m]
  double tilt = 0;           // swash-plate tilt γ [rad]
  double shaft_speed = 0;    // ω [rad/s]
  double block_inertia = 0;  // J_cz [kg m^2]
};

enum class ViscosityLawChoice { kConstant, kBarus, kRoelands };
enum class ShearLimitChoice { kNone, kLinear };

struct FluidSpec {
  double viscosity = 0;  // μ [Pa s]; μ0 of a pressure-dependent law
  ViscosityLawChoice viscosity_law = ViscosityLawChoice::kConstant;
  double pressure_viscosity_coefficient = 0;  // Barus α [1/Pa]
  double roelands_reference_pressure = 0;     // p_r [Pa]
  double roelands_index = 0;                  // Z [1]
  ShearLimitChoice shear_limit = ShearLimitChoice::kNone;
  double limiting_shear_stress = 0;  // τ_L0 [Pa]
  double limiting_shear_slope = 0;   // Λ [1]
};

struct SurfaceSpec {
  double piston_roughness = 0;  // σ_1 [m]
  double bore_roughness = 0;    // σ_2 [m]
  double peklenik = 1;          // γ_s
  double piston_youngs_modulus = 0;
  double piston_poisson = 0;
  double bore_youngs_modulus = 0;
  double bore_poisson = 0;
  double asperity_coefficient = 0;  // K of Greenwood–Tripp (dimensionless)
  double contact_modulus = 0;       // K·E' in use [Pa] (from materials unless given)
  bool contact_modulus_given = false;
  double friction_coefficient = 0;  // μ_f
  tribology::F52Form f52 = tribology::F52Form::kFit;
  ContactFriction contact_friction = ContactFriction::kVector;
};

/// A periodic chamber-pressure table (shaft angle [rad], gauge pressure [Pa]).
struct PressureTable {
  std::vector<double> shaft_angle;
  std::vector<double> pressure;
};

struct ChamberSpec {
  ChamberModel model = ChamberModel::kProfile;
  double low_pressure = 0;   // p_low [Pa]
  double high_pressure = 0;  // p_high [Pa]
  double rise_start = 0;     // [rad]
  double rise_end = 0;
  double fall_start = 0;
  double fall_end = 0;
  std::string table_path;  // as written in the case (relative to the case file)
  std::string table_resolved_path;
  PressureTable table;
};

struct FilmSpec {
  MeshMethod mesh = MeshMethod::kSnapped;
  int elements_circumferential = 0;
  int elements_axial = 0;
  Cavitation cavitation = Cavitation::kReynolds;
  double cavitation_pressure = 0;        // [Pa], gauge
  double thickness_floor = 0;            // h_floor / c
  double thickness_floor_roughness = 0;  // h_floor / σ (the larger of the two floors applies)
  double circumferential_grading = 0;    // g of the columns' thin-film clustering, [0, 1)
  double edge_grading = 0;               // β of the mapped rows' edge clustering, [0, 1)
};

struct DynamicsSpec {
  DynamicsModel model = DynamicsModel::kDynamic;
  double baumgarte_chi = 0;    // χ [1/s]
  double baumgarte_kappa = 0;  // κ [1/s]
  double relative_tolerance = 0;
  double absolute_tolerance = 0;       // of the positions, relative to their scale, see docs
  double rate_absolute_tolerance = 0;  // of the rates (dynamic model), relative to ω × scale
  double min_step = 0;                 // [s]
  double max_step = 0;                 // [rad] of shaft angle; 0: unbounded
  int max_order = 0;
  int max_restarts = 0;
  int creep_steps = 0;
  std::array<double, 3> gravity{};  // [m/s^2] in the world frame
};

enum class PeriodicStart { kCoarse, kConcentric };

/// How the revolution map is driven to its fixed point (docs/theory.md "Periodic orbits").
enum class PeriodicMethod { kAnderson, kIterate, kShooting };
/// How the converged orbit's Floquet multipliers are found: estimated from the solve's
/// secant pairs, from the monodromy matrix of the variational equations, or not at all.
enum class PeriodicStability { kEstimate, kFloquet, kNone };

struct PeriodicSpec {
  double tolerance = 0;  // ε
  int max_revolutions = 0;
  PeriodicStart start = PeriodicStart::kConcentric;
  int coarse_elements_circumferential = 0;  // the coarse start's mesh
  int coarse_elements_axial = 0;
  PeriodicMethod method = PeriodicMethod::kAnderson;
  PeriodicStability stability = PeriodicStability::kEstimate;
};

struct OutputSpec {
  double sample_interval = 0;           // [rad] of shaft angle
  std::vector<double> snapshot_angles;  // [rad]
};

enum class BushingSupportChoice { kRigidOuter, kBlockRing };
enum class UserMeshOperator { kDense, kCirculant };

/// The elastic solids (docs/model.md §13): the bushing and the piston, their supports,
/// solid meshes and surface grids. Materials are surfaces.*_youngs_modulus / *_poisson.
enum class ElasticModel { kRigid, kFiniteElement, kLocal };
enum class PistonRigidMotion { kRemoved, kKept };
// The coupled film solve's method (docs/theory.md, coupled solver).
enum class CoupledSolver { kAuto, kFullSystem };
// Whether ∂δ/∂t enters the film's ∂h/∂t in a run (docs/theory.md, transient deformation).
enum class DeformationRate { kIgnored, kTransient };

struct ElasticSpec {
  // The gap (docs/model.md §13): rigid bodies (the paper), the finite-element operators of the
  // bodies below, or a local (Winkler) compliance δ = k (p + p_c) at every film node.
  ElasticModel model = ElasticModel::kRigid;
  std::optional<double> bore_compliance;    // local k_b [m/Pa]; derived (Lamé) when absent
  std::optional<double> piston_compliance;  // local k_p [m/Pa]; derived when absent
  PistonRigidMotion piston_rigid_motion = PistonRigidMotion::kRemoved;
  double tolerance = 0;    // coupled-solve tolerance (relative)
  int max_iterations = 0;  // coupled-solve iteration limit
  CoupledSolver solver = CoupledSolver::kAuto;
  DeformationRate deformation_rate = DeformationRate::kIgnored;
  double deformation_step = 0;  // shortest backward-Euler step of it, as a shaft angle [rad]
  std::optional<double> bushing_outer_radius;  // b [m]; derived R_c + 3 mm when absent
  BushingSupportChoice bushing_support = BushingSupportChoice::kRigidOuter;
  std::optional<double> block_ring_outer_radius;  // [m]; derived b + 10 mm with a block ring
  double block_youngs_modulus = 0;                // [Pa]
  double block_poisson = 0;
  double piston_bore_radius = 0;  // [m], 0: a solid piston
  int grid_circumferential = 0;
  int grid_axial = 0;
  int cells_per_patch_circumferential = 0;
  int cells_per_patch_axial = 0;
  int bushing_radial_cells = 0;
  int piston_radial_cells = 0;
  std::string bushing_mesh;           // as written (relative to the case file); "" = built-in
  std::string bushing_mesh_resolved;  // absolute
  int bushing_mesh_lubricated_tag = 0;
  int bushing_mesh_fixed_tag = 0;
  double bushing_mesh_unit = 0;  // [m] per mesh coordinate unit
  UserMeshOperator bushing_mesh_operator = UserMeshOperator::kDense;
};

struct Case {
  std::string name;
  std::string description;
  std::string source_path;  // the case file it was read from
  PistonSpec piston;
  BoreSpec bore;
  PumpSpec pump;
  FluidSpec fluid;
  SurfaceSpec surfaces;
  ChamberSpec chamber;
  FilmSpec film;
  DynamicsSpec dynamics;
  PeriodicSpec periodic;
  OutputSpec output;
  ElasticSpec elastic;
};

}  // namespace pg::io
