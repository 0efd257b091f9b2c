// elastic.hpp — compressible Neo-Hookean solid, the elastic law of the total-Lagrangian solver:
//   ψ(F) = μ/2 (tr C − 3 − 2 ln J) + λ/2 (ln J)²,   P = μ (F − F⁻ᵀ) + λ ln J F⁻ᵀ
// (Bonet & Wood, Nonlinear Continuum Mechanics for FE Analysis, eq. 6.27/6.28). It reduces to Hooke's
// law at small strain, is objective and stays well-posed in compression (St Venant–Kirchhoff does not).
// Point-wise: no loops over particles.
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace detfrac::material {

struct NeoHookean {
  double mu_Pa = 0, lambda_Pa = 0;

  static NeoHookean from_young(double E_Pa, double nu) {
    return {E_Pa / (2 * (1 + nu)), E_Pa * nu / ((1 + nu) * (1 - 2 * nu))};
  }

  // Returns false (and leaves P untouched) when det F <= 0: the material point has inverted.
  bool first_piola(const Eigen::Matrix3d& F, Eigen::Matrix3d& P) const {
    const double J = F.determinant();
    if (!(J > 0)) return false;
    const Eigen::Matrix3d FinvT = F.inverse().transpose();
    P = mu_Pa * (F - FinvT) + lambda_Pa * std::log(J) * FinvT;
    return true;
  }

  double energy_density(const Eigen::Matrix3d& F) const {
    const double J = F.determinant();
    const double lnJ = std::log(J);
    return 0.5 * mu_Pa * ((F.transpose() * F).trace() - 3 - 2 * lnJ) + 0.5 * lambda_Pa * lnJ * lnJ;
  }

  // Dilatational wave speed at the reference state, for time-step bounds.
  double wave_speed(double rho) const { return std::sqrt((lambda_Pa + 2 * mu_Pa) / rho); }
};

}  // namespace detfrac::material
