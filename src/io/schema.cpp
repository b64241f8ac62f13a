#include "io/schema.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace pg::io {

namespace u = units;

bool Range::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Range positive() { return {0.0, std::nullopt, true, false}; }
Range non_negative() { return {0.0, std::nullopt, false, false}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
Range left_open(double lo, double hi) { return {lo, hi, true, false}; }
Range right_open(double lo, double hi) { return {lo, hi, false, true}; }
Range any() { return {}; }

struct Spec {
  std::string key;
  Presence presence;
  std::string default_or_example;
  std::string doc;
};

Field base(Spec s, Kind kind) {
  Field f;
  f.key = std::move(s.key);
  f.kind = kind;
  f.presence = s.presence;
  if (s.presence == Presence::kDefaulted) f.default_toml = s.default_or_example;
  f.example = std::move(s.default_or_example);
  f.doc = std::move(s.doc);
  return f;
}

// Quantity stored in a double member.
template <typename Ref>
Field quantity(Spec s, u::Dimension d, std::string unit, Range range, Ref ref) {
  Field f = base(std::move(s), Kind::kQuantity);
  f.dimension = d;
  f.unit = std::move(unit);
  f.range = range;
  f.bind = [ref](Case& c, const Value& v) { ref(c) = v.number; };
  f.get = [ref](const Case& c) -> std::optional<Value> { return Value{.number = ref(c)}; };
  return f;
}

// Quantity stored in a std::optional<double> member (may be absent; then not written).
template <typename Ref>
Field optional_quantity(Spec s, u::Dimension d, std::string unit, Range range, Ref ref) {
  Field f = base(std::move(s), Kind::kQuantity);
  f.presence = Presence::kOptional;
  f.dimension = d;
  f.unit = std::move(unit);
  f.range = range;
  f.bind = [ref](Case& c, const Value& v) { ref(c) = v.number; };
  f.get = [ref](const Case& c) -> std::optional<Value> {
    if (!ref(c)) return std::nullopt;
    return Value{.number = *ref(c)};
  };
  return f;
}

// Dimensionless number stored in a double member.
template <typename Ref>
Field number(Spec s, Range range, Ref ref) {
  Field f = quantity(std::move(s), u::kDimensionless, "", range, ref);
  f.kind = Kind::kNumber;
  return f;
}

template <typename Ref>
Field integer(Spec s, Range range, Ref ref) {
  Field f = base(std::move(s), Kind::kInteger);
  f.range = range;
  f.bind = [ref](Case& c, const Value& v) { ref(c) = static_cast<int>(v.integer); };
  f.get = [ref](const Case& c) -> std::optional<Value> { return Value{.integer = ref(c)}; };
  return f;
}

// Enumerated choice; `choices` are in the order of the enum's values.
template <typename Ref>
Field choice(Spec s, const std::vector<std::string>& choices, Ref ref) {
  Field f = base(std::move(s), Kind::kChoice);
  f.choices = choices;
  f.bind = [ref, choices](Case& c, const Value& v) {
    const auto it = std::find(choices.begin(), choices.end(), v.text);
    using E = std::remove_reference_t<decltype(ref(c))>;
    ref(c) = static_cast<E>(it - choices.begin());
  };
  f.get = [ref, choices](const Case& c) -> std::optional<Value> {
    return Value{.text = choices[static_cast<std::size_t>(ref(c))]};
  };
  return f;
}

template <typename Ref>
Field text(Spec s, Kind kind, Ref ref) {
  Field f = base(std::move(s), kind);
  f.bind = [ref](Case& c, const Value& v) { ref(c) = v.text; };
  f.get = [ref](const Case& c) -> std::optional<Value> { return Value{.text = ref(c)}; };
  return f;
}

// Material fields are not written to the resolved case when K·E' was given directly, since
// the loader rejects the two together.
template <typename Ref>
Field material(Spec s, u::Dimension d, std::string unit, Range range, Ref ref) {
  Field f = quantity(std::move(s), d, std::move(unit), range, ref);
  f.get = [ref](const Case& c) -> std::optional<Value> {
    if (c.surfaces.contact_modulus_given) return std::nullopt;
    return Value{.number = ref(c)};
  };
  return f;
}

std::vector<Field> build_schema() {
  using P = Presence;
  std::vector<Field> f;

  // [case]
  f.push_back(text(
      Spec{"case.name", P::kDefaulted, "\"\"", "Short name of the case."}, Kind::kString,
      [](auto& c) -> auto& { return c.name; }));
  f.push_back(text(
      Spec{"case.description", P::kDefaulted, "\"\"", "Free text describing the case."},
      Kind::kString, [](auto& c) -> auto& { return c.description; }));

  // [piston]
  f.push_back(quantity(
      Spec{"piston.radius", P::kRequired, "\"8 mm\"", "Piston radius R_p (docs/model.md §1)."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.piston.radius; }));
  f.push_back(quantity(
      Spec{"piston.length", P::kRequired, "\"66 mm\"", "Piston length L_p (docs/model.md §1)."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.piston.length; }));
  f.push_back(quantity(
      Spec{"piston.head_to_com", P::kRequired, "\"33 mm\"",
           "Distance l_hc from the head (ball centre, swash-plate end) to the centre of mass; "
           "must lie inside the piston length (docs/model.md §1)."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.piston.head_to_com; }));
  f.push_back(quantity(
      Spec{"piston.mass", P::kRequired, "\"7.05e-2 kg\"", "Piston mass m_p (docs/model.md §8)."},
      u::kMass, "kg", positive(), [](auto& c) -> auto& { return c.piston.mass; }));
  {
    Field jx = quantity(
        Spec{"piston.inertia_x", P::kOptional, "\"2.67e-5 kg m^2\"",
             "Moment of inertia J_px about the COM, about x. Default: solid cylinder "
             "m (3 R_p² + L_p²)/12 (docs/model.md §8)."},
        u::kMomentOfInertia, "kg m^2", positive(),
        [](auto& c) -> auto& { return c.piston.inertia_x; });
    jx.presence = P::kOptional;
    jx.bind = [](Case& c, const Value& v) {
      c.piston.inertia_x = v.number;
      c.piston.inertia_x_given = true;
    };
    f.push_back(jx);
    Field jy = jx;
    jy.key = "piston.inertia_y";
    jy.doc =
        "Moment of inertia J_py about the COM, about y. Default: solid cylinder (docs/model.md "
        "§8).";
    jy.bind = [](Case& c, const Value& v) {
      c.piston.inertia_y = v.number;
      c.piston.inertia_y_given = true;
    };
    jy.get = [](const Case& c) -> std::optional<Value> {
      return Value{.number = c.piston.inertia_y};
    };
    f.push_back(jy);
  }

  // [bore]
  f.push_back(quantity(
      Spec{"bore.clearance", P::kRequired, "\"0.015 mm\"",
           "Radial clearance c = R_c − R_p (docs/model.md §2.2); must be below 5 % of the piston "
           "radius (the gap model is first order in c/R_p)."},
      u::kLength, "um", left_open(0.0, 1e-3), [](auto& c) -> auto& { return c.bore.clearance; }));
  f.push_back(quantity(
      Spec{"bore.cylinder_length", P::kRequired, "\"66 mm\"",
           "Guiding length L_cyl of the bore (the paper's cylinder, docs/model.md §2.1)."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.bore.cylinder_length; }));
  f.push_back(optional_quantity(
      Spec{"bore.min_overlap", P::kOptional, "\"30 mm\"",
           "Block position given as L_min, the piston/bore overlap at ODC with the piston end "
           "inside the bore, at this case's tilt (docs/model.md §2.1). Give this or "
           "bore.block_position, not both."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.bore.min_overlap; }));
  f.push_back(optional_quantity(
      Spec{
          "bore.block_position", P::kOptional, "\"27.498 mm\"",
          "Block position given as z_case, the axial coordinate of the bore's case-side edge "
          "in the world frame (docs/model.md §2.1); held fixed when the tilt changes. Give this or "
          "bore.min_overlap, not both."},
      u::kLength, "mm", any(), [](auto& c) -> auto& { return c.bore.block_position; }));

  // [pump]
  f.push_back(quantity(
      Spec{"pump.pitch_radius", P::kRequired, "\"40 mm\"",
           "Pitch radius R_pitch of the bores on the cylinder block (docs/model.md §1)."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.pump.pitch_radius; }));
  f.push_back(quantity(
      Spec{"pump.tilt", P::kRequired, "\"12 deg\"", "Swash-plate tilt angle γ (docs/model.md §1)."},
      u::kAngle, "deg", left_open(0.0, 30.0 * kDeg), [](auto& c) -> auto& { return c.pump.tilt; }));
  f.push_back(quantity(
      Spec{"pump.shaft_speed", P::kRequired, "\"1500 rpm\"",
           "Shaft speed ω, constant (docs/model.md §1)."},
      u::kAngularVelocity, "rpm", left_open(0.0, 2.0 * std::numbers::pi * 1000.0),
      [](auto& c) -> auto& { return c.pump.shaft_speed; }));
  f.push_back(quantity(
      Spec{"pump.block_inertia", P::kDefaulted, "\"0.01 kg m^2\"",
           "Polar moment of inertia J_cz of the cylinder block in the mass matrix (docs/model.md "
           "§8). "
           "The shaft angle is prescribed, so it only enters the shaft-torque reaction."},
      u::kMomentOfInertia, "kg m^2", positive(),
      [](auto& c) -> auto& { return c.pump.block_inertia; }));

  // [fluid]
  f.push_back(quantity(
      Spec{"fluid.viscosity", P::kRequired, "\"0.03 Pa s\"",
           "Dynamic viscosity μ, constant (docs/model.md §3)."},
      u::kViscosity, "Pa s", left_open(0.0, 100.0),
      [](auto& c) -> auto& { return c.fluid.viscosity; }));
  f.push_back(choice(
      Spec{"fluid.viscosity_law", P::kDefaulted, "\"constant\"",
           "μ(p) (docs/model.md §13): constant (the paper's), barus μ0 exp(α p) or roelands "
           "μ0 exp[(ln μ0 + 9.67)((1 + p/p_r)^Z − 1)], with μ0 = fluid.viscosity; held below "
           "1e4 μ0. The film is solved in the reduced pressure q = ∫ μ0/μ dp, in which the "
           "Reynolds equation is linear (docs/theory.md, reduced pressure)."},
      {"constant", "barus", "roelands"}, [](auto& c) -> auto& { return c.fluid.viscosity_law; }));
  f.push_back(quantity(
      Spec{"fluid.pressure_viscosity_coefficient", P::kDefaulted, "\"2e-8 1/Pa\"",
           "Barus pressure-viscosity coefficient α (fluid.viscosity_law = \"barus\"); about "
           "2e-8 1/Pa for a mineral hydraulic oil."},
      u::inverse(u::kPressure), "1/Pa", closed(0.0, 1e-6),
      [](auto& c) -> auto& { return c.fluid.pressure_viscosity_coefficient; }));
  f.push_back(quantity(
      Spec{"fluid.roelands_reference_pressure", P::kDefaulted, "\"1.96e8 Pa\"",
           "Roelands reference pressure p_r (fluid.viscosity_law = \"roelands\")."},
      u::kPressure, "Pa", positive(),
      [](auto& c) -> auto& { return c.fluid.roelands_reference_pressure; }));
  f.push_back(number(
      Spec{"fluid.roelands_index", P::kDefaulted, "0.6",
           "Roelands pressure-viscosity index Z (fluid.viscosity_law = \"roelands\"); 0.5–0.7 "
           "for mineral oils."},
      left_open(0.0, 1.5), [](auto& c) -> auto& { return c.fluid.roelands_index; }));
  f.push_back(choice(
      Spec{"fluid.shear_limit", P::kDefaulted, "\"none\"",
           "Limiting shear stress of the oil (docs/model.md §13, shear limit): none (the "
           "paper's: Newtonian shear at any stress) or linear, the viscous shear's magnitude at "
           "most τ_L0 + Λ p "
           "(Bair and Winer), so that a thin film at GPa pressures and μ at its cap "
           "carries a traction of about Λ p, not μ U/h. Friction, friction power and their "
           "moments only; the Reynolds flow is unchanged."},
      {"none", "linear"}, [](auto& c) -> auto& { return c.fluid.shear_limit; }));
  f.push_back(quantity(
      Spec{"fluid.limiting_shear_stress", P::kDefaulted, "\"2 MPa\"",
           "τ_L0, the limiting shear stress at zero pressure (fluid.shear_limit = \"linear\"); "
           "a representative value for a mineral oil, not fitted to this one: take it from "
           "traction measurements of the oil."},
      u::kPressure, "MPa", closed(0.0, 1e9),
      [](auto& c) -> auto& { return c.fluid.limiting_shear_stress; }));
  f.push_back(number(
      Spec{"fluid.limiting_shear_slope", P::kDefaulted, "0.075",
           "Λ = dτ_L/dp (fluid.shear_limit = \"linear\"); 0.03–0.1 for mineral oils in the "
           "EHL traction literature (a representative value, as fluid.limiting_shear_stress)."},
      closed(0.0, 1.0), [](auto& c) -> auto& { return c.fluid.limiting_shear_slope; }));

  // [surfaces]
  f.push_back(quantity(
      Spec{"surfaces.piston_roughness", P::kRequired, "\"0.165 um\"",
           "RMS roughness σ_1 of the piston (docs/model.md §3). 0 on both surfaces: smooth (all "
           "factors 1, no asperity contact)."},
      u::kLength, "um", closed(0.0, 1e-4),
      [](auto& c) -> auto& { return c.surfaces.piston_roughness; }));
  f.push_back(quantity(
      Spec{"surfaces.bore_roughness", P::kRequired, "\"0.815 um\"",
           "RMS roughness σ_2 of the bore (docs/model.md §3)."},
      u::kLength, "um", closed(0.0, 1e-4),
      [](auto& c) -> auto& { return c.surfaces.bore_roughness; }));
  f.push_back(number(
      Spec{"surfaces.peklenik", P::kDefaulted, "1",
           "Peklenik number γ_s of the roughness: one of 1/9, 1/6, 1/3, 1, 3, 6, 9 "
           "(give 0.1111 for 1/9; docs/model.md §4)."},
      positive(), [](auto& c) -> auto& { return c.surfaces.peklenik; }));
  f.push_back(material(
      Spec{"surfaces.piston_youngs_modulus", P::kDefaulted, "\"210 GPa\"",
           "Young's modulus E_1 of the piston (steel; docs/model.md §5)."},
      u::kPressure, "GPa", positive(),
      [](auto& c) -> auto& { return c.surfaces.piston_youngs_modulus; }));
  f.push_back(material(
      Spec{"surfaces.piston_poisson", P::kDefaulted, "0.3",
           "Poisson ratio ν_1 of the piston (docs/model.md §5)."},
      u::kDimensionless, "", right_open(0.0, 0.5),
      [](auto& c) -> auto& { return c.surfaces.piston_poisson; }));
  f.back().kind = Kind::kNumber;
  f.push_back(material(
      Spec{"surfaces.bore_youngs_modulus", P::kDefaulted, "\"100 GPa\"",
           "Young's modulus E_2 of the bore (brass bushing; docs/model.md §5)."},
      u::kPressure, "GPa", positive(),
      [](auto& c) -> auto& { return c.surfaces.bore_youngs_modulus; }));
  f.push_back(material(
      Spec{"surfaces.bore_poisson", P::kDefaulted, "0.34",
           "Poisson ratio ν_2 of the bore (docs/model.md §5)."},
      u::kDimensionless, "", right_open(0.0, 0.5),
      [](auto& c) -> auto& { return c.surfaces.bore_poisson; }));
  f.back().kind = Kind::kNumber;
  f.push_back(material(
      Spec{"surfaces.asperity_coefficient", P::kDefaulted, "1.198e-4",
           "Greenwood–Tripp coefficient K, dimensionless (docs/model.md §5)."},
      u::kDimensionless, "", positive(),
      [](auto& c) -> auto& { return c.surfaces.asperity_coefficient; }));
  f.back().kind = Kind::kNumber;
  {
    Field ke = quantity(
        Spec{"surfaces.contact_modulus", P::kOptional, "\"18 MPa\"",
             "K·E' of the contact law given directly (docs/model.md §5). When given, the materials "
             "and surfaces.asperity_coefficient must not be."},
        u::kPressure, "MPa", positive(),
        [](auto& c) -> auto& { return c.surfaces.contact_modulus; });
    ke.presence = P::kOptional;
    ke.bind = [](Case& c, const Value& v) {
      c.surfaces.contact_modulus = v.number;
      c.surfaces.contact_modulus_given = true;
    };
    ke.get = [](const Case& c) -> std::optional<Value> {
      if (!c.surfaces.contact_modulus_given) return std::nullopt;
      return Value{.number = c.surfaces.contact_modulus};
    };
    f.push_back(ke);
  }
  f.push_back(number(
      Spec{"surfaces.friction_coefficient", P::kDefaulted, "0.13",
           "Asperity (Coulomb) friction coefficient μ_f (docs/model.md §5)."},
      closed(0.0, 2.0), [](auto& c) -> auto& { return c.surfaces.friction_coefficient; }));
  f.push_back(choice(
      Spec{"surfaces.f52", P::kDefaulted, "\"fit\"",
           "F_5/2 of the contact law: the paper's fit, or the exact integral "
           "(docs/model.md §5)."},
      {"fit", "exact"}, [](auto& c) -> auto& { return c.surfaces.f52; }));
  f.push_back(choice(
      Spec{"surfaces.contact_friction", P::kDefaulted, "\"vector\"",
           "Direction of asperity friction: opposing the sliding velocity "
           "(vector), or the paper's per-component form (componentwise; docs/model.md §5)."},
      {"vector", "componentwise"}, [](auto& c) -> auto& { return c.surfaces.contact_friction; }));

  // [chamber]
  f.push_back(choice(
      Spec{"chamber.model", P::kDefaulted, "\"profile\"",
           "Displacement-chamber pressure p_DC(φ): smooth profile or periodic CSV "
           "table (docs/model.md §7)."},
      {"profile", "table"}, [](auto& c) -> auto& { return c.chamber.model; }));
  f.push_back(quantity(
      Spec{"chamber.low_pressure", P::kDefaulted, "\"0.1 MPa\"",
           "Suction pressure p_low of the profile (gauge)."},
      u::kPressure, "MPa", closed(-1e5, 1e9),
      [](auto& c) -> auto& { return c.chamber.low_pressure; }));
  f.push_back(quantity(
      Spec{"chamber.high_pressure", P::kDefaulted, "\"16 MPa\"",
           "Delivery pressure p_high of the profile (gauge)."},
      u::kPressure, "MPa", closed(-1e5, 1e9),
      [](auto& c) -> auto& { return c.chamber.high_pressure; }));
  f.push_back(quantity(
      Spec{"chamber.rise_start", P::kDefaulted, "\"0 deg\"",
           "Shaft angle where the half-cosine rise from p_low to p_high starts."},
      u::kAngle, "deg", closed(-180.0 * kDeg, 360.0 * kDeg),
      [](auto& c) -> auto& { return c.chamber.rise_start; }));
  f.push_back(quantity(
      Spec{"chamber.rise_end", P::kDefaulted, "\"10 deg\"",
           "Shaft angle where the rise ends (p = p_high)."},
      u::kAngle, "deg", closed(-180.0 * kDeg, 360.0 * kDeg),
      [](auto& c) -> auto& { return c.chamber.rise_end; }));
  f.push_back(quantity(
      Spec{"chamber.fall_start", P::kDefaulted, "\"175 deg\"",
           "Shaft angle where the half-cosine fall to p_low starts."},
      u::kAngle, "deg", closed(-180.0 * kDeg, 540.0 * kDeg),
      [](auto& c) -> auto& { return c.chamber.fall_start; }));
  f.push_back(quantity(
      Spec{"chamber.fall_end", P::kDefaulted, "\"185 deg\"",
           "Shaft angle where the fall ends (p = p_low)."},
      u::kAngle, "deg", closed(-180.0 * kDeg, 540.0 * kDeg),
      [](auto& c) -> auto& { return c.chamber.fall_end; }));
  {
    Field t = text(
        Spec{"chamber.table", P::kOptional, "\"pressure.csv\"",
             "CSV file of (shaft angle, pressure) for chamber.model = \"table\", relative "
             "to the case file. Header with units in brackets, e.g. "
             "`shaft_angle [deg], pressure [MPa]`; angles increasing within one "
             "revolution; interpolated linearly and periodically."},
        Kind::kPath, [](auto& c) -> auto& { return c.chamber.table_path; });
    t.get = [](const Case& c) -> std::optional<Value> {
      if (c.chamber.model != ChamberModel::kTable) return std::nullopt;
      return Value{.text = c.chamber.table_resolved_path};
    };
    f.push_back(t);
  }

  // [film]
  f.push_back(choice(
      Spec{"film.mesh", P::kDefaulted, "\"snapped\"",
           "Mesh method: the paper's fixed piston mesh with rows snapped to the "
           "lubrication edges, or a mesh mapped onto the current gap (docs/model.md §9)."},
      {"snapped", "mapped"}, [](auto& c) -> auto& { return c.film.mesh; }));
  f.push_back(integer(
      Spec{"film.elements_circumferential", P::kDefaulted, "40",
           "Elements around the circumference in the lubricated domain (docs/model.md §9)."},
      closed(4, 4000), [](auto& c) -> auto& { return c.film.elements_circumferential; }));
  f.push_back(integer(
      Spec{"film.elements_axial", P::kDefaulted, "40",
           "Elements along the lubricated length (docs/model.md §9)."},
      closed(2, 4000), [](auto& c) -> auto& { return c.film.elements_axial; }));
  f.push_back(choice(
      Spec{"film.cavitation", P::kDefaulted, "\"reynolds\"",
           "Cavitation model: none (linear), clip (half-Sommerfeld), reynolds "
           "(Swift–Stieber complementarity; docs/model.md §3.2)."},
      {"none", "clip", "reynolds"}, [](auto& c) -> auto& { return c.film.cavitation; }));
  f.push_back(quantity(
      Spec{"film.cavitation_pressure", P::kDefaulted, "\"0 MPa\"",
           "Cavitation pressure p_cav (gauge; docs/model.md §3.2)."},
      u::kPressure, "MPa", closed(-101325.0, 1e6),
      [](auto& c) -> auto& { return c.film.cavitation_pressure; }));
  f.push_back(number(
      Spec{"film.thickness_floor", P::kDefaulted, "1e-3",
           "Floor h_floor/c on the film thickness in the Reynolds coefficients (the larger "
           "of this and film.thickness_floor_roughness σ applies); asperity contact uses the "
           "true h (docs/model.md §2.2)."},
      open(0.0, 0.5), [](auto& c) -> auto& { return c.film.thickness_floor; }));
  f.push_back(number(
      Spec{"film.thickness_floor_roughness", P::kDefaulted, "0.5",
           "Floor on the film thickness in the Reynolds coefficients as a multiple H_floor of "
           "the composite roughness σ: h_floor = max(film.thickness_floor · c, H_floor σ). "
           "0.5 is the lower validity bound of the isotropic Patir–Cheng fits, where φx and "
           "the shear factors are clamped already (docs/model.md §4), so the flow factor and h³ "
           "use the same clamp. Where the rigid piston penetrates the bore it sets the film's "
           "conductance there (docs/theory.md). 0: the c-relative floor alone."},
      closed(0.0, 3.0), [](auto& c) -> auto& { return c.film.thickness_floor_roughness; }));
  f.push_back(number(
      Spec{"film.edge_grading", P::kDefaulted, "0",
           "Clustering β of the mapped mesh's rows towards the two lubrication edges: "
           "ζ(s) = ζ_OLE + L ((1 − β) s + β (1 − cos πs)/2), s = j/N; 0 is uniform, the "
           "edge rows are (1 − β) times the uniform spacing (docs/theory.md). Only with "
           "film.mesh = \"mapped\"."},
      right_open(0.0, 1.0), [](auto& c) -> auto& { return c.film.edge_grading; }));

  f.push_back(number(
      Spec{"film.circumferential_grading", P::kDefaulted, "0",
           "Clustering g of the mesh's node columns around the axis of the thin film at the "
           "two lubrication edges, moving with the piston: θ(s) = s − ½ Im(Q e^{2is}) − "
           "¼ Im(Q₄ e^{4is}), |Q| ≤ g; at g = 0.5 on an eccentric piston the columns are 0.52 "
           "times the uniform spacing 26° either side of the axis (the flanks of the contact "
           "patches), 0.9 on it and 1.9 at 90°; uniform when the piston is concentric "
           "(docs/theory.md). 0 is uniform."},
      right_open(0.0, 1.0), [](auto& c) -> auto& { return c.film.circumferential_grading; }));

  // [dynamics]
  f.push_back(choice(
      Spec{"dynamics.model", P::kDefaulted, "\"dynamic\"",
           "Micro-motion model: the paper's multibody dynamics, or the quasi-static "
           "force balance (docs/model.md §8)."},
      {"dynamic", "quasistatic"}, [](auto& c) -> auto& { return c.dynamics.model; }));
  f.push_back(quantity(
      Spec{"dynamics.baumgarte_chi", P::kDefaulted, "\"1500 1/s\"",
           "Baumgarte damping parameter χ (docs/model.md §8, Table 2)."},
      u::kFrequency, "1/s", non_negative(),
      [](auto& c) -> auto& { return c.dynamics.baumgarte_chi; }));
  f.push_back(quantity(
      Spec{"dynamics.baumgarte_kappa", P::kDefaulted, "\"1500 1/s\"",
           "Baumgarte stiffness parameter κ (docs/model.md §8, Table 2)."},
      u::kFrequency, "1/s", non_negative(),
      [](auto& c) -> auto& { return c.dynamics.baumgarte_kappa; }));
  f.push_back(number(
      Spec{"dynamics.relative_tolerance", P::kDefaulted, "1e-5",
           "Relative tolerance of the BDF integrator. 1e-6 / 1e-5 instead of the defaults moves "
           "the revolution means by ≤ 0.1 % on the baseline at 2× the cost "
           "(docs/performance.md)."},
      open(0.0, 0.1), [](auto& c) -> auto& { return c.dynamics.relative_tolerance; }));
  f.push_back(number(
      Spec{"dynamics.absolute_tolerance", P::kDefaulted, "1e-4",
           "Absolute tolerance of the integrator for the positions, as a fraction of each "
           "one's scale: c for the eccentricities and z_O, c/L_p for tilts, c/R_pitch for "
           "the block angle φ. The dynamic model's rates have "
           "dynamics.rate_absolute_tolerance."},
      open(0.0, 0.1), [](auto& c) -> auto& { return c.dynamics.absolute_tolerance; }));
  f.push_back(number(
      Spec{"dynamics.rate_absolute_tolerance", P::kDefaulted, "1e-3",
           "Absolute tolerance of the dynamic model's rates (q̇), as a fraction of ω times the "
           "position's scale (ω c, ω c/L_p, ω c/R_pitch). The film loads depend on the positions "
           "through "
           "the thickness and on the rates only linearly, so the rates need less: 1e-3 "
           "instead of 1e-4 halves the steps and moves the baseline's means by ≤ 0.1 % "
           "(docs/performance.md). Not used by the quasistatic model, whose states are "
           "positions."},
      open(0.0, 0.1), [](auto& c) -> auto& { return c.dynamics.rate_absolute_tolerance; }));
  f.push_back(quantity(
      Spec{"dynamics.min_step", P::kDefaulted, "\"0 s\"",
           "Minimum integrator step; 0 lets CVODE choose. The paper's MEBDF used 1e-7 s (Table 2), "
           "but CVODE needs smaller steps in the transient from the concentric start."},
      u::kTime, "s", closed(0.0, 1e-3), [](auto& c) -> auto& { return c.dynamics.min_step; }));
  f.push_back(quantity(
      Spec{"dynamics.max_step", P::kDefaulted, "\"5 deg\"",
           "Largest integrator step, as shaft angle. Samples are interpolated from the BDF "
           "polynomial (CVODE dense output), so steps are not tied to output.sample_interval; "
           "the bound only keeps the integrator from stepping over a chamber-pressure ramp in "
           "one step. 0 deg: unbounded."},
      u::kAngle, "deg", closed(0.0, 90.0 * kDeg),
      [](auto& c) -> auto& { return c.dynamics.max_step; }));
  f.push_back(integer(
      Spec{"dynamics.max_order", P::kDefaulted, "5",
           "Maximum BDF order. SUNDIALS CVODE's BDF stops at 5; the paper's MEBDF "
           "went to 6."},
      closed(1, 5), [](auto& c) -> auto& { return c.dynamics.max_order; }));
  f.push_back(integer(
      Spec{"dynamics.max_restarts", P::kDefaulted, "10",
           "Restarts of the BDF method allowed in a run after a failed step (CVODE's "
           "corrector or error test failing repeatedly at a non-smooth point of the film "
           "loads, or the film solve failing at every trial state of a step): the integrator is "
           "reinitialised at the last reached state (order 1, new "
           "Jacobian) and continues. Each restart is listed in summary.json; 0 makes the "
           "first such failure final."},
      closed(0, 10000), [](auto& c) -> auto& { return c.dynamics.max_restarts; }));
  f.push_back(integer(
      Spec{"dynamics.creep_steps", P::kDefaulted, "800",
           "BDF steps within one output interval (output.sample_interval) after which the "
           "integrator counts as creeping (thousands of tiny steps at a kink of the film "
           "loads) and is restarted as after a failed step. Creep restarts have a budget of "
           "dynamics.max_restarts of their own (failed steps keep theirs); once it is used "
           "up the run goes on without the limit. A normal 0.5° interval takes at most a few "
           "hundred steps on the baseline "
           "(docs/performance.md). 0 disables."},
      closed(0, 10000000), [](auto& c) -> auto& { return c.dynamics.creep_steps; }));
  {
    Field g;
    g.key = "dynamics.gravity";
    g.kind = Kind::kVector3;
    g.dimension = u::kAcceleration;
    g.unit = "m/s^2";
    g.presence = P::kDefaulted;
    g.default_toml = "[\"0 m/s^2\", \"-9.81 m/s^2\", \"0 m/s^2\"]";
    g.example = g.default_toml;
    g.range = closed(-1e4, 1e4);
    g.doc = "Gravity vector (x, y, z) in the world frame W (docs/model.md §1, §8).";
    g.bind = [](Case& c, const Value& v) {
      std::copy(v.list.begin(), v.list.end(), c.dynamics.gravity.begin());
    };
    g.get = [](const Case& c) -> std::optional<Value> {
      return Value{.list = {c.dynamics.gravity.begin(), c.dynamics.gravity.end()}};
    };
    f.push_back(g);
  }

  // [periodic]
  f.push_back(number(
      Spec{"periodic.tolerance", P::kDefaulted, "0.01",
           "Periodic convergence ε between successive revolutions (docs/model.md §8)."},
      open(0.0, 1.0), [](auto& c) -> auto& { return c.periodic.tolerance; }));
  f.push_back(integer(
      Spec{"periodic.max_revolutions", P::kDefaulted, "50",
           "Revolutions after which a run that is not periodic stops with an error."},
      closed(1, 100000), [](auto& c) -> auto& { return c.periodic.max_revolutions; }));
  f.push_back(choice(
      Spec{"periodic.start", P::kDefaulted, "\"concentric\"",
           "State the first revolution starts from. \"concentric\": piston centred and "
           "aligned, moving with the nominal motion. \"coarse\": the periodic state of the "
           "same case on a coarser mesh (periodic.coarse_elements_circumferential × "
           "periodic.coarse_elements_axial, 16 × 10 by default), found first (about 3 % of "
           "the run time at 16 × 10); it saves revolutions where the motion converges slowly "
           "(short cylinders: 6 → 3 on α_L = 0.5), none on the baseline, and made the dynamic "
           "baseline slower (docs/performance.md). A case whose mesh is not finer than the "
           "coarse one in both directions, or whose coarse run fails, starts concentric. "
           "Periodicity is judged on the case's own mesh either way."},
      {"coarse", "concentric"}, [](auto& c) -> auto& { return c.periodic.start; }));
  f.push_back(integer(
      Spec{"periodic.coarse_elements_circumferential", P::kDefaulted, "16",
           "Elements around the circumference of the coarse start's mesh (periodic.start = "
           "\"coarse\"). A mesh study starts its fine run from the periodic state of the "
           "coarser one, e.g. 40 for an 80 × 80 run of the EHD baseline "
           "(docs/results-ehd.md)."},
      closed(4, 4000),
      [](auto& c) -> auto& { return c.periodic.coarse_elements_circumferential; }));
  f.push_back(integer(
      Spec{"periodic.coarse_elements_axial", P::kDefaulted, "10",
           "Elements along the lubricated length of the coarse start's mesh (periodic.start = "
           "\"coarse\")."},
      closed(2, 4000), [](auto& c) -> auto& { return c.periodic.coarse_elements_axial; }));
  f.push_back(choice(
      Spec{"periodic.method", P::kDefaulted, "\"anderson\"",
           "How the revolution map y(kT) → y((k+1)T) is driven to its fixed point "
           "(docs/theory.md \"Periodic orbits\"). \"iterate\": revolution after revolution. "
           "\"anderson\": Anderson acceleration of that iteration (depth 3; the default: "
           "fewest revolutions on the measured cases, docs/performance.md). \"shooting\": "
           "Newton's method on y(T; y0) − y0 = 0 with the monodromy matrix from the "
           "variational equations, step limited and backtracked, falling back to one plain "
           "revolution where the Newton step does not reduce the residual."},
      {"anderson", "iterate", "shooting"}, [](auto& c) -> auto& { return c.periodic.method; }));
  f.push_back(choice(
      Spec{"periodic.stability", P::kDefaulted, "\"estimate\"",
           "How the Floquet multipliers of the converged orbit are found (docs/theory.md "
           "\"Periodic orbits\"). \"estimate\": from the revolutions the solve made (the Ritz "
           "values of its secant pairs: the modes it excited, at no cost; the default). "
           "\"floquet\": the converged revolution carries the variational equations and its "
           "monodromy matrix gives every multiplier (one such revolution costs about 2.3 "
           "plain ones, docs/performance.md; \"shooting\" has it anyway). \"none\". The "
           "verdict: stable, marginal (largest |μ| within 1 ± 0.01) or unstable (status "
           "\"periodic unstable\")."},
      {"estimate", "floquet", "none"}, [](auto& c) -> auto& { return c.periodic.stability; }));

  // [output]
  f.push_back(quantity(
      Spec{"output.sample_interval", P::kDefaulted, "\"0.5 deg\"",
           "Shaft-angle interval between time-series samples."},
      u::kAngle, "deg", left_open(0.0, 90.0 * kDeg),
      [](auto& c) -> auto& { return c.output.sample_interval; }));
  {
    Field s;
    s.key = "output.snapshot_angles";
    s.kind = Kind::kQuantityList;
    s.dimension = u::kAngle;
    s.unit = "deg";
    s.presence = P::kDefaulted;
    s.default_toml = "[\"0 deg\", \"45 deg\", \"90 deg\", \"180 deg\", \"270 deg\"]";
    s.example = s.default_toml;
    s.range = right_open(0.0, 360.0 * kDeg);
    s.doc = "Shaft angles of the converged revolution at which film fields are written.";
    s.bind = [](Case& c, const Value& v) { c.output.snapshot_angles = v.list; };
    s.get = [](const Case& c) -> std::optional<Value> {
      return Value{.list = c.output.snapshot_angles};
    };
    f.push_back(s);
  }

  // [elastic]
  f.push_back(choice(
      Spec{"elastic.model", P::kDefaulted, "\"rigid\"",
           "The bodies in every film solve (docs/model.md §13): rigid (the paper's), "
           "finite_element (h + δ_bore + δ_piston from the influence operators of the bushing "
           "and piston described below; built and cached on first use, as by `pistongap "
           "elastic`), or local (a Winkler bed δ = k (p + p_c) at every film node, "
           "elastic.bore_compliance and elastic.piston_compliance)."},
      {"rigid", "finite_element", "local"}, [](auto& c) -> auto& { return c.elastic.model; }));
  f.push_back(optional_quantity(
      Spec{"elastic.bore_compliance", P::kOptional, "\"19 nm/MPa\"",
           "Local compliance k_b of the bore (elastic.model = \"local\"): outward "
           "displacement per unit pressure. Default: Lamé's plane-strain value of the bushing "
           "(inner radius R_c, elastic.bushing_outer_radius, outer surface held)."},
      u::kLength * u::inverse(u::kPressure), "nm/MPa", non_negative(),
      [](auto& c) -> auto& { return c.elastic.bore_compliance; }));
  f.push_back(optional_quantity(
      Spec{"elastic.piston_compliance", P::kOptional, "\"26.7 nm/MPa\"",
           "Local compliance k_p of the piston (elastic.model = \"local\"): inward "
           "displacement per unit pressure. Default: R_p (1 − ν)/E of a solid cylinder under "
           "external pressure (plane stress), or the thick-walled tube's with "
           "elastic.piston_bore_radius."},
      u::kLength * u::inverse(u::kPressure), "nm/MPa", non_negative(),
      [](auto& c) -> auto& { return c.elastic.piston_compliance; }));
  f.push_back(choice(
      Spec{"elastic.piston_rigid_motion", P::kDefaulted, "\"removed\"",
           "The piston operator is built with its head end held, so a load bends it as a "
           "cantilever; the pose (e, θ) already carries the piston's rigid motion. removed: "
           "the rigid translation and tilt of the piston axis (the straight-line fit of the "
           "first circumferential harmonic of δ_piston over its length) is taken out of "
           "δ_piston, leaving bending curvature, radial and local deformation (docs/theory.md). "
           "kept: δ_piston as the held body gives it."},
      {"removed", "kept"}, [](auto& c) -> auto& { return c.elastic.piston_rigid_motion; }));
  f.push_back(number(
      Spec{"elastic.tolerance", P::kDefaulted, "1e-6",
           "Convergence of the coupled (elastic) film solve: the change of the deformation "
           "below tolerance × clearance at every node and of the normal load (F_x, F_y, "
           "M_x/L, M_y/L) below tolerance × F_ref (docs/theory.md, coupled solver)."},
      open(0.0, 1e-2), [](auto& c) -> auto& { return c.elastic.tolerance; }));
  f.push_back(integer(
      Spec{"elastic.max_iterations", P::kDefaulted, "200",
           "Iteration limit of the coupled film solve; beyond it the solve fails with the "
           "pose and the residual."},
      closed(1, 100000), [](auto& c) -> auto& { return c.elastic.max_iterations; }));
  f.push_back(choice(
      Spec{"elastic.solver", P::kDefaulted, "\"auto\"",
           "Method of the coupled film solve (docs/theory.md, coupled solver). auto: Newton on "
           "the deformation (a Reynolds solve per evaluation, cheap where it converges), then "
           "the full-system Newton on pressure and deformation together from the last "
           "converged solve, then continuation in the pose with the full system, then Newton on "
           "the deformation from the rigid film. full_system: the full system from the last "
           "converged solve, then its continuation (for checks, and for runs whose films are "
           "piezoviscous throughout)."},
      {"auto", "full_system"}, [](auto& c) -> auto& { return c.elastic.solver; }));
  f.push_back(choice(
      Spec{"elastic.deformation_rate", P::kDefaulted, "\"ignored\"",
           "The bodies' deformation rate ∂δ/∂t in the film's squeeze term during a run "
           "(docs/theory.md, transient deformation). ignored: the deformation follows the "
           "pressure at once and ∂h/∂t holds only the rigid pose's rate. transient: ∂δ/∂t "
           "enters ∂h/∂t as (δ − δ_n)/(t − t_n), a backward-Euler step from δ_n, the "
           "deformation at the newest accepted step of the integrator at least "
           "elastic.deformation_step before t, so that the film resists a change of the "
           "deformation as it resists one of the pose. Single-pose solves (`pistongap film`) "
           "have no past and take the deformation as instant."},
      {"ignored", "transient"}, [](auto& c) -> auto& { return c.elastic.deformation_rate; }));
  f.push_back(quantity(
      Spec{"elastic.deformation_step", P::kDefaulted, "\"0.5 deg\"",
           "The lag L of a transient deformation's backward-Euler step, as a shaft angle (0.5 "
           "deg is 56 µs at 1500 rpm): ∂δ/∂t ≈ (δ(t) − δ(t − L))/L, δ(t − L) from the run's "
           "history; the deformation is instant until the history is L long (the start of a "
           "run). Much shorter than the bodies' relaxation times (0.3–20 ms on the EHD "
           "baseline, docs/theory.md) it is accurate to O(L/τ); a shorter L makes the coupled "
           "solves harder (the deformation's error over L is a squeeze rate): the EHD "
           "baseline's first 85 deg took 1300 s at 0.1 deg and 150 deg 540 s at 0.5 deg."},
      u::kAngle, "deg", right_open(0.0, 360.0 * kDeg),
      [](auto& c) -> auto& { return c.elastic.deformation_step; }));
  f.push_back(optional_quantity(
      Spec{"elastic.bushing_outer_radius", P::kOptional, "\"11.015 mm\"",
           "Outer radius b of the bushing (docs/model.md §13); absent: R_c + 3 mm."},
      u::kLength, "mm", positive(),
      [](auto& c) -> auto& { return c.elastic.bushing_outer_radius; }));
  f.push_back(choice(
      Spec{"elastic.bushing_support", P::kDefaulted, "\"rigid_outer\"",
           "How the block holds the bushing: its outer surface held rigidly (u = 0), or "
           "embedded in a ring of block material (elastic.block_*) held at its outer radius. "
           "The ends are free in both."},
      {"rigid_outer", "block_ring"}, [](auto& c) -> auto& { return c.elastic.bushing_support; }));
  {
    Field r = optional_quantity(
        Spec{"elastic.block_ring_outer_radius", P::kOptional, "\"21.015 mm\"",
             "Outer radius of the block ring around the bushing (elastic.bushing_support = "
             "\"block_ring\"); absent: the bushing's outer radius + 10 mm."},
        u::kLength, "mm", positive(),
        [](auto& c) -> auto& { return c.elastic.block_ring_outer_radius; });
    r.get = [](const Case& c) -> std::optional<Value> {
      if (c.elastic.bushing_support != BushingSupportChoice::kBlockRing ||
          !c.elastic.block_ring_outer_radius) {
        return std::nullopt;
      }
      return Value{.number = *c.elastic.block_ring_outer_radius};
    };
    f.push_back(r);
  }
  f.push_back(quantity(
      Spec{"elastic.block_youngs_modulus", P::kDefaulted, "\"210 GPa\"",
           "Young's modulus of the block ring (steel)."},
      u::kPressure, "GPa", positive(),
      [](auto& c) -> auto& { return c.elastic.block_youngs_modulus; }));
  f.push_back(number(
      Spec{"elastic.block_poisson", P::kDefaulted, "0.3", "Poisson ratio of the block ring."},
      open(0.0, 0.5), [](auto& c) -> auto& { return c.elastic.block_poisson; }));
  f.push_back(quantity(
      Spec{"elastic.piston_bore_radius", P::kDefaulted, "\"0 mm\"",
           "Radius of a hollow piston's bore (open to the chamber, so loaded by p_DC); 0: a solid "
           "piston."},
      u::kLength, "mm", non_negative(),
      [](auto& c) -> auto& { return c.elastic.piston_bore_radius; }));
  f.push_back(integer(
      Spec{"elastic.grid_circumferential", P::kDefaulted, "32",
           "Patches around the surface grid of each body's influence operator."},
      closed(4, 512), [](auto& c) -> auto& { return c.elastic.grid_circumferential; }));
  f.push_back(integer(
      Spec{"elastic.grid_axial", P::kDefaulted, "24",
           "Patches along the surface grid of each body (over its whole length)."},
      closed(2, 512), [](auto& c) -> auto& { return c.elastic.grid_axial; }));
  f.push_back(integer(
      Spec{"elastic.cells_per_patch_circumferential", P::kDefaulted, "2",
           "Q2 cells of the built-in solid meshes per patch, around (even for a solid piston, "
           "whose core has one cell per two surface cells)."},
      closed(1, 16), [](auto& c) -> auto& { return c.elastic.cells_per_patch_circumferential; }));
  f.push_back(integer(
      Spec{"elastic.cells_per_patch_axial", P::kDefaulted, "1",
           "Q2 cells of the built-in solid meshes per patch, along."},
      closed(1, 16), [](auto& c) -> auto& { return c.elastic.cells_per_patch_axial; }));
  f.push_back(integer(
      Spec{"elastic.bushing_radial_cells", P::kDefaulted, "2",
           "Q2 cells through the bushing's wall (and at least 2 through a block ring)."},
      closed(1, 32), [](auto& c) -> auto& { return c.elastic.bushing_radial_cells; }));
  f.push_back(integer(
      Spec{"elastic.piston_radial_cells", P::kDefaulted, "2",
           "Q2 cells through a hollow piston's wall, or through the outer half of a solid one "
           "(around its core)."},
      closed(1, 32), [](auto& c) -> auto& { return c.elastic.piston_radial_cells; }));
  {
    Field m = text(
        Spec{"elastic.bushing_mesh", P::kOptional, "\"bushing.msh\"",
             "A gmsh mesh (.msh, hexahedra) of the bushing or of a block segment around the bore, "
             "relative to the case file, replacing the built-in bushing: the bore surface "
             "(r = R_c around the z axis, 0 ≤ z ≤ L_cyl from the case-side end) and the held "
             "surface carry the physical tags below; every other boundary is free."},
        Kind::kPath, [](auto& c) -> auto& { return c.elastic.bushing_mesh; });
    m.get = [](const Case& c) -> std::optional<Value> {
      if (c.elastic.bushing_mesh.empty()) return std::nullopt;
      return Value{.text = c.elastic.bushing_mesh_resolved};
    };
    f.push_back(m);
  }
  f.push_back(integer(
      Spec{"elastic.bushing_mesh_lubricated_tag", P::kDefaulted, "1",
           "Physical tag of the bore surface in elastic.bushing_mesh."},
      closed(0, 255), [](auto& c) -> auto& { return c.elastic.bushing_mesh_lubricated_tag; }));
  f.push_back(integer(
      Spec{"elastic.bushing_mesh_fixed_tag", P::kDefaulted, "2",
           "Physical tag of the held surface (u = 0) in elastic.bushing_mesh."},
      closed(0, 255), [](auto& c) -> auto& { return c.elastic.bushing_mesh_fixed_tag; }));
  f.push_back(quantity(
      Spec{"elastic.bushing_mesh_unit", P::kDefaulted, "\"1 mm\"",
           "Length of one coordinate unit of elastic.bushing_mesh."},
      u::kLength, "mm", positive(), [](auto& c) -> auto& { return c.elastic.bushing_mesh_unit; }));
  f.push_back(choice(
      Spec{"elastic.bushing_mesh_operator", P::kDefaulted, "\"dense\"",
           "The user mesh's operator: dense (one solve per patch: any body), or circulant (one "
           "solve per ring of patches: only for a mesh you know to be symmetric under a "
           "rotation by one patch)."},
      {"dense", "circulant"}, [](auto& c) -> auto& { return c.elastic.bushing_mesh_operator; }));
  return f;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1);
  std::vector<std::size_t> cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Shortest text that reads back to the same double, so resolved cases reproduce exactly.
std::string fmt_number(double v) { return fmt::format("{}", v); }

}  // namespace

const std::vector<Field>& case_schema() {
  static const std::vector<Field> schema = build_schema();
  return schema;
}

const Field* find_field(std::string_view key) {
  for (const auto& f : case_schema()) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

const std::vector<Section>& case_sections() {
  static const std::vector<Section> sections = {
      {"case", "Name and description."},
      {"piston", "The rigid piston (docs/model.md §1, §8)."},
      {"bore", "The bore (bushing) and the block position (docs/model.md §2.1)."},
      {"pump", "Pump kinematics (docs/model.md §1)."},
      {"fluid", "The oil (docs/model.md §3)."},
      {"surfaces", "Roughness, materials and asperity contact (docs/model.md §4, §5)."},
      {"chamber", "Displacement-chamber pressure p_DC(φ) (docs/model.md §7)."},
      {"film", "Film numerics (docs/model.md §3, §9)."},
      {"dynamics", "Micro-motion model and integrator (docs/model.md §8)."},
      {"periodic", "Periodic steady state (docs/model.md §8)."},
      {"output", "What a run writes."},
      {"elastic",
       "The elastic gap and its solids (docs/model.md §13, docs/theory.md): the bodies' model, the "
       "coupled solver, the operators' bodies and grids."},
  };
  return sections;
}

// Longer than any key: no suggestion (and no quadratic edit distance over a huge "key").
constexpr std::size_t kMaxSuggestedKeyLength = 200;

std::string nearest_name(std::string_view key, const std::vector<std::string>& candidates) {
  if (key.size() > kMaxSuggestedKeyLength) return "";
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : "";
}

std::string nearest_key(std::string_view key) {
  if (key.size() > kMaxSuggestedKeyLength) return "";
  std::string best;
  std::size_t best_d = std::string::npos;
  auto consider = [&](std::string_view candidate) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_d) {
      best_d = d;
      best = std::string(candidate);
    }
  };
  for (const auto& f : case_schema()) {
    consider(f.key);
    // Also compare the last component, so "piston.raduis" finds "piston.radius" and
    // "bore.radius" finds "piston.radius".
  }
  for (const auto& s : case_sections()) consider(s.name);
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
  if (best_d > limit) {
    // Try matching the last component alone against every field's last component.
    const auto last = key.substr(key.rfind('.') == std::string_view::npos ? 0 : key.rfind('.') + 1);
    std::size_t best_last = std::string::npos;
    std::string best_field;
    for (const auto& f : case_schema()) {
      const std::string_view fk = f.key;
      const auto flast = fk.substr(fk.rfind('.') + 1);
      const std::size_t d = edit_distance(last, flast);
      if (d < best_last) {
        best_last = d;
        best_field = f.key;
      }
    }
    if (best_last <= std::max<std::size_t>(1, last.size() / 4)) return best_field;
    return "";
  }
  return best;
}

std::string to_toml_literal(const Field& field, const Value& value) {
  auto q = [&](double si) {
    const std::string unit = field.unit;
    const double v = units::from_si(si, unit, field.dimension);
    return fmt::format("\"{} {}\"", fmt_number(v), unit);
  };
  switch (field.kind) {
    case Kind::kQuantity:
      return q(value.number);
    case Kind::kNumber:
      return fmt_number(value.number);
    case Kind::kInteger:
      return fmt::format("{}", value.integer);
    case Kind::kChoice:
    case Kind::kString:
    case Kind::kPath: {
      std::string out = "\"";
      for (char ch : value.text) {
        if (ch == '"' || ch == '\\') out += '\\';
        out += ch;
      }
      return out + "\"";
    }
    case Kind::kQuantityList:
    case Kind::kVector3: {
      std::string out = "[";
      for (std::size_t i = 0; i < value.list.size(); ++i) {
        if (i) out += ", ";
        out += q(value.list[i]);
      }
      return out + "]";
    }
  }
  return "";
}

std::string describe_range(const Field& field) {
  const Range& r = field.range;
  auto show = [&](double si) {
    if (field.kind == Kind::kNumber || field.kind == Kind::kInteger) return fmt_number(si);
    return units::format(si, field.unit, field.dimension);
  };
  if (r.lo && r.hi) {
    return fmt::format("{} {} and {} {}", r.lo_open ? ">" : "≥", show(*r.lo), r.hi_open ? "<" : "≤",
                       show(*r.hi));
  }
  if (r.lo) return fmt::format("{} {}", r.lo_open ? ">" : "≥", show(*r.lo));
  if (r.hi) return fmt::format("{} {}", r.hi_open ? "<" : "≤", show(*r.hi));
  return "any";
}

std::string case_reference_markdown() {
  std::string out;
  out +=
      "# Case-file reference\n\n"
      "Generated by `pistongap case-reference` from the same description that validates case "
      "files (src/io/schema.cpp); a unit test keeps this file and the program in agreement.\n\n"
      "A case is a TOML file. Every dimensional value is a string with its unit, "
      "`radius = \"8 mm\"`; dimensionless values are plain numbers. Units: m, g, s, min, h, "
      "rad, deg, rev, rpm, Hz, Pa, bar, P (poise), N, J, W, L, with prefixes G, M, k, c, m, "
      "u (or µ), n; products by space or `*`, one `/`, powers by `^` (`\"kg m^2\"`, "
      "`\"m/s^2\"`, `\"1/s\"`). Any key may be overridden on the command line with "
      "`--set KEY=VALUE`, validated like the file (`--set pump.tilt=\"14 deg\"`).\n\n"
      "Presence: **required** keys must be given; **default** keys may be omitted; "
      "**optional** keys may be absent, as their description says.\n";
  for (const auto& section : case_sections()) {
    out += fmt::format("\n## [{}]\n\n{}\n\n", section.name, section.doc);
    out += "| key | kind | unit | presence / default | range | meaning |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const auto& f : case_schema()) {
      if (f.key.substr(0, f.key.find('.')) != section.name) continue;
      std::string kind;
      switch (f.kind) {
        case Kind::kQuantity:
          kind = units::describe(f.dimension);
          break;
        case Kind::kNumber:
          kind = "number";
          break;
        case Kind::kInteger:
          kind = "integer";
          break;
        case Kind::kChoice: {
          kind = "one of ";
          for (std::size_t i = 0; i < f.choices.size(); ++i) {
            kind += (i ? ", `" : "`") + f.choices[i] + "`";
          }
          break;
        }
        case Kind::kString:
          kind = "string";
          break;
        case Kind::kPath:
          kind = "file path";
          break;
        case Kind::kQuantityList:
          kind = "list of " + units::describe(f.dimension);
          break;
        case Kind::kVector3:
          kind = "3-vector of " + units::describe(f.dimension);
          break;
      }
      std::string presence;
      switch (f.presence) {
        case Presence::kRequired:
          presence = fmt::format("required (e.g. `{}`)", f.example);
          break;
        case Presence::kDefaulted:
          presence = fmt::format("default `{}`", f.default_toml);
          break;
        case Presence::kOptional:
          presence = fmt::format("optional (e.g. `{}`)", f.example);
          break;
      }
      const bool ranged = f.kind == Kind::kQuantity || f.kind == Kind::kNumber ||
                          f.kind == Kind::kInteger || f.kind == Kind::kQuantityList ||
                          f.kind == Kind::kVector3;
      out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", f.key.substr(f.key.find('.') + 1),
                         kind, f.unit.empty() ? "–" : "`" + f.unit + "`", presence,
                         ranged ? describe_range(f) : "–", f.doc);
    }
  }
  return out;
}

std::string choice_name(const Case& c, std::string_view key) {
  const Field* f = find_field(key);
  if (f == nullptr || f->kind != Kind::kChoice) {
    throw std::out_of_range(std::string(key) + " is not a choice key of the case schema");
  }
  return f->get(c).value().text;
}

}  // namespace pg::io
