// deck.cpp — schema, parser and validator of the case deck (see deck.hpp). toml++ v3.
#include "detfrac/core/deck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "detfrac/core/errors.hpp"
#include "detfrac/core/version.hpp"

namespace detfrac::deck {
namespace {

using units::Dimension;

Range any() {
  return {};
}
Range positive() {
  return {0.0, std::nullopt, true, false};
}
Range non_negative() {
  return {0.0, std::nullopt, false, false};
}
Range closed(double a, double b) {
  return {a, b, false, false};
}
Range half_open(double a, double b) {
  return {a, b, false, true};
}
Range left_open(double a, double b) {
  return {a, b, true, false};
}

using Apply = std::function<void(Case&, const Value&)>;

KeySpec quantity(std::string path, Dimension dim, std::string def, Range range, std::string doc,
                 std::function<void(Case&, double)> set) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = Kind::quantity;
  k.dim = dim;
  k.default_literal = std::move(def);
  k.range = range;
  k.doc = std::move(doc);
  k.apply = [set](Case& c, const Value& v) { set(c, std::get<double>(v)); };
  return k;
}

KeySpec real(std::string path, std::string def, Range range, std::string doc,
             std::function<void(Case&, double)> set) {
  KeySpec k = quantity(std::move(path), units::dimensionless(), std::move(def), range, std::move(doc), set);
  k.kind = Kind::real;
  return k;
}

KeySpec integer(std::string path, std::string def, Range range, std::string doc,
                std::function<void(Case&, std::int64_t)> set) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = Kind::integer;
  k.default_literal = std::move(def);
  k.range = range;
  k.doc = std::move(doc);
  k.apply = [set](Case& c, const Value& v) { set(c, std::get<std::int64_t>(v)); };
  return k;
}

KeySpec boolean(std::string path, std::string def, std::string doc, std::function<void(Case&, bool)> set) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = Kind::boolean;
  k.default_literal = std::move(def);
  k.doc = std::move(doc);
  k.apply = [set](Case& c, const Value& v) { set(c, std::get<bool>(v)); };
  return k;
}

// The enum's enumerators must be declared in the order of `choices`.
KeySpec enumeration(std::string path, std::vector<std::string> choices, std::string def, std::string doc,
                    std::function<void(Case&, int)> set) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = Kind::enumeration;
  k.choices = std::move(choices);
  k.default_literal = "\"" + def + "\"";
  k.doc = std::move(doc);
  auto ch = k.choices;
  k.apply = [set, ch](Case& c, const Value& v) {
    const auto& s = std::get<std::string>(v);
    set(c, static_cast<int>(std::find(ch.begin(), ch.end(), s) - ch.begin()));
  };
  return k;
}

KeySpec string(std::string path, std::string def, std::string doc,
               std::function<void(Case&, const std::string&)> set) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = Kind::string;
  k.default_literal = "\"" + def + "\"";
  k.doc = std::move(doc);
  k.apply = [set](Case& c, const Value& v) { set(c, std::get<std::string>(v)); };
  return k;
}

const std::vector<std::string> kOutputFields = {
    "displacement",     "velocity", "stress", "damage",     "temperature", "plastic_strain",
    "effective_stress", "volume",   "layer",  "mass_ratio", "eroded"};
const std::vector<std::string> kProbeQuantities = {"hoop_strain",     "axial_strain", "radial_displacement",
                                                   "pressure",        "temperature",  "plastic_strain",
                                                   "effective_stress"};

std::vector<KeySpec> build_schema() {
  using namespace units;
  std::vector<KeySpec> s;
  // [case]
  s.push_back(string("case.name", "detfrac",
                     "Case name: used for the default output folder `out/<name>` and in summary.json.",
                     [](Case& c, const std::string& v) { c.meta.name = v; }));
  s.push_back(string("case.description", "", "Free text describing the case.",
                     [](Case& c, const std::string& v) { c.meta.description = v; }));
  // [tube]
  s.push_back(quantity("tube.inner_radius", length(), "\"19.75 mm\"", positive(),
                       "Inner radius R_i of the tube (Chao: 19.75 mm).",
                       [](Case& c, double v) { c.tube.inner_radius_m = v; }));
  s.push_back(quantity("tube.wall_thickness", length(), "\"0.89 mm\"", positive(),
                       "Wall thickness h (Chao: 0.89 mm).",
                       [](Case& c, double v) { c.tube.wall_thickness_m = v; }));
  s.push_back(quantity("tube.length", length(), "\"914 mm\"", positive(),
                       "Length of the specimen tube; z runs from 0 (upstream, ignition side) to this length.",
                       [](Case& c, double v) { c.tube.length_m = v; }));
  s.push_back(enumeration(
      "tube.ends", {"clamped", "free", "pinned", "spring"}, "clamped",
      "End condition of both end rings: `clamped` holds the end particles fixed, `free` leaves them free, "
      "`pinned` holds them radially and circumferentially but leaves them free axially, so that an end "
      "section can turn like a beam's pinned end and carries no bending moment (a side force on a clamped "
      "tube puts its largest moments at the clamps, docs/validation.md). `spring` is `pinned` with a "
      "rotational spring on each end section (`tube.end_rotational_stiffness`), the elastic restraint of a "
      "flange: the experiment's flanged ends lie between `pinned` and `clamped`. With "
      "`boundary.downstream_velocity` the upstream ring of a pinned tube is held axially too; `spring` "
      "cannot be pulled.",
      [](Case& c, int v) { c.tube.ends = static_cast<TubeEnds>(v); }));
  s.push_back(quantity(
      "tube.end_rotational_stiffness", units::rotational_stiffness(), "\"0 N m/rad\"", non_negative(),
      "With `tube.ends = \"spring\"` (required there, and only there): the moment each end section's "
      "spring returns per radian of turn, M = K ψ. The turn ψ is the weighted least-squares slope of the "
      "end ring's axial displacements across the section; the spring's axial forces have no resultant, so "
      "the end still slides freely. Scale: the tube's EI is 1.6 kN m^2, so K L/EI = 1 on the 914 mm "
      "specimen is K = 1.7 kN m/rad; K → ∞ is a clamped turn (docs/theory.md §5).",
      [](Case& c, double v) { c.tube.end_rotational_stiffness_N_m_per_rad = v; }));
  // [notch]
  s.push_back(boolean("notch.enabled", "true", "Cut the axial surface notch; `false` gives an intact tube.",
                      [](Case& c, bool v) { c.notch.enabled = v; }));
  s.push_back(
      quantity("notch.length", length(), "\"50.8 mm\"", positive(),
               "Axial length of the notch (Chao: 25.4, 50.8, 76.2 mm). Must be shorter than the tube.",
               [](Case& c, double v) { c.notch.length_m = v; }));
  s.push_back(quantity("notch.depth", length(), "\"0.6 mm\"", positive(),
                       "Radial depth from the outer surface (Chao: 0.6 mm, leaving a 0.29 mm ligament). At "
                       "most the wall thickness.",
                       [](Case& c, double v) { c.notch.depth_m = v; }));
  s.push_back(quantity("notch.width", length(), "\"0.3 mm\"", positive(),
                       "Circumferential width of the slot, measured on the outer surface (not reported by "
                       "Chao; 0.3 mm is a saw cut).",
                       [](Case& c, double v) { c.notch.width_m = v; }));
  s.push_back(quantity(
      "notch.z_center", length(), "\"457 mm\"", non_negative(),
      "Axial position of the notch centre, from the upstream end. The notch must lie inside the tube.",
      [](Case& c, double v) { c.notch.z_center_m = v; }));
  s.push_back(quantity("notch.theta", angle(), "\"0 deg\"", any(),
                       "Circumferential position of the notch centre line.",
                       [](Case& c, double v) { c.notch.theta_rad = v; }));
  // [particles]
  s.push_back(integer("particles.layers", "3", closed(2, 16),
                      "Particle layers through the wall (cell-centred, spacing h/layers). Use at least 3 for "
                      "a quadratic basis.",
                      [](Case& c, std::int64_t v) { c.particles.layers = static_cast<int>(v); }));
  s.push_back(quantity("particles.spacing", length(), "\"0.9 mm\"", positive(),
                       "Target in-plane spacing; rounded so a whole number of particles fits the mean "
                       "circumference and the length.",
                       [](Case& c, double v) { c.particles.spacing_m = v; }));
  s.push_back(real("particles.jitter", "0.0", closed(0.0, 0.3),
                   "Random displacement of each particle from its lattice site, as a fraction of the local "
                   "spacing in each of r, theta, z.",
                   [](Case& c, double v) { c.particles.jitter = v; }));
  s.push_back(integer("particles.seed", "1", closed(0, 9.0e15), "Seed of the jitter's random numbers.",
                      [](Case& c, std::int64_t v) { c.particles.seed = v; }));
  // [meshfree]
  s.push_back(enumeration("meshfree.basis", {"quadratic", "linear"}, "quadratic",
                          "MLS basis: quadratic (10 terms, the paper's) or linear (4 terms).",
                          [](Case& c, int v) { c.meshfree.basis = static_cast<Basis>(v); }));
  s.push_back(
      real("meshfree.support_inplane", "2.5", closed(1.0, 6.0),
           "In-plane (circumferential and axial) support radius, in multiples of the in-plane spacing.",
           [](Case& c, double v) { c.meshfree.support_inplane = v; }));
  s.push_back(real("meshfree.support_thickness", "2.5", closed(1.0, 6.0),
                   "Through-wall support radius, in multiples of the layer spacing (efg_notes: use at least "
                   "2.5 with 3 layers).",
                   [](Case& c, double v) { c.meshfree.support_thickness = v; }));
  s.push_back(real("meshfree.stabilisation", "1.0", closed(0.0, 10.0),
                   "Coefficient G of the MLS-residual stabilisation of nodal integration, Pi = 1/2 G E/ds^2 "
                   "sum_J V_J |u_J - u^h(X_J)|^2 "
                   "(docs/theory.md); 0 switches it off.",
                   [](Case& c, double v) { c.meshfree.stabilisation = v; }));
  s.push_back(boolean(
      "meshfree.through_wall_filter", "false",
      "After each viscoplastic update, remove from the mean stress of every intact wall column of three "
      "layers the part that is neither constant nor linear through the wall: the three members' Kirchhoff "
      "mean stress is replaced by its volume-weighted linear fit in the current through-wall coordinate. "
      "That part does no work against any motion the MLS functions reproduce (exactly while the column "
      "deforms uniformly), so no smooth deformation relaxes it and plastic flow (volume-preserving) cannot "
      "either; left alone it grows beside the cracks to +/-0.6 GPa (docs/theory.md section 3, \"The "
      "through-wall mean-stress mode\"). The column's sum of V tau_m, its membrane and bending parts and the "
      "deviators are kept (the `through_thickness` criterion's average of V sigma = V tau/J to the layers' "
      "differences of J). A column is left alone once a link between two of its members is broken or a "
      "member is eroded or cut loose (or waiting to be). With material.mean_stress_limit set, the limit "
      "holds after the filter too. Needs material.model = \"thermo_viscoplastic\", particles.layers = 3 "
      "and particles.jitter = 0. Counted as `solid.through_wall_filter`. A diagnostic, not a cure: that "
      "part is also the volumetric stiffness of the particle-scale motion that builds it, and without it "
      "the motion grows three- to tenfold beside the cracks (docs/validation.md session 37).",
      [](Case& c, bool v) { c.meshfree.through_wall_filter = v; }));
  // [material]
  s.push_back(enumeration(
      "material.model", {"elastic", "thermo_viscoplastic"}, "elastic",
      "Constitutive law: `elastic` (hyperelastic) or `thermo_viscoplastic` (the paper's; issue 4).",
      [](Case& c, int v) { c.material.model = static_cast<MaterialModel>(v); }));
  s.push_back(quantity("material.density", density(), "\"2719 kg/m^3\"", positive(),
                       "Reference mass density rho_0 (Al 6061-T6: 2719 kg/m^3).",
                       [](Case& c, double v) { c.material.density_kg_m3 = v; }));
  s.push_back(quantity("material.youngs_modulus", pressure(), "\"69 GPa\"", positive(),
                       "Young's modulus E at the reference temperature.",
                       [](Case& c, double v) { c.material.youngs_modulus_Pa = v; }));
  s.push_back(real("material.poisson_ratio", "0.33", half_open(0.0, 0.5), "Poisson's ratio nu.",
                   [](Case& c, double v) { c.material.poisson_ratio = v; }));
  s.push_back(quantity("material.yield_stress", pressure(), "\"275 MPa\"", positive(),
                       "Initial yield stress sigma_0 (also the reference of `fracture.threshold_factor`).",
                       [](Case& c, double v) { c.material.yield_stress_Pa = v; }));
  s.push_back(real("material.reference_plastic_strain", "0.001", positive(),
                   "thermo_viscoplastic: eps_0 of the hardening law g = sigma_0 (1 + eps/eps_0)^N (...).",
                   [](Case& c, double v) { c.material.reference_plastic_strain = v; }));
  s.push_back(real("material.hardening_exponent", "0.07", closed(0.0, 1.0),
                   "thermo_viscoplastic: hardening exponent N (the seed's 1/n).",
                   [](Case& c, double v) { c.material.hardening_exponent = v; }));
  s.push_back(
      real("material.rate_sensitivity", "100", closed(1.0, 1000.0),
           "thermo_viscoplastic: rate exponent m of eps_dot = eps_dot_0 (sigma/g)^m (the seed's 1/m).",
           [](Case& c, double v) { c.material.rate_sensitivity = v; }));
  s.push_back(quantity("material.reference_strain_rate", rate(), "\"1e-3 1/s\"", positive(),
                       "thermo_viscoplastic: reference strain rate eps_dot_0.",
                       [](Case& c, double v) { c.material.reference_strain_rate_1_s = v; }));
  s.push_back(real("material.softening_delta", "0.21", closed(0.0, 1.0),
                   "thermo_viscoplastic: thermal softening delta in {1 - delta [exp((T - T0)/kappa) - 1]} "
                   "(Johnson-Cook fit, methods.md 1.4).",
                   [](Case& c, double v) { c.material.softening_delta = v; }));
  s.push_back(quantity("material.softening_kappa", temperature(), "\"297 K\"", positive(),
                       "thermo_viscoplastic: thermal softening kappa.",
                       [](Case& c, double v) { c.material.softening_kappa_K = v; }));
  s.push_back(quantity("material.reference_temperature", temperature(), "\"295 K\"", positive(),
                       "Initial and reference temperature T0.",
                       [](Case& c, double v) { c.material.reference_temperature_K = v; }));
  s.push_back(quantity("material.heat_capacity", specific_heat(), "\"896 J/(kg K)\"", positive(),
                       "thermo_viscoplastic: specific heat c_p.",
                       [](Case& c, double v) { c.material.heat_capacity_J_kgK = v; }));
  s.push_back(real("material.taylor_quinney", "0.9", closed(0.0, 1.0),
                   "thermo_viscoplastic: fraction chi of plastic work turned into heat.",
                   [](Case& c, double v) { c.material.taylor_quinney = v; }));
  s.push_back(quantity("material.thermal_expansion", inverse_temperature(), "\"2.2e-5 1/K\"", non_negative(),
                       "thermo_viscoplastic: linear thermal expansion alpha at T0.",
                       [](Case& c, double v) { c.material.thermal_expansion_1_K = v; }));
  s.push_back(enumeration(
      "material.temperature_dependence", {"none", "seed"}, "none",
      "thermo_viscoplastic: `none` keeps E, nu, sigma_0, alpha constant (softening through delta-kappa "
      "only); `seed` uses "
      "the seed's E(T), nu(T), sigma_0(T), alpha(T) (then set softening_delta = 0 so the two do not both "
      "soften).",
      [](Case& c, int v) { c.material.temperature_dependence = static_cast<TemperatureDependence>(v); }));
  s.push_back(real("material.theta", "0.5", closed(0.0, 1.0),
                   "thermo_viscoplastic: theta of the Peirce-Shih-Needleman rate tangent update.",
                   [](Case& c, double v) { c.material.theta = v; }));
  s.push_back(quantity(
      "material.mean_stress_limit", pressure(), "\"0 Pa\"", non_negative(),
      "thermo_viscoplastic: bound on the magnitude of the Cauchy mean stress, applied after each update "
      "(0 Pa: none; also in `detfrac material`). A numerical guard for thin walls, not material data: plane "
      "stress bounds |sigma_m| by 2 sigma_bar/3 (about 0.33 GPa here), and a particle beside a crack whose "
      "EFG kinematics dilate it by 3 % carries K (det F - 1) = 2 GPa that the metal, flowing at constant "
      "volume, cannot. Beyond the bound a particle's volume has no stiffness left; erosion "
      "(fracture.erosion_volume_ratio) still bounds it (docs/theory.md 4, docs/validation.md session 35). "
      "Counted as `solid.mean_stress_limited`. A diagnostic, not a cure: the through-wall motion that builds "
      "that stress then grows beside the cracks (docs/validation.md session 37).",
      [](Case& c, double v) { c.material.mean_stress_limit_Pa = v; }));
  // [load]
  s.push_back(enumeration(
      "load.source", {"none", "static", "step", "cj_tz", "gas", "table"}, "none",
      "Internal pressure p(z, t) on the inner surface: none; static (uniform, ramped); step (a front moving "
      "at "
      "`load.speed`); cj_tz (CJ front with Taylor-Zel'dovich expansion); gas (rigid-tube detonation run); "
      "table (CSV file).",
      [](Case& c, int v) { c.load.source = static_cast<LoadSource>(v); }));
  s.push_back(quantity("load.pressure", pressure(), "\"3.378 MPa\"", non_negative(),
                       "Amplitude of the `static` and `step` loads.",
                       [](Case& c, double v) { c.load.pressure_Pa = v; }));
  s.push_back(quantity("load.ramp", time(), "\"0 s\"", non_negative(),
                       "Rise time of the `static` load (linear ramp).",
                       [](Case& c, double v) { c.load.ramp_s = v; }));
  s.push_back(quantity("load.speed", speed(), "\"2374 m/s\"", positive(), "Front speed of the `step` load.",
                       [](Case& c, double v) { c.load.speed_m_s = v; }));
  s.push_back(quantity("load.front_z0", length(), "\"0 m\"", any(),
                       "Front position of the `step` load at t = 0 (z = front_z0 + speed t).",
                       [](Case& c, double v) { c.load.front_z0_m = v; }));
  s.push_back(quantity(
      "load.cj_speed", speed(), "\"2373.8 m/s\"", positive(),
      "`cj_tz`: CJ detonation speed U_CJ (C2H4 + 3 O2 at 100 kPa, 295 K: 2373.8 m/s, reference_data.md 2).",
      [](Case& c, double v) { c.load.cj_speed_m_s = v; }));
  s.push_back(quantity("load.cj_pressure", pressure(), "\"3.378 MPa\"", positive(),
                       "`cj_tz`: CJ pressure p_CJ (absolute).",
                       [](Case& c, double v) { c.load.cj_pressure_Pa = v; }));
  s.push_back(real("load.gamma", "1.1387", left_open(1.0, 3.0),
                   "`cj_tz`: ratio of specific heats of the products (one-gamma fit, reference_data.md 2b).",
                   [](Case& c, double v) { c.load.gamma = v; }));
  s.push_back(
      quantity("load.initial_pressure", pressure(), "\"100 kPa\"", positive(),
               "`cj_tz`: fill pressure p1 ahead of the front; the wall carries the overpressure p - p1.",
               [](Case& c, double v) { c.load.initial_pressure_Pa = v; }));
  s.push_back(quantity("load.ignition_distance", length(), "\"1.52 m\"", non_negative(),
                       "`cj_tz`: distance from the closed (ignition) end to the tube's upstream end (Chao: "
                       "the 1.52 m driver). The front "
                       "reaches z = 0 at t = 0.",
                       [](Case& c, double v) { c.load.ignition_distance_m = v; }));
  s.push_back(string(
      "load.file", "",
      "`table`: CSV with header `z_m,t0,t1,...` (s) and one row per station `z, p(t0), p(t1), ...` (Pa).",
      [](Case& c, const std::string& v) { c.load.file = v; }));
  s.push_back(enumeration(
      "load.venting", {"none", "exponential", "coupled"}, "none",
      "Pressure relief through opened cracks (methods.md 5 (ii)): none (the load everywhere, as the paper); "
      "exponential (on the inner surface within `load.venting_distance` of a separated crack link the "
      "pressure falls as exp(-(t - t_v)/`load.venting_time`), t_v the time the first such link separated); "
      "coupled (two-way: the gas run goes on beside the solid and loses gas through the open area of the "
      "cracks by the orifice law, choked or subsonic; the pressure drop travels along the tube as the 1D gas "
      "computes it; needs load.source = \"gas\" and gas.solver = \"finite_volume\"; docs/theory.md \"Venting "
      "through the cracks\"). Needs "
      "fracture.",
      [](Case& c, int v) { c.load.venting = static_cast<Venting>(v); }));
  s.push_back(quantity("load.venting_time", time(), "\"0.2 ms\"", positive(),
                       "`venting = exponential`: the decay time tau_v of the pressure near an opened crack "
                       "(methods.md 5 (ii): about V_local / (C_d A_crack c), 0.1-0.5 ms for the Chao tube).",
                       [](Case& c, double v) { c.load.venting_time_s = v; }));
  s.push_back(
      real("load.discharge_coefficient", "0.8", left_open(0.0, 1.0),
           "`venting = coupled`: C_d of the cracks as orifices (mass flux over the ideal isentropic "
           "one): about 0.6 for a sharp-edged orifice at small pressure ratios, rising towards 0.8-0.9 "
           "when choked at the high ratios here (p/p_a of 3-30).",
           [](Case& c, double v) { c.load.discharge_coefficient = v; }));
  s.push_back(quantity("load.venting_distance", length(), "\"20 mm\"", positive(),
                       "`venting = exponential`: how far from a separated crack link (reference "
                       "configuration) the pressure vents (methods.md 5 (ii): about one crack length).",
                       [](Case& c, double v) { c.load.venting_distance_m = v; }));
  s.push_back(quantity(
      "load.flap_release_distance", length(), "\"0 m\"", non_negative(),
      "Outward radial displacement at which the wall pressure lets go of a piece of the wall thrown out of "
      "the bore: full on a particle of the inner surface until it has moved out by half this distance, "
      "falling linearly to zero at it. A flap opened that far no longer bounds the gas that pressed it: the "
      "gas escapes round it and its face sees the jet, then the open air (docs/theory.md \"Thrown flaps\"). "
      "0 m = off: the pressure follows the wall however far it is thrown (the paper's load; the rigid and "
      "the coupled load alike). About the inner radius for the Chao tube.",
      [](Case& c, double v) { c.load.flap_release_distance_m = v; }));
  // [initial]
  s.push_back(quantity("initial.radial_velocity", speed(), "\"0 m/s\"", any(),
                       "Uniform outward radial velocity given to every particle at t = 0.",
                       [](Case& c, double v) { c.initial.radial_velocity_m_s = v; }));
  // [boundary]
  s.push_back(quantity(
      "boundary.downstream_velocity", speed(), "\"0 m/s\"", any(),
      "Axial velocity prescribed on the downstream end set, for pull tests. The upstream end is held "
      "axially (both ends radially too when `tube.ends = \"clamped\"` or `\"pinned\"`).",
      [](Case& c, double v) { c.boundary.downstream_velocity_m_s = v; }));
  s.push_back(quantity("boundary.ramp", time(), "\"1 us\"", non_negative(),
                       "Rise time of `boundary.downstream_velocity`.",
                       [](Case& c, double v) { c.boundary.ramp_s = v; }));
  // [time]
  s.push_back(quantity("time.end", time(), "\"0.4 ms\"", positive(), "Simulated end time.",
                       [](Case& c, double v) { c.time.end_s = v; }));
  s.push_back(real("time.safety", "0.8", left_open(0.0, 1.0),
                   "Fraction of the critical time step 2/omega_max used.",
                   [](Case& c, double v) { c.time.safety = v; }));
  s.push_back(
      quantity("time.damping", rate(), "\"0 1/s\"", non_negative(),
               "Mass-proportional damping coefficient (f = -damping m v), for reaching static states.",
               [](Case& c, double v) { c.time.damping_1_s = v; }));
  s.push_back(real(
      "time.max_step_reduction", "1", closed(1.0, 1e9),
      "With fracture, rebuilt rows stiffen the particles beside a crack (steeper one-sided shape functions, "
      "continuity corrections). The step shrinks with that stiffening by at most this factor; particles "
      "stiffer still get mass instead (selective mass scaling: each keeps the stiffness-to-mass bound the "
      "step "
      "allows, docs/theory.md), reported as `solid.added_mass_kg` in summary.json. 1: the intact step "
      "throughout; 1e9: no mass scaling (the step shrinks by the largest growth).",
      [](Case& c, double v) { c.time.max_step_reduction = v; }));
  s.push_back(enumeration(
      "time.mass_scaling_bound", {"own", "step"}, "step",
      "What the selective mass scaling holds a stiffened particle's Gershgorin bound G/m to (times the "
      "square "
      "of the step reduction): its own intact value (`own`), or the larger of that and the intact tube's "
      "measured omega_max^2 = (2/critical step)^2 (`step`), which leaves alone a particle whose intact bound "
      "was below what the step allows (on the Chao tubes the inner layer's, 0.55 omega_max^2 on the regular "
      "lattice; most particles of a jittered one, `particles.jitter`): about 45 % less mass per broken link, "
      "as stable. The default from session 17; `own` reproduces the runs made before it. docs/theory.md §6.",
      [](Case& c, int v) { c.time.mass_scaling_bound = static_cast<MassScalingBound>(v); }));
  s.push_back(real(
      "time.through_wall_inertia", "1", closed(1.0, 1000.0),
      "Selective mass scaling of the wall's columns (Olovsson, Simonsson & Unosson 2005): the motion of the "
      "particles of one column (the layers at one lattice site) relative to the column's mean gets this "
      "many times its inertia, the mean keeps its mass. The stable step, set by the stiff through-wall "
      "modes, grows about as its square root until the in-plane modes limit it; membrane and beam response "
      "keep their inertia, only the wall's rotary and through-thickness inertia grow (docs/theory.md). "
      "1: off. With fracture the particles beside a crack get mass to hold the longer step (their motion "
      "relative to the column and the column's translation are bounded apart; a column a broken link cuts is "
      "released to lumped masses), more the larger the factor: 3 is the value for fracture runs (1.7 times "
      "the step for a fifth more mass at the cracks than lumped in the sliver test; 9: 2.8 times the step "
      "for "
      "2.7 times the mass). Not with time.damping.",
      [](Case& c, double v) { c.time.through_wall_inertia = v; }));
  s.push_back(real(
      "time.max_energy_error", "0.1", closed(1e-12, 1e9),
      "A run whose energy balance error (history.csv `energy_error`: |KE + U + dissipated - W_ext - E_0| "
      "over the largest energy so far) passes this, after its first 100 steps, is stopped as a numerical "
      "blow-up (exit 3, the last good state written): an instability that flings particles slower than the "
      "dilatational wave speed, which the speed check misses, leaves its mark here. Runs under gas loads "
      "stay below 3e-3; a white-noise velocity field, the worst case for leapfrog's measured energy, "
      "reaches 0.05-0.07 (docs/theory.md §6); 1e9: off.",
      [](Case& c, double v) { c.time.max_energy_error = v; }));
  // [fracture]
  s.push_back(boolean("fracture.enabled", "false", "Break links between particles (issue 6).",
                      [](Case& c, bool v) { c.fracture.enabled = v; }));
  s.push_back(enumeration("fracture.criterion", {"max_principal", "plastic_strain"}, "max_principal",
                          "Link-breaking criterion: maximum principal stress (the paper's) or critical "
                          "equivalent plastic strain.",
                          [](Case& c, int v) { c.fracture.criterion = static_cast<FractureCriterion>(v); }));
  s.push_back(enumeration(
      "fracture.stress", {"particle", "through_thickness"}, "particle",
      "Stress the maximum-principal criterion reads: the particle's own (the paper's), or the volume "
      "average over the particle's column through the wall (the membrane stress: the bending of a bulging "
      "flap, equal and opposite on the two faces, does not count; methods.md §2.7, docs/theory.md §6b). "
      "Members separated from the particle by a broken link are left out of its average.",
      [](Case& c, int v) { c.fracture.stress = static_cast<FractureStress>(v); }));
  s.push_back(real("fracture.threshold_factor", "3.0", positive(),
                   "Maximum-principal threshold in multiples of `material.yield_stress` (paper: 3).",
                   [](Case& c, double v) { c.fracture.threshold_factor = v; }));
  s.push_back(
      real("fracture.critical_plastic_strain", "0.12", left_open(0.0, 10.0),
           "Critical equivalent plastic strain of `criterion = \"plastic_strain\"` (6061-T6 elongation "
           "10-12 %; methods.md §2.7).",
           [](Case& c, double v) { c.fracture.critical_plastic_strain = v; }));
  s.push_back(real(
      "fracture.threshold_scatter", "0.0", closed(0.0, 0.5),
      "Relative half-width s of a random scatter of the threshold (of `threshold_factor` or of "
      "`critical_plastic_strain`): each point's threshold is the nominal one times a factor uniform on "
      "[1 - s, 1 + s], fixed for the run. The point is the wall column (`stress = \"through_thickness\"`) "
      "or the particle. 0: one threshold everywhere (the paper). Breaks the lattice's preference for crack "
      "paths along its rows and diagonals (methods.md §5 (iii)).",
      [](Case& c, double v) { c.fracture.threshold_scatter = v; }));
  s.push_back(integer("fracture.threshold_seed", "1", closed(0, 9.0e15),
                      "Seed of the threshold scatter; runs that differ only in it are an ensemble.",
                      [](Case& c, std::int64_t v) { c.fracture.threshold_seed = v; }));
  s.push_back(quantity(
      "fracture.energy", energy_per_area(), "\"0 J/m^2\"", non_negative(),
      "Fracture energy G_c of an extrinsic linear cohesive law on each crack disc (Camacho & Ortiz 1996): "
      "the "
      "links still break when the criterion holds, but the force they carried is kept and softens to zero "
      "as the crack opens, dissipating G_c per unit crack area. 0: links break at once and release their "
      "force (the paper). 6061-T6 thin sheet: 10-30 kJ/m^2 (methods.md §5).",
      [](Case& c, double v) { c.fracture.energy_J_m2 = v; }));
  s.push_back(enumeration(
      "fracture.corrected_forces", {"kinematic", "conjugate"}, "conjugate",
      "Stress a row rebuilt by fracture gathers into the nodal forces. Its deformation gradient is kept "
      "continuous as F = F_kin Fc (docs/theory.md §6b). conjugate: P Fc^T, whose work on dF_kin is exactly "
      "the material's P : dF. kinematic (the code before session 10): P itself, so the forces do the "
      "work P : dF_kin while the material stores or dissipates P : dF; the difference is an energy source "
      "(`stress_work_J` against `internal_work_J` in history.csv: 348 J by 0.59 ms on the 3 in at 70k).",
      [](Case& c, int v) { c.fracture.corrected_forces = static_cast<CorrectedForces>(v); }));
  s.push_back(enumeration(
      "fracture.cohesive_unloading", {"branch", "bounded", "exact", "mixed"}, "mixed",
      "How a cohesive tie (fracture.energy > 0) unloads when its faces close. branch: elastic, from the "
      "force the tie starts at down to zero over the unloading length q_u, which the step's stability sets;"
      " a tie that closes soon after insertion gives back up to half its force times q_u, energy no "
      "physical state held (docs/theory.md §6b; 20 J from two ties of one 140k run). bounded: the same "
      "branch, but a tie carries no force in a step where following the branch would take its net work "
      "below what it has dissipated (half its force times its largest opening, for a tie that only "
      "softened), so it gives back no more than a tie unloading to the origin stores (within the half step "
      "of force already applied); a held tie reloads from zero force at the opening where it was held, as a "
      "spring of the branch's stiffness that keeps its damage until it meets the softening line. The spring "
      "lies below the line, so a tie held and reloaded opens having taken less than G_c A (1/(1 + q_u/q_c), "
      "0.91 of it, for one held at insertion, as half the ties of a Chao run are: docs/validation.md "
      "\"Session 41\"). exact: bounded, and where the spring meets the line the line is redrawn from there "
      "to the end at which the tie has taken exactly G_c A. mixed: bounded for the ties whose q_u the "
      "step's stability lengthened past a tenth of q_c (a fifth of a Chao run's, the only ones whose branch "
      "can give back more than a tenth of G_c A, and where the sources were), branch for the rest, which "
      "give back at most a tenth of G_c A per closing and whose force is never taken off in one call. "
      "Reported per run as `fracture.cohesive.returned_J`. mixed is the default from session 43: no source "
      "tie in the regression deck's fourteen members (a few small ones, all held ties, as under bounded, on "
      "the shipped 2 in and 3 in run on to 1.2 ms), and the cracks of the branch law, where the bounded "
      "law's hold on the ordinary ties ran them further (docs/validation.md \"Session 43\"; its regression "
      "band there). bounded was the default in "
      "sessions 40-42 and branch before: a record's resolved.toml from before session 38 has no such key, "
      "so rerun it with --set fracture.cohesive_unloading='\"branch\"'; a checkpoint of sessions 40-42 "
      "continues with '\"bounded\"' (the refusal of --restart names the --set).",
      [](Case& c, int v) { c.fracture.cohesive_unloading = static_cast<CohesiveUnloading>(v); }));
  s.push_back(boolean(
      "fracture.erosion", "true",
      "Erode a particle whose material has certainly failed (any of the three limits below): it carries no "
      "stress from then on and loses its remaining links, as a fragment. Without it, particles left between "
      "opened cracks keep a full basis at det F up to 10 and plastic strains of 4, and their forces threw "
      "their neighbours out at 8-18 km/s (docs/validation.md). Reported as `solid.eroded_particles`.",
      [](Case& c, bool v) { c.fracture.erosion = v; }));
  s.push_back(real("fracture.erosion_plastic_strain", "1.0", left_open(0.0, 100.0),
                   "Erosion limit on the equivalent plastic strain. 1.0 lies above the Johnson-Cook failure "
                   "strain of 6061-T6 at every stress triaxiality >= 0 (0.47 in uniaxial tension, 0.68 in "
                   "shear; Lesuer 2000, UCRL-JC-134118) and above the true strain at fracture from its "
                   "reduction of area.",
                   [](Case& c, double v) { c.fracture.erosion_plastic_strain = v; }));
  s.push_back(real("fracture.erosion_volume_ratio", "2.0", left_open(1.0, 100.0),
                   "Erosion limit on the volume ratio: det F > r or det F < 1/r (a metal's volume changes by "
                   "p/K, under 1 % at any pressure of this problem).",
                   [](Case& c, double v) { c.fracture.erosion_volume_ratio = v; }));
  s.push_back(quantity("fracture.erosion_temperature", temperature(), "\"855 K\"", positive(),
                       "Erosion limit on the temperature: the solidus of 6061 (582 C, ASM Handbook vol. 2).",
                       [](Case& c, double v) { c.fracture.erosion_temperature_K = v; }));
  // [gas]
  s.push_back(enumeration("gas.solver", {"particles", "finite_volume"}, "particles",
                          "Rigid-tube detonation solver: meshfree Lagrangian particles (the paper's) or "
                          "MUSCL-Hancock finite volume.",
                          [](Case& c, int v) { c.gas.solver = static_cast<GasSolver>(v); }));
  s.push_back(enumeration("gas.reaction", {"cv_burn", "arrhenius"}, "cv_burn",
                          "Reaction model: Mader constant-volume burn or one-step Arrhenius.",
                          [](Case& c, int v) { c.gas.reaction = static_cast<Reaction>(v); }));
  s.push_back(
      quantity("gas.initial_pressure", pressure(), "\"100 kPa\"", closed(80e3, 180e3),
               "Initial pressure of the C2H4 + 3 O2 mixture (calibrated range of reference_data.md 2b).",
               [](Case& c, double v) { c.gas.initial_pressure_Pa = v; }));
  s.push_back(quantity("gas.initial_temperature", temperature(), "\"295 K\"", closed(295.0, 300.0),
                       "Initial temperature of the mixture (calibrated range of reference_data.md 2b).",
                       [](Case& c, double v) { c.gas.initial_temperature_K = v; }));
  s.push_back(quantity("gas.driver_length", length(), "\"1.52 m\"", non_negative(),
                       "Length of the detonation tube upstream of the specimen (Chao: 1.52 m).",
                       [](Case& c, double v) { c.gas.driver_length_m = v; }));
  s.push_back(
      boolean("gas.only", "false",
              "Gas-only run: the detonation in the rigid tube (gas.driver_length + tube.length) with its "
              "outputs and pictures, no solid. With `false` the gas runs only when `load.source = "
              "\"gas\"`.",
              [](Case& c, bool v) { c.gas.only = v; }));
  s.push_back(quantity("gas.resolution", length(), "\"1 mm\"", left_open(0.0, 0.1),
                       "Cell size (finite_volume) or initial particle spacing (particles).",
                       [](Case& c, double v) { c.gas.resolution_m = v; }));
  s.push_back(real(
      "gas.cfl", "0.8", left_open(0.0, 1.0),
      "Courant number: the fastest wave crosses this fraction of a cell or particle per step (particles with "
      "cv_burn: 0.6-0.85 only, docs/theory.md).",
      [](Case& c, double v) { c.gas.cfl = v; }));
  s.push_back(enumeration(
      "gas.ignition", {"similarity", "hot_region"}, "similarity",
      "How the detonation starts at the closed end. similarity: the CJ front already at gas.ignition_length "
      "with the Taylor-Zel'dovich wave behind it (the exact solution the run then continues: no start-up "
      "transient). hot_region: burnt gas at the fill density and gas.ignition_pressure_factor p_CJ, at rest, "
      "over gas.ignition_length (the only start before session 26; under cv_burn at factor 1 its "
      "blast decays below CJ and leaves ~1 % of the gas unburnt, docs/theory.md \"Ignition\"; arrhenius "
      "needs it, stronger).",
      [](Case& c, int v) { c.gas.ignition = static_cast<Ignition>(v); }));
  s.push_back(
      quantity("gas.ignition_length", length(), "\"20 mm\"", positive(),
               "Where the detonation starts: the CJ front's position (similarity) or the length of the "
               "hot region (hot_region) at the closed end.",
               [](Case& c, double v) { c.gas.ignition_length_m = v; }));
  s.push_back(real("gas.ignition_pressure_factor", "1.0", closed(0.1, 10.0),
                   "gas.ignition = \"hot_region\": pressure of the region in multiples of the model's p_CJ "
                   "(ignored with \"similarity\").",
                   [](Case& c, double v) { c.gas.ignition_pressure_factor = v; }));
  s.push_back(
      real("gas.burn_threshold", "2.0", closed(1.0, 10.0),
           "cv_burn: burn only where p exceeds this multiple of the fill pressure (weak pre-compression "
           "must not start burning; methods.md 3.2).",
           [](Case& c, double v) { c.gas.burn_threshold = v; }));
  s.push_back(
      real("gas.activation_energy", "25", closed(0.0, 100.0),
           "arrhenius: E_A of exp(-E_A rho/p) in units of p0/rho0 of the fill (Henrick et al.: 25-28).",
           [](Case& c, double v) { c.gas.activation_energy = v; }));
  s.push_back(quantity("gas.half_reaction_length", length(), "\"1 mm\"", positive(),
                       "arrhenius: distance behind the CJ shock where Y = 1/2 (steady ZND); sets the "
                       "pre-exponential k. Resolve it with 10-20 cells.",
                       [](Case& c, double v) { c.gas.half_reaction_length_m = v; }));
  s.push_back(
      real("gas.gamma", "0", closed(0.0, 3.0),
           "Ratio of specific heats; 0 takes the one-gamma fit of C2H4 + 3 O2 (reference_data.md 2b, "
           "exact U_CJ and p_CJ). Otherwise > 1, and q is tuned to U_CJ unless gas.heat_release is set.",
           [](Case& c, double v) { c.gas.gamma = v; }));
  s.push_back(quantity("gas.heat_release", specific_energy(), "\"0 J/kg\"", non_negative(),
                       "Heat release q; 0 takes the mixture fit.",
                       [](Case& c, double v) { c.gas.heat_release_J_kg = v; }));
  s.push_back(quantity("gas.end_time", time(), "\"0 s\"", non_negative(),
                       "End of the gas run after ignition. 0: with load.source = \"gas\", until the solid's "
                       "time.end after the front enters the specimen; gas-only, until 1.2 x the plateau's "
                       "arrival at the notch station.",
                       [](Case& c, double v) { c.gas.end_time_s = v; }));
  s.push_back(
      quantity("gas.station_spacing", length(), "\"1 mm\"", positive(),
               "Spacing of the wall-pressure stations along the specimen (the p(z, t) table; with 2 mm "
               "and 1 us the bilinear table loses 5 % of the front's peak, with 1 mm and 0.5 us 0.1 %).",
               [](Case& c, double v) { c.gas.station_spacing_m = v; }));
  s.push_back(quantity("gas.record_interval", time(), "\"0.5 us\"", positive(),
                       "Time between rows of the p(z, t) table; rows run from the front's arrival at z = 0 "
                       "for time.end.",
                       [](Case& c, double v) { c.gas.record_interval_s = v; }));
  // [output]
  s.push_back(quantity("output.interval", time(), "\"10 us\"", positive(),
                       "Simulated time between particle snapshots (VTU).",
                       [](Case& c, double v) { c.output.interval_s = v; }));
  s.push_back(quantity(
      "output.checkpoint_every", time(), "\"20 min\"", non_negative(),
      "Wall-clock time between checkpoints (`checkpoint.h5` in the output folder, replaced each time); one "
      "is "
      "also written at the end of the run and when it is stopped by SIGINT or SIGTERM. `detfrac run CASE "
      "--out DIR --restart` continues from it (a later `time.end` extends a finished run). \"0 s\": only at "
      "the end and on a stop.",
      [](Case& c, double v) { c.output.checkpoint_every_s = v; }));
  s.push_back(quantity(
      "output.ligament_interval", time(), "\"100 us\"", non_negative(),
      "With fracture and a notch: simulated time between rows of `ligament_history.csv` (each side's "
      "ligament, the fewest particles whose removal would sever it), taken at the first snapshot at or after "
      "each multiple, and at the end of each leg. Each row costs two max-flows on the particle graph, about "
      "3 s each at 140k particles (measured beside two runs on two cores); \"0 s\": at every snapshot.",
      [](Case& c, double v) { c.output.ligament_interval_s = v; }));
  {
    KeySpec k;
    k.path = "output.fields";
    k.kind = Kind::string_list;
    k.choices = kOutputFields;
    k.default_literal = "[\"displacement\", \"velocity\", \"stress\", \"damage\", \"temperature\"]";
    k.doc = "Point fields written to each VTU snapshot, besides the particle positions.";
    k.apply = [](Case& c, const Value& v) { c.output.fields = std::get<std::vector<std::string>>(v); };
    s.push_back(std::move(k));
  }
  // [path]
  s.push_back(enumeration("path.mode", {"uniaxial_stress", "uniaxial_strain", "simple_shear"},
                          "uniaxial_stress",
                          "`detfrac material`: loading path of the material point (lateral stresses zero, "
                          "lateral strains zero, or shear "
                          "F = I + gamma e_x (x) e_y).",
                          [](Case& c, int v) { c.path.mode = static_cast<PathMode>(v); }));
  s.push_back(quantity("path.strain_rate", rate(), "\"1e3 1/s\"", positive(),
                       "`detfrac material`: constant logarithmic strain rate along the loading axis (shear "
                       "rate for simple_shear).",
                       [](Case& c, double v) { c.path.strain_rate_1_s = v; }));
  s.push_back(real("path.end_strain", "0.2", left_open(0.0, 2.0),
                   "`detfrac material`: final logarithmic strain (shear gamma for simple_shear).",
                   [](Case& c, double v) { c.path.end_strain = v; }));
  s.push_back(integer("path.steps", "2000", closed(10, 1e8), "`detfrac material`: time steps along the path.",
                      [](Case& c, std::int64_t v) { c.path.steps = v; }));
  // [provenance] is written into resolved.toml so a run can be traced; it is accepted and ignored on input
  // so that resolved.toml can be run again as it is.
  for (const char* key : {"provenance.version", "provenance.git_hash", "provenance.source"}) {
    s.push_back(string(key, "", "Written by detfrac into resolved.toml; ignored on input.",
                       [](Case&, const std::string&) {}));
  }
  {
    KeySpec k;
    k.path = "provenance.overlays";
    k.kind = Kind::string_list;
    k.default_literal = "[]";
    k.doc =
        "Written by detfrac into resolved.toml: the partial decks (`--with`) merged over the case, in "
        "order; ignored on input (resolved.toml already holds their keys).";
    k.apply = [](Case&, const Value&) {};
    s.push_back(std::move(k));
  }
  return s;
}

std::vector<KeySpec> build_probe_schema() {
  using namespace units;
  std::vector<KeySpec> s;
  auto probe_key = [](KeySpec k, std::function<void(Probe&, const Value&)> set) {
    k.apply = nullptr;
    k.apply_probe = std::move(set);
    return k;
  };
  {
    KeySpec k;
    k.path = "name";
    k.kind = Kind::string;
    k.doc = "Column name in probes.csv (required, unique; letters, digits and _ only).";
    s.push_back(probe_key(k, [](Probe& p, const Value& v) { p.name = std::get<std::string>(v); }));
  }
  {
    KeySpec k;
    k.path = "z";
    k.kind = Kind::quantity;
    k.dim = length();
    k.range = non_negative();
    k.doc = "Axial position from the upstream end (required; inside the tube).";
    s.push_back(probe_key(k, [](Probe& p, const Value& v) { p.z_m = std::get<double>(v); }));
  }
  {
    KeySpec k;
    k.path = "theta";
    k.kind = Kind::quantity;
    k.dim = angle();
    k.default_literal = "\"0 deg\"";
    k.doc = "Circumferential position (the notch is at `notch.theta`).";
    s.push_back(probe_key(k, [](Probe& p, const Value& v) { p.theta_rad = std::get<double>(v); }));
  }
  {
    KeySpec k;
    k.path = "r";
    k.kind = Kind::quantity;
    k.dim = length();
    k.range = positive();
    k.doc = "Radius; defaults to the mean wall radius. Must lie in the wall.";
    s.push_back(probe_key(k, [](Probe& p, const Value& v) { p.r_m = std::get<double>(v); }));
  }
  {
    KeySpec k;
    k.path = "quantity";
    k.kind = Kind::enumeration;
    k.choices = kProbeQuantities;
    k.default_literal = "\"hoop_strain\"";
    k.doc = "What is recorded.";
    auto ch = k.choices;
    s.push_back(probe_key(k, [ch](Probe& p, const Value& v) {
      p.quantity =
          static_cast<ProbeQuantity>(std::find(ch.begin(), ch.end(), std::get<std::string>(v)) - ch.begin());
    }));
  }
  return s;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Where a value came from, for messages: "cases/x.toml:12", "--set tube.length", "default".
struct Origin {
  std::string text;
};

std::string format_number(double v) {
  return fmt::format("{:.6g}", v);
}

class Validator {
 public:
  explicit Validator(std::string source) : source_(std::move(source)) {}

  std::vector<std::string> errors;

  Origin origin_of(const toml::node& n, const std::string& path) const {
    auto it = overridden_.find(path);
    if (it != overridden_.end()) return {source_ + " (--set)"};
    // A key merged in from a partial deck (--with) carries that file's name in its source region.
    const auto& src = n.source();
    const std::string& file = src.path && !src.path->empty() ? *src.path : source_;
    if (src.begin.line > 0) return {fmt::format("{}:{}", file, src.begin.line)};
    return {file};
  }

  void mark_override(const std::string& path) { overridden_.insert(path); }
  bool is_override(const std::string& path) const {
    for (const auto& o : overridden_)
      if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0) return true;
    return false;
  }

  void error(const Origin& where, const std::string& path, const std::string& what) {
    errors.push_back(fmt::format("{}: {}: {}", where.text, path, what));
  }

  // Converts one node per its spec; returns nullopt (after recording an error) when it does not fit.
  std::optional<Value> convert(const KeySpec& spec, const toml::node& n, const std::string& path,
                               const Origin& where) {
    switch (spec.kind) {
      case Kind::quantity:
      case Kind::real: {
        double v = 0.0;
        const std::string unit = units::si_unit(spec.dim);
        const std::string example =
            spec.kind == Kind::quantity
                ? " (a number in " + unit + ", or a string with units such as " +
                      (spec.default_literal.empty() ? "\"1 " + unit + "\"" : spec.default_literal) + ")"
                : " (a number)";
        if (auto i = n.as_integer()) {
          v = static_cast<double>(i->get());
        } else if (auto f = n.as_floating_point()) {
          v = f->get();
        } else if (auto s = n.as_string(); s && spec.kind == Kind::quantity) {
          try {
            auto q = units::parse_quantity(s->get());
            // A string is how a deck carries a unit (DESIGN.md), so one without it is a unit left out, not
            // an SI value: "0.35" meant as 0.35 ms would otherwise run a thousand times longer.
            if (q.dim == units::dimensionless() && !(spec.dim == units::dimensionless())) {
              const bool bare = s->get().find_first_not_of("0123456789+-.eE \t") == std::string::npos;
              error(where, path,
                    fmt::format(
                        "\"{}\" {}; write the {} with its unit (such as {}) or as the number {} (in {})",
                        s->get(), bare ? "has no unit" : "is dimensionless", units::describe(spec.dim),
                        spec.default_literal.empty() ? "\"1 " + unit + "\"" : spec.default_literal,
                        format_number(q.value_si), unit));
              return std::nullopt;
            }
            if (!(q.dim == spec.dim)) {
              error(where, path,
                    fmt::format("expected a {} in {}, got \"{}\" which is a {}", units::describe(spec.dim),
                                unit, s->get(), units::describe(q.dim)));
              return std::nullopt;
            }
            v = q.value_si;
          } catch (const std::invalid_argument& e) {
            error(where, path, std::string(e.what()) + example);
            return std::nullopt;
          }
        } else {
          error(where, path, "expected" + example);
          return std::nullopt;
        }
        if (!std::isfinite(v)) {
          error(where, path, "must be finite");
          return std::nullopt;
        }
        if (!spec.range.contains(v)) {
          error(where, path,
                fmt::format("{} {} is out of range; allowed: {}", format_number(v),
                            spec.kind == Kind::quantity ? unit : "",
                            spec.range.describe(spec.kind == Kind::quantity ? unit : "")));
          return std::nullopt;
        }
        return Value{v};
      }
      case Kind::integer: {
        auto i = n.as_integer();
        if (!i) {
          error(where, path, "expected an integer, allowed: " + spec.range.describe(""));
          return std::nullopt;
        }
        if (!spec.range.contains(static_cast<double>(i->get()))) {
          error(where, path,
                fmt::format("{} is out of range; allowed: {}", i->get(), spec.range.describe("")));
          return std::nullopt;
        }
        return Value{static_cast<std::int64_t>(i->get())};
      }
      case Kind::boolean: {
        auto b = n.as_boolean();
        if (!b) {
          error(where, path, "expected true or false");
          return std::nullopt;
        }
        return Value{b->get()};
      }
      case Kind::enumeration: {
        auto s = n.as_string();
        if (!s || std::find(spec.choices.begin(), spec.choices.end(), s->get()) == spec.choices.end()) {
          std::string got = s ? "\"" + s->get() + "\"" : "a value that is not a string";
          std::string msg = fmt::format("{} is not allowed; allowed: {}", got, join(spec.choices, " | "));
          if (s)
            if (auto m = did_you_mean(s->get(), spec.choices))
              msg += fmt::format(" (did you mean \"{}\"?)", *m);
          error(where, path, msg);
          return std::nullopt;
        }
        return Value{s->get()};
      }
      case Kind::string: {
        auto s = n.as_string();
        if (!s) {
          error(where, path, "expected a string");
          return std::nullopt;
        }
        return Value{s->get()};
      }
      case Kind::string_list: {
        auto a = n.as_array();
        if (!a) {
          error(where, path, "expected an array of strings from: " + join(spec.choices, ", "));
          return std::nullopt;
        }
        std::vector<std::string> out;
        for (const auto& e : *a) {
          auto s = e.as_string();
          if (!s || (!spec.choices.empty() &&
                     std::find(spec.choices.begin(), spec.choices.end(), s->get()) == spec.choices.end())) {
            std::string msg =
                fmt::format("{} is not allowed; allowed: {}", s ? "\"" + s->get() + "\"" : "a non-string",
                            join(spec.choices, ", "));
            if (s)
              if (auto m = did_you_mean(s->get(), spec.choices))
                msg += fmt::format(" (did you mean \"{}\"?)", *m);
            error(where, path, msg);
            return std::nullopt;
          }
          if (std::find(out.begin(), out.end(), s->get()) == out.end()) out.push_back(s->get());
        }
        return Value{out};
      }
    }
    return std::nullopt;
  }

 private:
  std::string source_;
  std::set<std::string> overridden_;
};

// Parses "key.path=value". The value is a TOML value when it parses as one, else a bare string.
std::pair<std::vector<std::string>, toml::table> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        fmt::format("--set {}: expected key.path=value (e.g. --set tube.length=\"0.2 m\")", text));
  std::string key = text.substr(0, eq);
  std::string value = text.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  std::vector<std::string> segments;
  std::stringstream ss(key);
  for (std::string seg; std::getline(ss, seg, '.');) {
    if (seg.empty()) throw InputError(fmt::format("--set {}: empty segment in key path '{}'", text, key));
    segments.push_back(seg);
  }
  toml::table holder;
  try {
    holder = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert_or_assign("v", value);
  }
  return {segments, std::move(holder)};
}

void apply_override(toml::table& root, const std::vector<std::string>& segments, toml::table& holder,
                    const std::string& text) {
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    toml::node* n = t->get(segments[i]);
    if (!n) {
      t->insert_or_assign(segments[i], toml::table{});
      n = t->get(segments[i]);
    }
    if (!n->is_table())
      throw InputError(fmt::format("--set {}: '{}' is not a table in the deck", text, segments[i]));
    t = n->as_table();
  }
  toml::node* v = holder.get("v");
  v->visit([&](auto&& node) { t->insert_or_assign(segments.back(), std::move(node)); });
}

// Merges a partial deck into the deck: tables key by key, at any depth; any other value, arrays ([[probe]])
// included, replaces the deck's. The nodes are moved, so they keep their file and line for the messages.
void merge_overlay(toml::table& root, toml::table& overlay) {
  for (auto&& [key, node] : overlay) {
    toml::node* mine = root.get(key);
    if (mine && mine->is_table() && node.is_table()) {
      merge_overlay(*mine->as_table(), *node.as_table());
      continue;
    }
    node.visit([&](auto&& n) { root.insert_or_assign(key, std::move(n)); });
  }
}

std::string literal_of(const toml::node& n) {
  toml::table t;
  n.visit([&](auto&& node) { t.insert_or_assign("v", node); });
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::format_flags::none);
  std::string s = os.str();
  const auto eq = s.find("= ");
  s = eq == std::string::npos ? s : s.substr(eq + 2);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string section_of(const std::string& path) {
  return path.substr(0, path.find('.'));
}

void cross_check(Case& c, Validator& v, const std::map<std::string, Origin>& where) {
  auto at = [&](const std::string& key) {
    auto it = where.find(key);
    return it == where.end() ? Origin{"default"} : it->second;
  };
  const double L = c.tube.length_m;
  if (c.notch.enabled) {
    if (c.notch.depth_m > c.tube.wall_thickness_m * (1 + 1e-12))
      v.error(at("notch.depth"), "notch.depth",
              fmt::format("the notch ({} m) is deeper than the wall (tube.wall_thickness = {} m); allowed: 0 "
                          "< depth <= wall",
                          format_number(c.notch.depth_m), format_number(c.tube.wall_thickness_m)));
    if (c.notch.length_m >= L)
      v.error(at("notch.length"), "notch.length",
              fmt::format("the notch ({} m) must be shorter than the tube (tube.length = {} m)",
                          format_number(c.notch.length_m), format_number(L)));
    else if (c.notch.z_center_m - 0.5 * c.notch.length_m < 0 ||
             c.notch.z_center_m + 0.5 * c.notch.length_m > L)
      v.error(at("notch.z_center"), "notch.z_center",
              fmt::format(
                  "the notch [{}, {}] m runs past the tube ends [0, {}] m; allowed: {} <= z_center <= {} m",
                  format_number(c.notch.z_center_m - 0.5 * c.notch.length_m),
                  format_number(c.notch.z_center_m + 0.5 * c.notch.length_m), format_number(L),
                  format_number(0.5 * c.notch.length_m), format_number(L - 0.5 * c.notch.length_m)));
    if (c.notch.width_m >= std::numbers::pi * c.tube.outer_radius_m())
      v.error(at("notch.width"), "notch.width", "the notch is wider than half the outer circumference");
  }
  if (c.tube.ends == TubeEnds::spring && !where.count("tube.end_rotational_stiffness"))
    v.error(at("tube.ends"), "tube.end_rotational_stiffness",
            "tube.ends = \"spring\" needs the springs' stiffness; allowed: a rotational stiffness >= 0, "
            "e.g. tube.end_rotational_stiffness = \"2 kN m/rad\" (0 is \"pinned\")");
  if (c.tube.ends != TubeEnds::spring && c.tube.end_rotational_stiffness_N_m_per_rad != 0)
    v.error(at("tube.end_rotational_stiffness"), "tube.end_rotational_stiffness",
            "is set but tube.ends is not \"spring\", so no spring would carry it; allowed: tube.ends = "
            "\"spring\", or leave the stiffness out");
  if (c.tube.ends == TubeEnds::spring && c.boundary.downstream_velocity_m_s != 0)
    v.error(at("tube.ends"), "tube.ends",
            "\"spring\" with boundary.downstream_velocity: a pulled end cannot turn, so its spring would "
            "carry nothing; allowed with a pull: \"clamped\", \"free\", \"pinned\"");
  const double circumference = 2 * std::numbers::pi * c.tube.mean_radius_m();
  if (c.particles.spacing_m > circumference / 8 || c.particles.spacing_m > L / 4)
    v.error(
        at("particles.spacing"), "particles.spacing",
        fmt::format("{} m leaves fewer than 8 particles around or 4 along the tube; allowed: <= {} m",
                    format_number(c.particles.spacing_m), format_number(std::min(circumference / 8, L / 4))));
  if (c.time.through_wall_inertia != 1 && c.time.damping_1_s != 0)
    v.error(
        at("time.through_wall_inertia"), "time.through_wall_inertia",
        "with time.damping > 0: the damping is booked against the lumped masses; allowed with damping: 1");
  if (c.meshfree.through_wall_filter && c.material.model != MaterialModel::thermo_viscoplastic)
    v.error(at("meshfree.through_wall_filter"), "meshfree.through_wall_filter",
            "true needs material.model = \"thermo_viscoplastic\" (it edits the viscoplastic law's stored "
            "stress; the elastic law's stress is a function of F); allowed with \"elastic\": false");
  if (c.meshfree.through_wall_filter && c.particles.jitter != 0)
    v.error(at("meshfree.through_wall_filter"), "meshfree.through_wall_filter",
            "true needs particles.jitter = 0: a jittered column's members are not on one line, so a field "
            "linear in X can take any three values on them and no mode of theirs is free of work; allowed "
            "with a jittered lattice: false");
  if (c.meshfree.through_wall_filter && c.particles.layers != 3)
    v.error(at("meshfree.through_wall_filter"), "meshfree.through_wall_filter",
            fmt::format("true needs particles.layers = 3 (the mode it removes is that of three layers), not "
                        "{}; allowed with other layer counts: false",
                        c.particles.layers));
  if (c.load.venting == Venting::coupled && c.load.source != LoadSource::gas)
    v.error(at("load.venting"), "load.venting",
            "\"coupled\" vents the live gas run, so it needs load.source = \"gas\"; allowed with other "
            "sources: \"none\", \"exponential\"");
  // Measured (session 13): a Lagrangian gas particle that vents keeps losing mass while its neighbours
  // squeeze it, so its extent, and with it the gas step, falls without bound (the 3 in at 0.7 ms took one
  // solid step a second). The Eulerian cells of the finite-volume scheme let the gas flow through the vent.
  if (c.load.venting == Venting::coupled && c.gas.solver == GasSolver::particles)
    v.error(at("gas.solver"), "gas.solver",
            "\"particles\" with load.venting = \"coupled\": a venting gas particle is squeezed to nothing by "
            "its neighbours and the gas step falls without bound; allowed with coupled venting: "
            "\"finite_volume\"");
  if (c.gas.gamma != 0 && c.gas.gamma <= 1)
    v.error(at("gas.gamma"), "gas.gamma",
            fmt::format("{} is not a ratio of specific heats; allowed: 0 (the mixture fit) or (1, 3]",
                        format_number(c.gas.gamma)));
  // Measured (docs/theory.md §8): the sharp particle front burns completely under the Mader burn only when a
  // step compresses a parcel far enough; below 0.6 it runs as a weak, partly burnt wave, above 0.85 it
  // overshoots.
  if (c.gas.solver == GasSolver::particles && c.gas.reaction == Reaction::cv_burn &&
      (c.gas.cfl < 0.6 || c.gas.cfl > 0.85))
    v.error(
        at("gas.cfl"), "gas.cfl",
        fmt::format("{} with gas.solver = \"particles\" and gas.reaction = \"cv_burn\"; allowed: [0.6, 0.85] "
                    "(outside it the sharp particle front burns incompletely or overshoots; docs/theory.md "
                    "\"Gas dynamics\"), or use gas.solver = \"finite_volume\"",
                    format_number(c.gas.cfl)));
  if (c.gas.ignition_length_m < 2 * c.gas.resolution_m)
    v.error(at("gas.ignition_length"), "gas.ignition_length",
            fmt::format("{} m spans fewer than 2 cells of gas.resolution = {} m; allowed: >= {} m",
                        format_number(c.gas.ignition_length_m), format_number(c.gas.resolution_m),
                        format_number(2 * c.gas.resolution_m)));
  std::set<std::string> names;
  for (std::size_t i = 0; i < c.probes.size(); ++i) {
    auto& p = c.probes[i];
    const std::string key = fmt::format("probe[{}]", i);
    if (p.r_m == 0.0) p.r_m = c.tube.mean_radius_m();
    if (!names.insert(p.name).second)
      v.error(at(key), key + ".name", fmt::format("probe name \"{}\" is used twice", p.name));
    if (p.name.empty() || !std::all_of(p.name.begin(), p.name.end(),
                                       [](char ch) { return std::isalnum((unsigned char)ch) || ch == '_'; }))
      v.error(at(key), key + ".name",
              fmt::format("\"{}\" must be non-empty and use only letters, digits and _", p.name));
    if (p.z_m > L)
      v.error(at(key), key + ".z",
              fmt::format("{} m is outside the tube; allowed: [0, {}] m", format_number(p.z_m),
                          format_number(L)));
    if (p.r_m < c.tube.inner_radius_m || p.r_m > c.tube.outer_radius_m())
      v.error(at(key), key + ".r",
              fmt::format("{} m is outside the wall; allowed: [{}, {}] m", format_number(p.r_m),
                          format_number(c.tube.inner_radius_m), format_number(c.tube.outer_radius_m())));
  }
}

Loaded load_table(toml::table root, const std::string& source, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& overlay_names) {
  Validator v(source);
  for (const auto& o : overrides) {
    auto [segments, holder] = parse_override(o);
    std::string path = join(segments, ".");
    apply_override(root, segments, holder, o);
    v.mark_override(path);
  }

  const auto& keys = schema();
  std::map<std::string, const KeySpec*> by_path;
  std::set<std::string> sections;
  std::vector<std::string> all_paths;
  for (const auto& k : keys) {
    by_path[k.path] = &k;
    sections.insert(section_of(k.path));
    all_paths.push_back(k.path);
  }
  all_paths.push_back("probe");

  Case c;
  c.source = source;
  std::map<std::string, Origin> where;
  std::map<std::string, std::string> literal;  // resolved value literals, by path
  std::map<std::string, double> si_value;      // quantities in SI, for the comments of resolved.toml

  auto origin = [&](const toml::node& n, const std::string& path) {
    return v.is_override(path) ? Origin{source + " (--set)"} : v.origin_of(n, path);
  };

  // Unknown keys and wrong shapes first, so typos are reported even when other values are fine.
  for (const auto& [k, node] : root) {
    const std::string name(k.str());
    if (name == "probe") continue;
    if (!sections.count(name)) {
      std::string msg = "unknown section; allowed: " +
                        join(std::vector<std::string>(sections.begin(), sections.end()), ", ") + ", probe";
      std::vector<std::string> cand(sections.begin(), sections.end());
      cand.push_back("probe");
      if (auto m = did_you_mean(name, cand)) msg += fmt::format(" (did you mean '{}'?)", *m);
      v.error(origin(node, name), name, msg);
      continue;
    }
    if (!node.is_table()) {
      v.error(origin(node, name), name, "must be a table ([" + name + "])");
      continue;
    }
    for (const auto& [k2, node2] : *node.as_table()) {
      const std::string path = name + "." + std::string(k2.str());
      if (!by_path.count(path)) {
        std::string msg = "unknown key";
        std::vector<std::string> in_section;
        for (const auto& p : all_paths)
          if (section_of(p) == name) in_section.push_back(p.substr(name.size() + 1));
        if (auto m = did_you_mean(std::string(k2.str()), in_section))
          msg += fmt::format("; did you mean '{}.{}'?", name, *m);
        else if (auto m2 = did_you_mean(path, all_paths))
          msg += fmt::format("; did you mean '{}'?", *m2);
        msg += "; keys of [" + name + "]: " + join(in_section, ", ");
        v.error(origin(node2, path), path, msg);
      }
    }
  }

  for (const auto& k : keys) {
    const toml::node* n = root.at_path(k.path).node();
    std::optional<Value> val;
    if (n) {
      where[k.path] = origin(*n, k.path);
      val = v.convert(k, *n, k.path, where[k.path]);
      if (val) literal[k.path] = literal_of(*n);
    } else {
      toml::table d = toml::parse("v = " + k.default_literal);
      val = v.convert(k, *d.get("v"), k.path, Origin{"built-in default"});
      literal[k.path] = k.default_literal;
    }
    if (val) {
      k.apply(c, *val);
      if (k.kind == Kind::quantity) si_value[k.path] = std::get<double>(*val);
    }
  }

  // [[probe]]
  std::vector<std::vector<std::pair<std::string, std::string>>> probe_literals;
  if (const toml::node* pn = root.get("probe")) {
    const toml::array* arr = pn->as_array();
    if (!arr || (!arr->empty() && !arr->is_array_of_tables())) {
      v.error(origin(*pn, "probe"), "probe",
              "must be an array of tables ([[probe]] blocks, or --set probe=[{name=..., z=...}])");
    } else {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::table& t = *arr->get(i)->as_table();
        const std::string base = fmt::format("probe[{}]", i);
        const Origin o = origin(t, "probe");
        where[base] = o;
        Probe p;
        std::vector<std::pair<std::string, std::string>> lits;
        std::vector<std::string> names;
        for (const auto& k : probe_schema()) names.push_back(k.path);
        for (const auto& [k2, node2] : t) {
          std::string key(k2.str());
          if (std::find(names.begin(), names.end(), key) == names.end()) {
            std::string msg = "unknown probe key; allowed: " + join(names, ", ");
            if (auto m = did_you_mean(key, names)) msg += fmt::format(" (did you mean '{}'?)", *m);
            v.error(origin(node2, "probe"), base + "." + key, msg);
          }
        }
        for (const auto& k : probe_schema()) {
          const toml::node* n = t.get(k.path);
          std::optional<Value> val;
          if (n) {
            val = v.convert(k, *n, base + "." + k.path, origin(*n, "probe"));
            if (val) lits.emplace_back(k.path, literal_of(*n));
          } else if (!k.default_literal.empty()) {
            toml::table d = toml::parse("v = " + k.default_literal);
            val = v.convert(k, *d.get("v"), base + "." + k.path, Origin{"built-in default"});
            lits.emplace_back(k.path, k.default_literal);
          } else if (k.path != "r") {
            v.error(o, base + "." + k.path, "is required (" + k.doc + ")");
          }
          if (val) k.apply_probe(p, *val);
        }
        c.probes.push_back(p);
        probe_literals.push_back(lits);
      }
    }
  }

  if (v.errors.empty()) cross_check(c, v, where);
  if (!v.errors.empty()) {
    std::string msg = fmt::format("invalid case deck {}{} ({} problem{}):", source,
                                  overlay_names.empty() ? "" : " with " + join(overlay_names, ", "),
                                  v.errors.size(), v.errors.size() == 1 ? "" : "s");
    for (const auto& e : v.errors) msg += "\n  " + e;
    throw InputError(msg);
  }

  // resolved.toml: every key in schema order, with the SI value beside each quantity.
  std::ostringstream out;
  out << "# resolved.toml — every input of this run, defaults included (detfrac " << version() << ", "
      << git_hash() << ").\n# Run it again with: detfrac run resolved.toml\n";
  std::string current;
  for (const auto& k : keys) {
    const std::string sec = section_of(k.path);
    if (sec == "provenance") continue;
    if (sec != current) {
      out << "\n[" << sec << "]\n";
      current = sec;
    }
    out << k.path.substr(sec.size() + 1) << " = " << literal.at(k.path);
    // Every quantity carries its SI value as a comment (scripts read it: scripts/plots/report.py).
    const bool is_default = where.count(k.path) == 0;
    if (k.kind == Kind::quantity)
      out << "  # " << format_number(si_value.at(k.path)) << " " << units::si_unit(k.dim)
          << (is_default ? ", default" : "");
    else if (is_default)
      out << "  # default";
    out << "\n";
  }
  for (std::size_t i = 0; i < c.probes.size(); ++i) {
    out << "\n[[probe]]\n";
    for (const auto& [key, lit] : probe_literals[i]) out << key << " = " << lit << "\n";
    bool has_r = false;
    for (const auto& [key, lit] : probe_literals[i]) has_r = has_r || key == "r";
    if (!has_r) out << "r = " << format_number(c.probes[i].r_m) << "  # mean wall radius, m\n";
  }
  out << "\n[provenance]\nversion = \"" << version() << "\"\ngit_hash = \"" << git_hash()
      << "\"\nsource = " << literal_of(toml::value<std::string>(source)) << "\n";
  if (!overlay_names.empty()) {
    std::vector<std::string> names;  // on one line, however long (toml++ would wrap a long array)
    for (const auto& n : overlay_names) names.push_back(literal_of(toml::value<std::string>(n)));
    out << "overlays = [ " << join(names, ", ") << " ]\n";
  }
  return Loaded{std::move(c), out.str()};
}

}  // namespace

bool Range::contains(double v) const {
  if (lo && (lo_open ? v <= *lo : v < *lo)) return false;
  if (hi && (hi_open ? v >= *hi : v > *hi)) return false;
  return true;
}

std::string Range::describe(const std::string& unit) const {
  const std::string u = unit.empty() || unit == "1" ? "" : " " + unit;
  if (!lo && !hi) return "any";
  if (lo && !hi) return fmt::format("{} {}{}", lo_open ? ">" : ">=", format_number(*lo), u);
  if (!lo && hi) return fmt::format("{} {}{}", hi_open ? "<" : "<=", format_number(*hi), u);
  return fmt::format("{}{}, {}{}{}", lo_open ? "(" : "[", format_number(*lo), format_number(*hi),
                     hi_open ? ")" : "]", u);
}

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> s = build_schema();
  return s;
}

const std::vector<KeySpec>& probe_schema() {
  static const std::vector<KeySpec> s = build_probe_schema();
  return s;
}

std::optional<std::string> did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

namespace {

toml::table parse_deck(std::string_view toml_text, const std::string& source_name, const char* what) {
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("invalid {} {}:{}:{}: {}", what, source_name, e.source().begin.line,
                                 e.source().begin.column, std::string(e.description())));
  }
}

std::string read_deck(const std::filesystem::path& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("cannot read {} '{}': no such file or not readable", what, file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

Loaded load_text(std::string_view toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides) {
  return load_table(parse_deck(toml_text, source_name, "case deck"), source_name, overrides, {});
}

Loaded load_file(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                 const std::vector<std::filesystem::path>& overlays) {
  toml::table root = parse_deck(read_deck(file, "case deck"), file.string(), "case deck");
  std::vector<std::string> names;
  for (const auto& o : overlays) {
    toml::table part = parse_deck(read_deck(o, "partial deck (--with)"), o.string(), "partial deck (--with)");
    merge_overlay(root, part);
    names.push_back(o.string());
  }
  return load_table(std::move(root), file.string(), overrides, names);
}

std::string markdown_reference() {
  std::ostringstream o;
  o << "# Case deck reference\n\n"
       "<!-- generated by `detfrac deck-doc` from the schema in src/detfrac/core/deck.cpp; do not edit by "
       "hand. "
       "The test `deck_doc_in_sync` fails when this file and the parser differ. -->\n\n"
       "A case is a TOML file. Quantities are SI numbers or strings with units (`\"19.75 mm\"`, `\"275 "
       "MPa\"`, "
       "`\"0.4 ms\"`, `\"30 deg\"`, `\"2719 kg/m^3\"`, `\"896 J/(kg K)\"`); units combine with `*`, `/`, "
       "spaces, `^n` and "
       "parentheses, with the prefixes T G M k c m u n p. A string without a unit (`\"0.35\"`) is an error "
       "for a key with a dimension: write the unit, or the number (`0.35`) for SI. Temperatures are "
       "absolute (K). Unknown keys are "
       "errors. "
       "Any key can be overridden on the command line with `--set key.path=value` (the value is read as a "
       "TOML value, "
       "or as a bare string when it is not one), with the same validation.\n";
  std::string current;
  auto kind_text = [](const KeySpec& k) -> std::string {
    switch (k.kind) {
      case Kind::quantity:
        return units::describe(k.dim) + " (" + units::si_unit(k.dim) + ")";
      case Kind::real:
        return "number";
      case Kind::integer:
        return "integer";
      case Kind::boolean:
        return "boolean";
      case Kind::enumeration:
        return "string";
      case Kind::string:
        return "string";
      case Kind::string_list:
        return "array of strings";
    }
    return "";
  };
  auto allowed_text = [](const KeySpec& k) -> std::string {
    switch (k.kind) {
      case Kind::quantity:
        return k.range.describe(units::si_unit(k.dim));
      case Kind::real:
      case Kind::integer:
        return k.range.describe("");
      case Kind::boolean:
        return "true, false";
      case Kind::enumeration:
        return "`" + join(k.choices, "`, `") + "`";
      case Kind::string:
        return "any";
      case Kind::string_list:
        return k.choices.empty() ? "any" : "any of `" + join(k.choices, "`, `") + "`";
    }
    return "";
  };
  auto esc = [](std::string s) {
    std::string out;
    for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  };
  for (const auto& k : schema()) {
    const std::string sec = section_of(k.path);
    if (sec != current) {
      o << "\n## [" << sec
        << "]\n\n| key | kind (SI unit) | default | allowed | meaning |\n|---|---|---|---|---|\n";
      current = sec;
    }
    o << "| `" << k.path << "` | " << kind_text(k) << " | `"
      << esc(k.default_literal.empty() ? "\"\"" : k.default_literal) << "` | " << esc(allowed_text(k))
      << " | " << esc(k.doc) << " |\n";
  }
  o << "\n## [[probe]] (any number of blocks)\n\nEach block records one quantity at one point every step "
       "into `probes.csv` "
       "(column `time_s`, then one column per probe name).\n\n| key | kind (SI unit) | default | allowed | "
       "meaning |\n"
       "|---|---|---|---|---|\n";
  for (const auto& k : probe_schema())
    o << "| `" << k.path << "` | " << kind_text(k) << " | "
      << (k.default_literal.empty() ? std::string("required") : fmt::format("`{}`", esc(k.default_literal)))
      << " | " << esc(allowed_text(k)) << " | " << esc(k.doc) << " |\n";
  o << "\nCross-field rules: the notch must be no deeper than the wall, shorter than the tube and inside it; "
       "tube.end_rotational_stiffness is given exactly when tube.ends = \"spring\", which cannot be pulled; "
       "the spacing must "
       "leave at least 8 particles around and 4 along the tube; probes must lie in the wall and have unique "
       "names; with gas.solver = \"particles\" and gas.reaction = \"cv_burn\", gas.cfl must lie in [0.6, "
       "0.85]; "
       "gas.ignition_length must span at least 2 cells; gas.gamma is 0 or above 1.\n";
  return o.str();
}

}  // namespace detfrac::deck
