// The gap for one piston pose: geometry → average Reynolds → loads (docs/model.md §2–6, §9).
// solve(model, workspace, state) is the one film evaluation; `pistongap film` and the pump
// simulation both call it. The model (film_model.hpp) is immutable and shared; the workspace
// holds everything a solve writes (mesh positions, element inputs, factorisations, the
// cavitated set that warm-starts the next solve, per-point caches, loads). A workspace is
// built for one model and used by one thread at a time.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "elastic/influence_operator.hpp"
#include "elastic/surface_transfer.hpp"
#include "fem/strip_fem.hpp"
#include "film/film_model.hpp"
#include "film/film_types.hpp"

namespace pg::film {

class FilmWorkspace {
 public:
  /// Preallocates every per-solve array and the band systems of the model's expected band
  /// heights: a solve allocates nothing unless the gap reaches a band height outside them.
  explicit FilmWorkspace(const FilmModel& model);

  const FilmLoads& loads() const { return loads_; }
  /// The state of the last completed solve.
  const FilmState& last_state() const { return last_state_; }
  /// Number of solves since construction.
  long solve_count() const { return solve_count_; }
  const fem::PeriodicStripFem& fem() const { return fem_; }
  /// Starts the next solve's cavitation active set from `other`'s last one (a workspace of
  /// the same model), e.g. for perturbed solves about another workspace's state.
  /// With a coupled film (FilmModel::coupled()) the deformation starts from `other`'s too.
  void warm_start_from(const FilmWorkspace& other);
  /// Verification: every full-system attempt of a coupled solve with the Fischer–Burmeister
  /// rows (by default the active-set rows first, docs/theory.md, coupled solver).
  void set_fischer_burmeister_everywhere(bool on) { fischer_everywhere_ = on; }
  /// Verification: the largest difference between the Newton step's ∂(K q − F)/∂δ · v by its
  /// per-triangle blocks and by the quadrature, relative to the largest entry of the latter,
  /// at the last coupled solve's assembly (v nodal [m]).
  double residual_derivative_block_error(const FilmModel& m, const FilmState& s,
                                         const Eigen::VectorXd& v);
  /// Verification: warm coupled solves start from the secant predictor (the default) or
  /// from the last converged deformation (docs/theory.md, coupled solver).
  void set_secant_predictor(bool on) { secant_predictor_ = on; }
  /// Coupled solves, their evaluations and the secant predictor's use since construction.
  CoupledCounts coupled_counts() const {
    return {coupled_solves_, coupled_iterations_, predictions_, predictions_failed_};
  }
  /// Full-system Newton since construction: LU factorisations of the Schur complement (the
  /// GMRES preconditioner) and GMRES iterations.
  long schur_factorizations() const { return fs_factorizations_; }
  long schur_gmres_iterations() const { return fs_gmres_iterations_; }
  /// A stop request asked once per iteration of a coupled solve (nullptr: none): when it
  /// answers a reason the solve throws pg::Interrupted with it, the last converged
  /// deformation kept for the next solve. The caller keeps it alive while it is set.
  void set_stop(const StopCheck* stop) { stop_ = stop; }
  /// The model this workspace was built for.
  const FilmModel& model() const { return *model_; }

  /// Transient deformation (FilmModel::transient_deformation(), docs/theory.md). Whether a
  /// deformation accepted at `time` would join the clock (none yet, or the newest at least a
  /// quarter of the lag older): the caller solves at the accepted state only then.
  bool wants_deformation(double time) const;
  /// The last solve, at `time`, was at an accepted state of the integrator: its deformation
  /// joins the clock if wants_deformation(time). Throws std::logic_error if the last solve
  /// was not a converged one at `time`. Allocation-free.
  void accept_deformation(double time);
  /// Forgets the clock: the next solves take the deformation as instant, until one is
  /// accepted (a run's start, a restart from a state without a past).
  void clear_deformation_clock();
  /// The reference the last solve stepped from, on its mesh (false, out.valid = false: it
  /// took the deformation as instant). `out` must come from make_deformation_reference().
  bool last_reference(DeformationReference& out) const;
  /// The reference a solve at s would step from, on the mesh placed for s, without solving
  /// (false, out.valid = false: it would take the deformation as instant): an output
  /// sample's, which the run evaluates only for the revolution it keeps (docs/theory.md,
  /// transient deformation). Places the mesh for s; the next solve places its own.
  bool reference_at(const FilmModel& m, const FilmState& s, DeformationReference& out);
  /// The clock with `r` as its only entry, used as it is by the following solves (none if
  /// r is not valid): the film at an output sample, re-solved as the run solved it.
  void pin_deformation_reference(const DeformationReference& r);
  /// A reference sized for this workspace (invalid), for last_reference().
  DeformationReference make_deformation_reference() const;
  /// The clock as it is (a run's rollback to an output sample, sim::RevolutionMap), and put
  /// back without its entries later than `time` (the step that passed the sample). Between
  /// clocks of this workspace (the first copy sizes `out`): no allocation.
  void save_deformation_clock(DeformationClock& out) const { out = clock_; }
  void restore_deformation_clock(const DeformationClock& in, double time);
  /// A restart of the run at `time` from a new state (the periodic method's next start):
  /// the clock without its entries later than `time` goes on if its newest entry is at most
  /// two lags older (true); otherwise it is cleared (false: the caller starts it afresh).
  bool continue_deformation_clock(double time);
  /// 1/(t − t_ref) of the last coupled solve's backward-Euler step [1/s]; 0: instant.
  double deformation_rate_weight() const { return inv_dt_; }

 private:
  friend const FilmLoads& solve(const FilmModel&, FilmWorkspace&, const FilmState&);
  friend const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives(const FilmModel&,
                                                                                FilmWorkspace&);
  friend FilmFields fields(const FilmModel&, const FilmWorkspace&);

  // GMRES of the coupled solve's Newton step: Krylov dimension before a restart.
  static constexpr int kGmresRestart = 30;
  // GMRES of the full-system Newton's pressure step: iterations and relative tolerance
  // before the Schur complement is refactorised (docs/theory.md, coupled solver). 80: an
  // iteration costs about 1/100 of a refactorisation at 40 × 40 (40 until 2026-12-24, when
  // an iteration streamed the dense Ĝ and LU from memory).
  static constexpr int kFullGmresIterations = 80;
  static constexpr double kFullGmresTolerance = 1e-3;

  // One triangle of the active band and one of its quadrature points (docs/model.md §9).
  struct TriangleView {
    int t = 0;     // triangle index
    int kind = 0;  // 0 or 1 (fem::PeriodicStripFem::triangle_nodes)
    std::array<int, 3> nodes{};
    std::array<std::array<double, 3>, 2> grad{};  // ∂N_a/∂x, ∂N_a/∂y
    double w = 0;                                 // quadrature weight: area / 3
  };
  struct PointView {
    int q = 0;           // point within the triangle (barycentric bary_[q])
    std::size_t qi = 0;  // global point index, for the per-point workspace arrays
    double sin_t = 0, cos_t = 0, zeta = 0;
  };
  template <class OnTriangle, class OnPoint>
  void for_each_point(const FilmModel& m, OnTriangle&& on_triangle, OnPoint&& on_point) const;

  void check_model(const FilmModel& m) const;
  // The clock without its entries later than `time`.
  void drop_deformation_after(double time);
  // The nodal pressure of the last solve: P(q) with a pressure-dependent viscosity, the
  // FEM's solution itself otherwise.
  const Eigen::VectorXd& pressure() const {
    return model_->variable_viscosity() ? p_ : fem_.pressure();
  }
  const FilmLoads& solve(const FilmModel& m, const FilmState& s);
  void solve_reynolds(const FilmModel& m);
  // The coupled solve (docs/theory.md, coupled solver): damped Newton–Krylov on the
  // deformation.
  const FilmLoads& solve_coupled(const FilmModel& m, const FilmState& s);
  // What one coupled solve has done so far, over its attempts.
  struct CoupledProgress {
    int iterations = 0;            // Reynolds solves (evaluations)
    int continuation_steps = 0;    // states of the pose continuation tried
    double r_h = 0, r_f = 0;       // the last evaluation's residuals
    bool r_f_reynolds = false;     // r_f is the full system's Reynolds rows, not the load
    std::string reynolds_failure;  // why the last attempt's Reynolds solve failed, if it did
  };
  // A coupled solve's stop request (throws pg::Interrupted) and its Reynolds solve at the
  // current deformation (false, with the reason in progress, if it fails).
  void check_stop(const CoupledProgress& progress);
  // node_load_ = p + p_c(h) and contact_slope_ = ∂p_c/∂h at gap node n; returns the load.
  double nodal_contact(const FilmModel& m, int n, double p);
  bool reynolds_at_iterate(const FilmModel& m, const FilmState& s, CoupledProgress& progress);
  // The fraction of a Newton step on the deformation that the pressure's convexity near
  // the viscosity cap allows (coupled_solve.cpp).
  double piezoviscous_step_limit(const FilmModel& m, const FilmState& s,
                                 const Eigen::Ref<const Eigen::VectorXd>& step);
  // One damped Newton–Krylov attempt at s from delta_, the geometry placed for s.
  bool coupled_newton(const FilmModel& m, const FilmState& s, int budget, bool stall_exit,
                      CoupledProgress& progress);
  // Full-system Newton on (p, δ) at s from delta_, the geometry placed for s (docs/theory.md,
  // coupled solver): the attempt for the piezoviscous, Hertzian films where the iteration on
  // δ alone fails.
  bool coupled_full_newton(const FilmModel& m, const FilmState& s, int budget, bool fischer,
                           CoupledProgress& progress);
  // Its residuals at (fs_p_, delta_): Reynolds rows fs_r_ (÷ r_scale; cavitated rows
  // (p − p_cav)/p_ref) and deformation rows fs_e_ [c]; returns the merit |r|² + |e|².
  double full_residual(const FilmModel& m, const FilmState& s, double r_scale, double p_ref,
                       bool fischer);
  // Continuation in the pose from the last converged state (or the centred piston) to s.
  bool coupled_continuation(const FilmModel& m, const FilmState& s, CoupledProgress& progress);
  // Mesh, rigid film and the first iterate for a coupled solve at s.
  void coupled_place(const FilmModel& m, const FilmState& s);
  // Per geometry: the rigid nodal film, the gap rows in the bodies' axial coordinates and
  // the nodes' lumped areas.
  void coupled_geometry(const FilmModel& m, const FilmState& s);
  // The first iterate: the last solve's deformation on the new mesh, or none.
  void coupled_warm_start(const FilmModel& m);
  // Transient deformation: inv_dt_ and delta_ref_ (the clock's reference before s.time,
  // interpolated to the nodes placed for s); inv_dt_ = 0 with no such reference.
  void transient_reference(const FilmModel& m, const FilmState& s);
  void add_reference(const DeformationReference& r, double weight);
  void record_reference(double time, const Eigen::VectorXd& field, DeformationReference& r) const;
  // node_load_ (p + p_c) → response_bore_, response_piston_ over the gap's nodes.
  void elastic_response(const FilmModel& m, const FilmState& s);
  void remove_rigid_motion(std::span<double> patch_delta) const;
  void save_converged(const FilmState& s);
  void restore_converged();
  // ∂(K p − F)/∂δ at the last assembly and solve as one 3 × 3 block per triangle of the band
  // (the terms of residual_derivative()), and its product with v (nodal [m]): the many
  // products of one GMRES solve. Allocation-free.
  void prepare_residual_derivative(const FilmModel& m, const FilmState& s);
  void apply_residual_derivative(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  // ∂(K p − F)/∂δ · v (v nodal [m]) at the last assembly, by the quadrature itself: the
  // reference the blocks are verified against (residual_derivative_block_error).
  void residual_derivative(const FilmModel& m, const FilmState& s, const Eigen::VectorXd& v,
                           Eigen::VectorXd& out) const;
  // The bodies' displacement under a nodal load over the gap (load: all nodes), with
  // p_before / p_after beyond the gap's rows and p_DC on the chamber-side surfaces. Through
  // the state's patch buffers (those save_converged() keeps), or, with `scratch`, through
  // buffers of their own: a Jacobian product must not overwrite the iterate's.
  void compliance(const FilmModel& m, const Eigen::VectorXd& load, double p_before, double p_after,
                  double p_dc, Eigen::VectorXd& bore, Eigen::VectorXd& piston,
                  bool scratch = false);
  // The change of the FEM's unknown q at the fixed active set under a deformation step z
  // over the gap's nodes [clearances]: nk_v_ = c z (nodal [m]) and nk_dp_ = −K⁻¹ ∂R/∂δ
  // nk_v_, ∂R/∂δ from the blocks of prepare_residual_derivative().
  void step_reduced_pressure(const FilmModel& m, const Eigen::Ref<const Eigen::VectorXd>& z);
  // J z for the Newton step in clearance units (docs/theory.md): z − C(dp + p_c′ c z) / c,
  // ∂R/∂δ from the blocks of prepare_residual_derivative().
  void newton_operator(const FilmModel& m, const Eigen::VectorXd& z, Eigen::VectorXd& out);
  // GMRES(restart) for J z = b; returns its iterations.
  int gmres(const FilmModel& m, const Eigen::VectorXd& b, Eigen::VectorXd& z,
            double relative_tolerance);
  void place_rows(const FilmModel& m, const FilmState& s);
  // Columns graded towards the thin-film axis (film.circumferential_grading), and the
  // quadrature tables of the current columns.
  void place_columns(const FilmModel& m, const FilmState& s);
  void set_column_tables(const FilmModel& m);
  // same_geometry: only the velocities differ from the last solve (per-point caches valid).
  void assemble_inputs(const FilmModel& m, const FilmState& s, bool same_geometry);
  void compute_loads(const FilmModel& m, const FilmState& s, bool same_geometry);
  double edge_poiseuille_flux(const FilmModel& m, int row) const;
  void build_derivative_weights(const FilmModel& m);
  const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives(const FilmModel& m);
  FilmFields fields(const FilmModel& m) const;

  const FilmModel* model_;
  fem::PeriodicStripFem fem_;
  // Node columns θ_i (n_theta + 1 entries, θ_0 = 0, θ_n = 2π) and the quadrature tables
  // (3 interior points per triangle) of the current columns: uniform, or moved with the
  // piston when the columns are graded.
  std::vector<double> theta_;
  std::vector<double> col_x_;                         // R θ_i, handed to the strip
  std::vector<double> sin_q_, cos_q_;                 // [(i*2 + k)*3 + q]
  std::vector<double> edge_sin_, edge_cos_, edge_w_;  // edge quadrature around a row
  // Per quadrature point of the last geometry.
  std::vector<double> h_q_;        // true film thickness
  std::vector<double> phi_c_q_;    // contact factor φc
  std::vector<double> dphis_q_;    // (V_r1 − V_r2) Φs'(H)
  std::vector<double> shear_p_q_;  // Φfp h_f / 2: shear per unit pressure gradient
  std::vector<double> shear_v_q_;  // μ (Φf − φfs)/h_c: Couette shear per unit velocity
  std::vector<double> pc_q_;       // asperity pressure
  std::array<Eigen::VectorXd, kNumVelocities> dsource_;    // sensitivity right-hand sides
  std::array<Eigen::VectorXd, kNumVelocities> dpressure_;  // sensitivities of the pressure
  std::array<LoadDerivative, kNumVelocities> derivatives_{};
  // Per geometry, for velocity_derivatives(): nodal weights of the loads linear in p, and
  // integrals of the Couette shear and the asperity pressure (built lazily).
  enum LoadWeight : int {
    kWeightForceX = 0,
    kWeightForceY,
    kWeightMomentX,
    kWeightMomentY,
    kWeightFrictionX,
    kWeightFrictionY,
    kWeightFrictionAxial,
    kWeightFrictionMomentX,
    kWeightFrictionMomentY,
    kNumLoadWeights
  };
  std::array<Eigen::VectorXd, kNumLoadWeights> load_weight_;
  std::array<double, 5> shear_vx_moments_{};  // the shear's explicit v_p term, x and y
  std::array<double, 5> shear_vy_moments_{};
  std::array<double, 5> contact_moments_{};
  long geometry_count_ = 0;        // solves with a new geometry
  long derivative_geometry_ = -1;  // the geometry the weights were built for
  long derivative_solve_ = -1;     // and the solve (μ(p): they depend on the pressure)
  std::vector<char> clipped_;      // clip mode: node was clipped
  // μ(p) (docs/theory.md, reduced pressure): p = P(q) and dP/dq at every node of the last
  // solve, the FEM's unknown being q.
  Eigen::VectorXd p_, q_slope_;
  // Coupled film (unused with a rigid, constant-viscosity model): nodal fields over all
  // nodes, the gap's band in use.
  std::optional<elastic::InfluenceOperator> bushing_op_, piston_op_;
  std::optional<elastic::SurfaceTransfer> bushing_transfer_, piston_transfer_;
  Eigen::VectorXd delta_;                            // δ_bore + δ_piston in h [m]
  Eigen::VectorXd response_bore_, response_piston_;  // δ of the last pressure [m]
  Eigen::VectorXd h_rigid_node_, node_load_, node_area_;
  // Newton–Krylov: per-point derivatives (∂a_x/∂h, ∂a_y/∂h, ψ's c_h and c_g), the nodal
  // contact slope ∂p_c/∂h (≤ 0), and GMRES work.
  std::vector<double> dax_q_, day_q_, dpsi_h_q_, dpsi_g_q_;
  // prepare_residual_derivative(): per triangle of the band its nodes and its block
  // (row-major, rows the triangle's test functions), dr_count_ of them.
  std::vector<std::array<int, 3>> dr_nodes_;
  std::vector<std::array<double, 9>> dr_block_;
  Eigen::VectorXd contact_slope_;
  Eigen::VectorXd nk_v_, nk_dr_, nk_dp_, nk_load_, nk_bore_, nk_piston_, nk_step_, nk_w_, nk_b_,
      nk_u_, nk_r_, nk_dz_, nk_t_, nk_q_;
  Eigen::MatrixXd krylov_;      // basis, num_nodes × (restart + 1)
  Eigen::MatrixXd hessenberg_;  // (restart + 1) × restart
  Eigen::VectorXd givens_c_, givens_s_, gmres_g_;
  long krylov_iterations_ = 0;
  std::vector<double> node_sin_, node_cos_;  // per column
  std::vector<double> bore_patch_p_, bore_patch_d_, piston_patch_p_, piston_patch_d_;
  std::vector<double> scratch_bore_p_, scratch_bore_d_, scratch_piston_p_, scratch_piston_d_;
  std::vector<double> rows_bore_, rows_piston_;  // gap rows in body coordinates [m]
  std::vector<double> ring_cos_, ring_sin_;      // piston grid's patch columns
  bool coupled_warm_ = false;                    // the coupled fields hold a converged solve
  // Transient deformation (docs/theory.md): the clock, the reference deformation on the
  // current nodes [m] and the step's 1/(t − t_ref) [1/s] (0: the deformation is instant).
  DeformationClock clock_;
  Eigen::VectorXd delta_ref_;
  double inv_dt_ = 0.0;
  std::vector<int> ref_column_;            // add_reference(): each column's bracket in r's
  std::vector<double> ref_column_weight_;  // and its weight
  // A converged coupled solve: its deformation (nodal, and the bodies' patch fields), nodal
  // pressure, cavitated set and state.
  struct ConvergedFilm {
    Eigen::VectorXd delta, p;
    std::vector<double> bore_patch, piston_patch;
    std::vector<char> cavitation;
    FilmState state;
  };
  // The last converged solve: a failed solve restores it, so that the next one (the
  // integrator's retry) starts from there, not from the failed iterate or from δ = 0.
  ConvergedFilm converged_;
  // A ring of earlier converged solves at distinct states (docs/theory.md, coupled solver):
  // when the full system fails from the last converged film, it is tried from the nearest
  // of these. Preallocated.
  static constexpr int kHistory = 16;
  // The least distance (state_distance) of a new entry from the newest.
  static constexpr double kHistorySeparation = 1e-3;
  std::array<ConvergedFilm, kHistory> history_;
  int history_count_ = 0;
  int history_newest_ = -1;
  // The distance between two states for the history (docs/theory.md, coupled solver).
  double state_distance(const FilmModel& m, const FilmState& a, const FilmState& b) const;
  bool coupled_from_history(const FilmModel& m, const FilmState& s, CoupledProgress& pr);
  // The secant predictor of a warm coupled solve (docs/theory.md, coupled solver): the
  // bodies' patch deformation at s from the nearest history entries, linear in the state's
  // features; false (the patch buffers untouched) when fewer than two entries are near.
  bool predict_deformation(const FilmModel& m, const FilmState& s);
  static constexpr int kFeatures = 12;
  using Features = Eigen::Matrix<double, kFeatures, 1>;
  Features state_features(const FilmModel& m, const FilmState& a, double v_ref) const;
  // Newton on the deformation [c]: the iterate, its residual, the last accepted iterate and
  // the step from it.
  Eigen::VectorXd x_, f_, x_accepted_, step_;
  // Full-system Newton: the nodal pressure iterate [Pa], its residuals and step, the gap's
  // dense compliance Ĉ = C/c [c/Pa] (gap nodes × gap nodes) and the rows it was built for,
  // M⁻¹Ĝ, the Schur complement on the pressure and its LU (the GMRES preconditioner, kept
  // across solves), the Woodbury factors of the contact's stiffness, J_pp and J_px (sparse),
  // the contact nodes and GMRES storage. Sized for the whole strip at construction.
  Eigen::VectorXd fs_p_, fs_r_, fs_da_, fs_db_, fs_e_, fs_dp_, fs_dx_, fs_z_, fs_rhs_,
      fs_p_accepted_, fs_x_accepted_, fs_t1_, fs_t2_, fs_t3_, fs_gs_, fs_cs_, fs_sn_, fs_g_;
  Eigen::MatrixXd fs_c_, fs_y_, fs_schur_, fs_w_, fs_ws_, fs_u_, fs_krylov_, fs_hessenberg_;
  std::vector<double> fs_c_rows_, fs_c_theta_;
  int fs_c_lo_ = -1, fs_c_hi_ = -1;
  int dr_count_ = 0;                 // triangles in dr_nodes_ and dr_block_ (here for the padding)
  bool fischer_everywhere_ = false;  // set_fischer_burmeister_everywhere()
  Eigen::SparseMatrix<double, Eigen::RowMajor> fs_jpp_, fs_jpx_;
  std::vector<Eigen::Triplet<double>> fs_triplets_;
  std::vector<int> fs_contact_;
  // The LU of the Schur complement, the GMRES preconditioner, in single precision
  // (docs/theory.md, coupled solver): half the memory traffic of a GMRES iteration's
  // preconditioning. The operator, the residuals and the steps are double.
  Eigen::VectorXf fs_vf_, fs_of_;
  Eigen::PartialPivLU<Eigen::MatrixXf> fs_lu_;
  Eigen::PartialPivLU<Eigen::MatrixXd> fs_wlu_;
  Eigen::Index fs_lu_size_ = -1;
  long fs_factorizations_ = 0, fs_gmres_iterations_ = 0;
  long coupled_solves_ = 0;
  long coupled_iterations_ = 0;
  long predictions_ = 0, predictions_failed_ = 0;
  bool secant_predictor_ = true;
  FilmLoads loads_;
  FilmState last_state_;
  bool geometry_valid_ = false;  // the per-point caches hold last_state_'s geometry
  const StopCheck* stop_ = nullptr;
  long solve_count_ = 0;
};

/// Solves the film at `state` in `workspace` (built for `model`). Allocation-free (see
/// FilmWorkspace). Throws pg::SolverError on a failed solve and pg::InputError if an edge
/// lies outside the piston.
const FilmLoads& solve(const FilmModel& model, FilmWorkspace& workspace, const FilmState& state);

/// ∂(loads)/∂(velocity) at the workspace's last solve for ė_x, ė_y, θ̇_x, θ̇_y and v_p: the
/// Reynolds source is linear in them, so each column is one back-substitution with the last
/// factorisation (cavitated set held fixed; with `clip`, clipped nodes held fixed). Contact
/// friction's dependence on the sliding direction is included. Allocation-free.
const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives(const FilmModel& model,
                                                                       FilmWorkspace& workspace);

/// Nodal fields of the workspace's last solve (allocates; not for the time loop).
FilmFields fields(const FilmModel& model, const FilmWorkspace& workspace);

/// A model with one workspace, for callers that solve one film at a time (the `film`
/// command, tests, benchmarks).
class FilmSolver {
 public:
  explicit FilmSolver(const io::Case& c)
      : model_(std::make_shared<const FilmModel>(c)), workspace_(*model_) {}
  explicit FilmSolver(std::shared_ptr<const FilmModel> model)
      : model_(std::move(model)), workspace_(*model_) {}

  FilmState nominal_state(double shaft_angle) const { return model_->nominal_state(shaft_angle); }
  const FilmLoads& solve(const FilmState& state) { return film::solve(*model_, workspace_, state); }
  const FilmLoads& loads() const { return workspace_.loads(); }
  long solve_count() const { return workspace_.solve_count(); }
  const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives() {
    return film::velocity_derivatives(*model_, workspace_);
  }
  FilmFields fields() const { return film::fields(*model_, workspace_); }
  const fem::PeriodicStripFem& fem() const { return workspace_.fem(); }
  int mesh_rows() const { return model_->n_rows(); }
  const FilmModel& model() const { return *model_; }
  FilmWorkspace& workspace() { return workspace_; }

 private:
  std::shared_ptr<const FilmModel> model_;
  FilmWorkspace workspace_;
};

}  // namespace pg::film
