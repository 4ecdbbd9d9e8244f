#include "covsim/core/geometry.hpp"

#include <cmath>

namespace covsim {

double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * kPi;
  double w = std::fmod(a + kPi, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  // fmod maps a = pi to -pi; the convention here is (-pi, pi].
  w -= kPi;
  return w == -kPi ? kPi : w;
}

}  // namespace covsim
