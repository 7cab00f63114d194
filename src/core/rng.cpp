#include "active_pose_estimation/core/rng.h"

#include <array>
#include <cmath>

namespace ape {

namespace {

// The ziggurat of the standard normal density f(x) = exp(-x^2 / 2) (unnormalised): 128 layers
// of equal area v. Layer 0 is the base, of width x[0] = v / f(r), whose part beyond r is the
// tail; layer i (1 <= i < 128) is the box [0, x[i]] x [f(x[i]), f(x[i+1])], x[128] = 0. r and v
// are the figures of Marsaglia and Tsang for 128 layers (they make the top layer close).
constexpr int kLayers = 128;
constexpr double kR = 3.442619855899;
constexpr double kV = 9.91256303526217e-3;

struct Ziggurat {
  std::array<double, kLayers + 1> x{};
  std::array<double, kLayers> ratio{};  // x[i + 1] / x[i]: below it a sample is inside the box
  Ziggurat() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    x[kLayers] = 0.0;
    for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};

const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}

}  // namespace

double Rng::normal() {
  const Ziggurat& z = ziggurat();
  for (;;) {
    const uint64_t bits = (*this)();
    const int layer = static_cast<int>(bits & (kLayers - 1));     // bits 0..6
    const double u = 2.0 * ((bits >> 11) * 0x1.0p-53) - 1.0;       // bits 11..63, [-1, 1)
    if (std::fabs(u) < z.ratio[layer]) return u * z.x[layer];      // inside the layer's box
    if (layer == 0) {
      // The tail beyond r (Marsaglia 1964): x = -log(u1) / r, accepted if -2 log(u2) > x^2.
      double t, y;
      do {
        t = -std::log(1.0 - uniform01()) / kR;  // 1 - [0, 1): no log(0)
        y = -std::log(1.0 - uniform01());
      } while (2.0 * y < t * t);
      return u < 0 ? -(kR + t) : kR + t;
    }
    // The wedge between the box and the curve: accept under f.
    const double xs = u * z.x[layer];
    const double f0 = std::exp(-0.5 * (z.x[layer] * z.x[layer] - xs * xs));
    const double f1 = std::exp(-0.5 * (z.x[layer + 1] * z.x[layer + 1] - xs * xs));
    if (f1 + uniform01() * (f0 - f1) < 1.0) return xs;
  }
}

}  // namespace ape
