// cj.cpp — see cj.hpp.
#include "detfrac/gas/cj.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "detfrac/core/errors.hpp"

namespace detfrac::gas {

CjState cj_state(const Eos& eos, double p0, double rho0) {
  const double g = eos.gamma;
  const double a0sq = g * p0 / rho0;
  const double H = (g * g - 1) * eos.q_J_kg / (2 * a0sq);
  const double M = std::sqrt(1 + H) + std::sqrt(H);
  CjState s;
  s.U_m_s = M * std::sqrt(a0sq);
  s.p_Pa = p0 * (1 + g * M * M) / (g + 1);
  s.rho_kg_m3 = rho0 * (g + 1) * M * M / (1 + g * M * M);
  s.u_m_s = s.U_m_s * (1 - rho0 / s.rho_kg_m3);
  return s;
}

Eos calibrate(double U, double p_cj, double p0, double rho0) {
  const double g = (1 + rho0 * U * U / p0) / (p_cj / p0) - 1;
  if (!(g > 1))
    throw InputError(fmt::format(
        "gas: no one-gamma gas has U_CJ = {:.6g} m/s and p_CJ = {:.6g} Pa at p0 = {:.6g} Pa, rho0 = {:.6g} "
        "kg/m^3 (gamma = {:.4g} <= 1)",
        U, p_cj, p0, rho0, g));
  const double a0sq = g * p0 / rho0;
  const double M = U / std::sqrt(a0sq);
  const double sqrtH = (M * M - 1) / (2 * M);
  return {g, 2 * a0sq * sqrtH * sqrtH / (g * g - 1)};
}

load::CjTaylor taylor_zeldovich(const CjState& cj, const Eos& eos, double p0) {
  return load::CjTaylor{cj.U_m_s, cj.p_Pa, eos.gamma, p0};
}

namespace {
// reference_data.md §2 (equilibrium CJ of C2H4 + 3 O2, GRI30_highT): U_CJ [m/s], p_CJ [Pa].
constexpr std::array<double, 5> kP1 = {80e3, 100e3, 120e3, 150e3, 180e3};
// Full precision from reference_data.json (cj_states_C2H4_3O2).
constexpr std::array<double, 5> kU295 = {2363.0923, 2373.8303, 2382.6117, 2393.3630, 2402.1457};
constexpr std::array<double, 5> kPcj295 = {2.6801128e6, 3.3780739e6, 4.0812008e6, 5.1437619e6, 6.2140982e6};
constexpr std::array<double, 5> kU300 = {2362.0434, 2372.7870, 2381.5735, 2392.3314, 2401.1199};
constexpr std::array<double, 5> kPcj300 = {2.6338653e6, 3.3198032e6, 4.0108218e6, 5.0550923e6, 6.1070119e6};

double interp(const std::array<double, 5>& y, double p0) {
  std::size_t i = 0;
  while (i + 2 < kP1.size() && p0 > kP1[i + 1]) ++i;
  const double f = (p0 - kP1[i]) / (kP1[i + 1] - kP1[i]);
  return (1 - f) * y[i] + f * y[i + 1];
}
}  // namespace

Mixture c2h4_3o2(double p0, double T0, double gamma_override, double q_override) {
  if (p0 < 80e3 * (1 - 1e-12) || p0 > 180e3 * (1 + 1e-12))
    throw InputError(fmt::format(
        "gas.initial_pressure: {:.6g} Pa is outside the calibrated range of C2H4 + 3 O2; allowed: [80000, "
        "180000] Pa (reference_data.md 2b)",
        p0));
  if (T0 < 295 - 1e-9 || T0 > 300 + 1e-9)
    throw InputError(fmt::format(
        "gas.initial_temperature: {:.6g} K is outside the calibrated range of C2H4 + 3 O2; allowed: [295, "
        "300] K (reference_data.md 2b)",
        T0));
  Mixture m;
  m.p0_Pa = p0;
  m.T0_K = T0;
  m.rho0_kg_m3 = p0 * kMolarMassC2H4_3O2_kg_mol / (kGasConstant_J_molK * T0);
  const double f = (T0 - 295) / 5;
  const double U = (1 - f) * interp(kU295, p0) + f * interp(kU300, p0);
  const double pcj = (1 - f) * interp(kPcj295, p0) + f * interp(kPcj300, p0);
  if (gamma_override > 0 && q_override > 0) {
    m.eos = {gamma_override, q_override};
  } else if (gamma_override > 0) {
    // q from U alone: U = a0(√(1+H) + √H) → H = ((M² − 1)/(2M))², q = 2a0²H/(γ² − 1).
    const double g = gamma_override, a0sq = g * p0 / m.rho0_kg_m3, M = U / std::sqrt(a0sq);
    if (!(M > 1))
      throw InputError(fmt::format("gas.gamma: {:.6g} gives a sound speed above U_CJ = {:.6g} m/s", g, U));
    const double sqrtH = (M * M - 1) / (2 * M);
    m.eos = {g, 2 * a0sq * sqrtH * sqrtH / (g * g - 1)};
  } else {
    m.eos = calibrate(U, pcj, p0, m.rho0_kg_m3);
    if (q_override > 0) m.eos.q_J_kg = q_override;
  }
  m.cj = cj_state(m.eos, p0, m.rho0_kg_m3);
  return m;
}

ZndPoint znd_state(const Eos& eos, double p0, double rho0, double D, double Y) {
  const double g = eos.gamma, v0 = 1 / rho0, m = rho0 * D;
  const double P = p0 + m * m * v0;
  const double H0 = g * p0 * v0 / (g - 1) + 0.5 * D * D + (1 - Y) * eos.q_J_kg;
  const double a = m * m * (g + 1) / (2 * (g - 1)), b = g * P / (g - 1);
  const double disc = std::max(0.0, b * b - 4 * a * H0);
  const double v = (b - std::sqrt(disc)) / (2 * a);  // the compressed (strong) root
  return {1 / v, P - m * m * v, D - m * v, m * v};
}

double arrhenius_k_for_half_length(const Eos& eos, double p0, double rho0, double ea, double L_half) {
  // dx/dY = −w/(kY exp(−E_A ρ/p)) behind the shock, so k L½ = ∫_{½}^{1} w exp(E_A ρ/p)/Y dY (Simpson).
  const double D = cj_state(eos, p0, rho0).U_m_s;
  const int n = 4000;
  const double h = 0.5 / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double Y = 0.5 + i * h;
    const ZndPoint z = znd_state(eos, p0, rho0, D, Y);
    const double f = z.w_m_s * std::exp(ea * z.rho_kg_m3 / z.p_Pa) / Y;
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / 3 / L_half;
}

}  // namespace detfrac::gas
