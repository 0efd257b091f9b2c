// case.hpp — the typed, validated case deck (DESIGN.md "The deck"). SI units throughout.
// Built only by deck.cpp from the schema table; every later stage reads this and never the TOML tree.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace detfrac {

enum class TubeEnds { clamped, free, pinned, spring };
enum class Basis { quadratic, linear };
enum class MaterialModel { elastic, thermo_viscoplastic };
enum class TemperatureDependence { none, seed };
enum class PathMode { uniaxial_stress, uniaxial_strain, simple_shear };
enum class LoadSource { none, static_pressure, step, cj_tz, gas, table };
// Pressure relief through opened cracks (methods.md §5 (ii)): none (the rigid-tube load everywhere, as the
// seed), or an exponential fall of the load near every separated crack link.
enum class Venting { none, exponential, coupled };
enum class FractureCriterion { max_principal, plastic_strain };
// Where the maximum-principal criterion reads the stress: at the particle, or averaged through the wall.
enum class FractureStress { particle, through_thickness };
// The stress a rebuilt (continuity-corrected) row gathers into nodal forces, F = F_kin Fc: P itself
// (kinematic; the forces then do P : dF_kin, not the material's P : dF) or P Fcᵀ, work-conjugate to F_kin.
enum class CorrectedForces { kinematic, conjugate };
// A cohesive tie's unloading (fracture/cohesive.hpp): the elastic branch of length q_u from the force the
// tie starts at (branch), or that branch held at no force while following it would take the tie's net
// work below the ½ |R| q_max it has dissipated (bounded: the second law's floor), or bounded with the
// softening line redrawn where a held tie's spring meets it, so that it opens having taken G_c A (exact),
// or bounded only for the ties whose q_u the step's stability lengthened past kUnloadFraction q_c, the
// branch for the others (mixed: a diagnostic of what the hold itself does, session 42).
enum class CohesiveUnloading { branch, bounded, exact, mixed };
// What a particle's stiffness-to-mass bound is held to by the selective mass scaling (Solid::scale_masses).
enum class MassScalingBound { own, step };
enum class GasSolver { particles, finite_volume };
enum class Reaction { cv_burn, arrhenius };
enum class Ignition { similarity, hot_region };
enum class ProbeQuantity {
  hoop_strain,
  axial_strain,
  radial_displacement,
  pressure,
  temperature,
  plastic_strain,
  effective_stress
};

struct Probe {
  std::string name;
  double z_m = 0.0;
  double theta_rad = 0.0;
  double r_m = 0.0;  // resolved to the mean wall radius when the deck leaves it out
  ProbeQuantity quantity = ProbeQuantity::hoop_strain;
};

struct Case {
  std::string source;  // the deck's path, for messages

  struct {
    std::string name, description;
  } meta;

  struct {
    double inner_radius_m, wall_thickness_m, length_m;
    TubeEnds ends;
    double end_rotational_stiffness_N_m_per_rad;  // of each end section, tube.ends = "spring"
    double outer_radius_m() const { return inner_radius_m + wall_thickness_m; }
    double mean_radius_m() const { return inner_radius_m + 0.5 * wall_thickness_m; }
  } tube{};

  struct {
    bool enabled;
    double length_m, depth_m, width_m, z_center_m, theta_rad;
  } notch{};

  struct {
    int layers;
    double spacing_m, jitter;
    std::int64_t seed;
  } particles{};

  struct {
    Basis basis;
    double support_inplane, support_thickness;  // multiples of the in-plane and layer spacings
    double stabilisation;                       // coefficient G of the MLS-residual penalty, c = G E / ds^2
    bool through_wall_filter;  // remove the through-wall mean-stress mode of 3-layer columns (theory.md §3)
  } meshfree{};

  struct {
    MaterialModel model;
    double density_kg_m3, youngs_modulus_Pa, poisson_ratio, yield_stress_Pa;
    // thermo_viscoplastic (methods.md §1.4)
    double reference_plastic_strain, hardening_exponent, rate_sensitivity, reference_strain_rate_1_s;
    double softening_delta, softening_kappa_K, reference_temperature_K, heat_capacity_J_kgK, taylor_quinney;
    double thermal_expansion_1_K, theta;
    double mean_stress_limit_Pa;  // 0: none (numerical guard, docs/theory.md §4)
    TemperatureDependence temperature_dependence;
  } material{};

  struct {
    LoadSource source;
    double pressure_Pa, ramp_s, speed_m_s, front_z0_m;
    double cj_speed_m_s, cj_pressure_Pa, gamma, initial_pressure_Pa, ignition_distance_m;
    std::string file;
    Venting venting;
    double venting_time_s, venting_distance_m;
    double discharge_coefficient;    // venting = coupled
    double flap_release_distance_m;  // 0 = off: the pressure follows the wall however far it is thrown
  } load{};

  struct {
    double radial_velocity_m_s;
  } initial{};

  struct {
    double downstream_velocity_m_s, ramp_s;
  } boundary{};

  struct {
    double end_s, safety, damping_1_s;
    double max_step_reduction;  // after fracture; beyond it, selective mass scaling (Solid)
    MassScalingBound mass_scaling_bound;
    // Inertia of each wall column's relative (through-wall) motion in multiples of the physical one; the
    // column's translation keeps its mass (Olovsson et al. 2005 selective mass scaling; Solid).
    double through_wall_inertia;
    // A run whose energy balance error |KE + U + W_diss − W_ext − E_0| / scale passes this is stopped as a
    // numerical blow-up (Solid::check_state): an instability that flings particles below the wave speed.
    double max_energy_error;
  } time{};

  struct {
    bool enabled;
    FractureCriterion criterion;
    FractureStress stress;
    double threshold_factor;
    double critical_plastic_strain;
    // Relative half-width of the uniform scatter of each wall point's threshold, and its seed
    // (fracture/strength.hpp); 0: every point has the nominal threshold.
    double threshold_scatter;
    std::int64_t threshold_seed;
    double energy_J_m2;  // G_c of the cohesive law; 0: links break at once (the paper)
    CorrectedForces corrected_forces;
    CohesiveUnloading cohesive_unloading;
    // Erosion: a particle whose material has certainly failed carries no stress and is cut loose (Solid).
    bool erosion;
    double erosion_plastic_strain, erosion_volume_ratio, erosion_temperature_K;
  } fracture{};

  struct {
    GasSolver solver;
    Reaction reaction;
    Ignition ignition;
    double initial_pressure_Pa, initial_temperature_K, driver_length_m;
    bool only;  // a gas-only run: the detonation in the rigid tube, no solid
    double resolution_m, cfl, ignition_length_m, ignition_pressure_factor, burn_threshold;
    double activation_energy, half_reaction_length_m;  // arrhenius: E_A in units of p0/rho0; L_1/2
    double gamma, heat_release_J_kg;                   // 0: the C2H4 + 3 O2 one-gamma fit
    double end_time_s;                                 // 0: automatic
    double station_spacing_m, record_interval_s;
  } gas{};

  struct {
    double interval_s;
    double checkpoint_every_s;   // wall-clock time between checkpoint files (0: only at the end or a stop)
    double ligament_interval_s;  // simulated time between rows of ligament_history.csv (0: every frame)
    std::vector<std::string> fields;
  } output{};

  struct {
    PathMode mode;
    double strain_rate_1_s, end_strain;
    std::int64_t steps;
  } path{};  // `detfrac material`: the loading path of one material point

  std::vector<Probe> probes;
};

}  // namespace detfrac
