#pragma once
// How both odometry filters split a prediction over dt (paper, "Filtering": X_{k+1} = X_k +
// R3(theta_k) U_k dt): steps of at most max_step, and at most kMaxPredictionSteps of them. Without
// the bound one sample stamped far ahead (a corrupt or stepped clock, 1e7 s) took minutes of steps,
// and from about 4.5e15 s `dt -= h` no longer changed dt at all.

#include <algorithm>

namespace ilm::detail {

constexpr int kMaxPredictionSteps = 1000;

/// Calls step(h) for the pieces h of dt (their sum is dt; none for dt <= 0).
template <typename Step>
void for_each_prediction_step(double dt, double max_step, const Step& step) {
  const double h_max = std::max(max_step > 0.0 ? max_step : dt, dt / kMaxPredictionSteps);
  for (int i = 0; i < kMaxPredictionSteps && dt > 0.0; ++i) {
    const double h = i + 1 == kMaxPredictionSteps ? dt : std::min(dt, h_max);
    step(h);
    dt -= h;
  }
}

}  // namespace ilm::detail
