// Theodorsen's function, Jones' approximation and the Theodorsen–Garrick flap functions.
#include "engine/rotor/aero/theodorsen.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

std::complex<double> TheodorsenFunction(double k) {
  if (!(k >= 0.0) || !std::isfinite(k)) {
    throw InputError(OptionMessage("TheodorsenFunction.k", OptionValue(k),
                                   "the reduced frequency must be finite and >= 0"));
  }
  if (k == 0.0) return {1.0, 0.0};
  const double j0 = std::cyl_bessel_j(0.0, k);
  const double j1 = std::cyl_bessel_j(1.0, k);
  const double y0 = std::cyl_neumann(0.0, k);
  const double y1 = std::cyl_neumann(1.0, k);
  // H_n^(2)(k) = J_n(k) − i Y_n(k).
  const std::complex<double> h0(j0, -y0);
  const std::complex<double> h1(j1, -y1);
  const std::complex<double> i(0.0, 1.0);
  return h1 / (h1 + i * h0);
}

std::complex<double> JonesTheodorsenApproximation(double k) {
  const std::complex<double> s(0.0, k);
  return 1.0 - kJonesA1 * s / (s + kJonesB1) - kJonesA2 * s / (s + kJonesB2);
}

double JonesWagnerFunction(double s) {
  return 1.0 - kJonesA1 * std::exp(-kJonesB1 * s) - kJonesA2 * std::exp(-kJonesB2 * s);
}

TheodorsenFlapFunctions ComputeTheodorsenFlapFunctions(double c, double a) {
  if (!(c >= -1.0 && c <= 1.0)) {
    throw InputError(OptionMessage("ComputeTheodorsenFlapFunctions.c", OptionValue(c),
                                   "the hinge must be in [-1, 1] semichords"));
  }
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double ac = std::acos(c);
  TheodorsenFlapFunctions t;
  t.t1 = -s * (2.0 + c * c) / 3.0 + c * ac;
  t.t2 = c * (1.0 - c * c) - s * (1.0 + c * c) * ac + c * ac * ac;
  t.t3 = -(0.125 + c * c) * ac * ac + 0.25 * c * s * ac * (7.0 + 2.0 * c * c) -
         0.125 * (1.0 - c * c) * (5.0 * c * c + 4.0);
  t.t4 = -ac + c * s;
  t.t5 = -(1.0 - c * c) - ac * ac + 2.0 * c * s * ac;
  t.t7 = -(0.125 + c * c) * ac + 0.125 * c * s * (7.0 + 2.0 * c * c);
  t.t8 = -s * (2.0 * c * c + 1.0) / 3.0 + c * ac;
  t.t9 = 0.5 * (s * s * s / 3.0 + a * t.t4);
  t.t10 = s + ac;
  t.t11 = ac * (1.0 - 2.0 * c) + s * (2.0 - c);
  t.t12 = s * (2.0 + c) - ac * (2.0 * c + 1.0);
  t.t13 = 0.5 * (-t.t7 - (c - a) * t.t1);
  return t;
}

}  // namespace rotorstudy::rotor
