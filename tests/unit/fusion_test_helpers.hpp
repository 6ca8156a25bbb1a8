#pragma once
// Shared by the fusion filters' tests: readable outcome names, an event stream of a curving walk,
// and the oracle a filter is held against (a plain PoseEkf fed the events in stamp order).

#include <algorithm>
#include <ostream>
#include <random>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "test_helpers.hpp"

namespace ilm {

inline void PrintTo(FusionOutcome o, std::ostream* os) {
  const char* names[] = {"Predicted", "Applied",   "Gated",  "Reset",
                         "TooOld",    "Backwards", "Jumped", "Invalid"};
  const int i = static_cast<int>(o);
  *os << (i >= 0 && i < 8 ? names[i] : "FusionOutcome(?)");
}

}  // namespace ilm

namespace ilm::test {

/// One input of a fusion filter in a test's stream, with the true pose at its stamp.
struct WalkEvent {
  double t;
  bool is_estimate;
  Odometry u;
  Pose2 z;
  Pose2 truth;  ///< at t
};

/// `seconds` of a curving walk: odometry at 100 Hz (forward speed with uniform +-`odometry_noise`
/// [m/s]) and estimates of the true pose every 0.1 s, the first at 0.25 s, with uniform
/// +-`estimate_noise` [m] (and a fifth of it [rad]).
inline std::vector<WalkEvent> curving_walk(double seconds, double odometry_noise, double estimate_noise,
                                           unsigned seed = kDefaultSeed) {
  std::mt19937 rng = make_rng(seed);
  std::vector<WalkEvent> events;
  Pose2 truth{1.0, -2.0, 0.3};
  const Odometry u{0.5, 0.05, 0.4};
  const int steps = static_cast<int>(seconds * 100.0 + 0.5);
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.01 * k;
    const Odometry measured{u.v_forward + uniform(rng, -odometry_noise, odometry_noise), u.v_side,
                            u.yaw_rate};
    events.push_back({t, false, measured, {}, truth});
    if (k % 10 == 5 && k > 20) {
      const double e = estimate_noise;
      const Pose2 z{truth.x + uniform(rng, -e, e), truth.y + uniform(rng, -e, e),
                    truth.theta + uniform(rng, -e / 5.0, e / 5.0)};
      events.push_back({t, true, {}, z, truth});
    }
    truth = truth.compose({u.v_forward * 0.01, u.v_side * 0.01, u.yaw_rate * 0.01});
  }
  return events;
}

/// Delivers the events with every estimate `delay` seconds late (right after the odometry sample at
/// its stamp + delay), the remaining estimates at the end; `after_odometry(t)` runs after each
/// odometry sample and its estimates. Returns the number of outcomes that were not expected.
template <typename Fusion, typename AfterOdometry>
int deliver_late(Fusion& fusion, const std::vector<WalkEvent>& events, double delay, const Eigen::Matrix3d& r,
                 AfterOdometry after_odometry) {
  std::vector<WalkEvent> pending;
  int unexpected = 0;
  for (const WalkEvent& e : events) {
    if (e.is_estimate) {
      pending.push_back(e);
      continue;
    }
    unexpected += fusion.add_odometry(e.t, e.u) == FusionOutcome::Predicted ? 0 : 1;
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->t + delay > e.t + 1e-9) {
        ++it;
        continue;
      }
      const FusionOutcome o = fusion.add_estimate(it->t, it->z, r);
      unexpected += o == FusionOutcome::Applied || o == FusionOutcome::Reset ? 0 : 1;
      it = pending.erase(it);
    }
    after_odometry(e);
  }
  for (const WalkEvent& e : pending) fusion.add_estimate(e.t, e.z, r);
  return unexpected;
}

template <typename Fusion>
int deliver_late(Fusion& fusion, const std::vector<WalkEvent>& events, double delay,
                 const Eigen::Matrix3d& r) {
  return deliver_late(fusion, events, delay, r, [](const WalkEvent&) {});
}

/// The oracle: a plain PoseEkf fed `events` in stamp order (zero-order hold odometry: a sample's
/// velocity until the next event; an estimate after odometry of the same stamp), corrected with `r`.
inline PoseEkf stamp_order_ekf(std::vector<WalkEvent> events, const Eigen::Matrix3d& r) {
  std::stable_sort(events.begin(), events.end(),
                   [](const WalkEvent& a, const WalkEvent& b) { return a.t < b.t; });
  PoseEkf ekf;
  Odometry u;
  bool have_u = false;
  double t_prev = 0.0;
  for (const WalkEvent& e : events) {
    if (have_u) ekf.predict(u, e.t - t_prev);
    t_prev = e.t;
    if (e.is_estimate) {
      ekf.correct(e.z, r);
    } else {
      u = e.u;
      have_u = true;
    }
  }
  return ekf;
}

}  // namespace ilm::test
