#include "localize_session.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ilm/recording/jsonl_log.hpp"

namespace ilm {
namespace {

nlohmann::json frame_output(double t, const TrackUpdate& u, const std::optional<Pose2>& pose) {
  nlohmann::json matches = nlohmann::json::array();
  for (const Match& m : u.result.matches) matches.push_back({m.observation, m.landmark});
  nlohmann::json j = {{"t", t},
                      {"status", std::string(to_string(u.result.status))},
                      {"state", std::string(to_string(u.state))},
                      {"mean_error", u.result.mean_error},
                      {"iterations", u.result.iterations},
                      {"inliers", u.result.inliers},
                      {"matches", std::move(matches)}};
  // x, y, theta: the frame's estimate when it was accepted, otherwise the pose the localizer holds
  // (null before the first fix), so every line can be plotted.
  const std::optional<Pose2> shown = u.accepted ? std::optional<Pose2>(u.result.pose) : pose;
  j["x"] = shown ? nlohmann::json(shown->x) : nlohmann::json(nullptr);
  j["y"] = shown ? nlohmann::json(shown->y) : nlohmann::json(nullptr);
  j["theta"] = shown ? nlohmann::json(shown->theta) : nlohmann::json(nullptr);
  if (u.accepted) {
    const Eigen::Matrix3d& c = u.result.covariance;
    j["covariance"] = {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
  }
  if (u.candidates.size() > 1) {
    nlohmann::json candidates = nlohmann::json::array();
    for (const Candidate& c : u.candidates) candidates.push_back(recording::to_json(c.pose));
    j["candidates"] = std::move(candidates);  // mirrored poses the frame cannot tell apart
  }
  return j;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Feeds the log's records to the callbacks: odometry and frames (a camera frame once projected
/// into landmarks); other records are skipped. A JSON-lines log is read line by line, its malformed
/// lines reported and counted; an MCAP recording's records come decoded (ilm_mcap_log).
template <typename OnOdometry, typename OnFrame>
void read_log(const LogInput& input, SessionSummary& summary, camera::FrameProjector& projector,
              OnOdometry on_odometry, OnFrame on_frame) {
  recording::FrameRecord projected;
  double projection_seconds = 0.0;
  const auto dispatch = [&](const recording::Record& record, const auto& where) {
    if (record.kind == recording::Record::Kind::Odometry) {
      ++summary.odometry_samples;
      on_odometry(record.odometry);
    } else if (record.kind == recording::Record::Kind::Frame) {
      ++summary.frames;
      on_frame(record.frame);
    } else if (record.kind == recording::Record::Kind::CameraFrame) {
      const auto start = std::chrono::steady_clock::now();
      const auto error = projector.project(record.camera_frame.frame, projected.landmarks);
      projection_seconds += seconds_since(start);
      if (error) {
        ++summary.malformed_lines;
        spdlog::warn("{}: skipped camera frame: {}", where(), *error);
        return;
      }
      projected.t = record.camera_frame.t;
      projected.ground_truth = record.camera_frame.ground_truth;
      ++summary.frames;
      ++summary.camera_frames;
      on_frame(projected);
    }
  };
  if (input.records) {
    for (std::size_t i = 0; i < input.records->size(); ++i)
      dispatch((*input.records)[i], [&] { return input.source + ": record " + std::to_string(i + 1); });
  } else {
    recording::Record record;
    std::string line;
    long line_number = 0;
    while (std::getline(*input.in, line)) {
      ++line_number;
      if (const auto error = recording::parse_line(line, record)) {
        ++summary.malformed_lines;
        spdlog::warn("{}:{}: skipped malformed line: {}", input.source, line_number, *error);
        continue;
      }
      dispatch(record, [&] { return input.source + ":" + std::to_string(line_number); });
    }
  }
  summary.projection = projector.counts();
  summary.mean_projection_us =
      summary.camera_frames ? 1e6 * projection_seconds / static_cast<double>(summary.camera_frames) : 0.0;
}

nlohmann::json amcl_output(const AmclEstimate& e) {
  const Eigen::Matrix3d& c = e.covariance;
  return {{"t", e.time},
          {"status", std::string(to_string(e.status))},
          {"solver", "amcl"},
          {"x", e.pose.x},
          {"y", e.pose.y},
          {"theta", e.pose.theta},
          {"covariance", {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)}},
          {"clusters", e.clusters},
          {"best_cluster_weight", e.best_cluster_weight},
          {"effective_sample_size", e.effective_sample_size},
          {"resampled", e.resampled},
          {"injected", e.injected}};
}

}  // namespace

namespace {

std::unique_ptr<PoseFusion> make_fusion(const EkfConfig& ekf_config,
                                        const std::optional<PoseFusionConfig>& filter) {
  if (filter) return make_pose_fusion(*filter);
  return std::make_unique<InOrderEkfFusion>(ekf_config);
}

}  // namespace

LocalizeSession::LocalizeSession(const FieldMap& map, const IlmConfig& config,
                                 const TrackerConfig& tracker_config, const EkfConfig& ekf_config,
                                 std::optional<Pose2> initial, FusionMode fusion,
                                 const std::optional<PoseFusionConfig>& filter, const CameraInput& camera)
    : localizer_(map, config, tracker_config, fusion, make_fusion(ekf_config, filter)),
      projector_(camera.projection, camera.robot) {
  if (filter)
    filter_name_ = filter->filter == FusionFilter::Particle ? "particle filter" : "EKF (delayed fusion)";
  // A user-given start is trusted to about half a metre and 0.3 rad.
  const Eigen::Matrix3d initial_covariance = Eigen::Vector3d(0.25, 0.25, 0.1).asDiagonal();
  if (initial) localizer_.set_pose(*initial, initial_covariance, 0.0);
}

SessionSummary LocalizeSession::run(const LogInput& input, std::ostream& out) {
  SessionSummary summary;
  summary.fusion_filter = filter_name_;
  double solve_seconds = 0.0;
  const auto on_odometry = [&](const recording::OdometryRecord& r) {
    localizer_.add_odometry(r.t, r.odometry);
  };
  const auto on_frame = [&](const recording::FrameRecord& frame) {
    const auto start = std::chrono::steady_clock::now();
    const TrackUpdate& u = localizer_.add_frame(frame.t, frame.landmarks);
    solve_seconds += seconds_since(start);

    const std::optional<Pose2> fused = localizer_.fused_pose();
    nlohmann::json j = frame_output(frame.t, u, localizer_.tracker().pose());
    if (fused) j["fused"] = recording::to_json(*fused);
    out << j.dump() << '\n';

    ++summary.statuses[std::string(to_string(u.result.status))];
    if (frame.ground_truth) {
      if (u.accepted) summary.ilm.add(u.result.pose, *frame.ground_truth);
      if (fused) summary.fused.add(*fused, *frame.ground_truth);
    }
  };
  read_log(input, summary, projector_, on_odometry, on_frame);
  summary.fusion = localizer_.fusing();
  summary.mean_solve_us = summary.frames ? 1e6 * solve_seconds / static_cast<double>(summary.frames) : 0.0;
  return summary;
}

AmclSession::AmclSession(const FieldMap& map, const AmclConfig& config, std::optional<Pose2> initial,
                         const CameraInput& camera)
    : amcl_(map, config), projector_(camera.projection, camera.robot) {
  if (initial) amcl_.initialize_around(*initial);  // otherwise the rules' start on the own touch lines
}

SessionSummary AmclSession::run(const LogInput& input, std::ostream& out) {
  SessionSummary summary;
  summary.amcl = true;
  double frame_seconds = 0.0, motion_seconds = 0.0;
  bool converged = false;
  const auto on_odometry = [&](const recording::OdometryRecord& r) {
    const auto start = std::chrono::steady_clock::now();
    amcl_.add_odometry(r.t, r.odometry);
    motion_seconds += seconds_since(start);
  };
  const auto on_frame = [&](const recording::FrameRecord& frame) {
    // Time of the frame: the motion update up to its stamp, the measurement update, resampling and
    // the cluster estimate.
    const auto start = std::chrono::steady_clock::now();
    const AmclEstimate& e = amcl_.add_frame(frame.t, frame.landmarks);
    frame_seconds += seconds_since(start);
    out << amcl_output(e).dump() << '\n';
    ++summary.statuses[std::string(to_string(e.status))];
    // Like the fused ILM pose, which exists from the first fix on: every frame from the first ok one.
    converged = converged || e.status == AmclStatus::Ok;
    if (frame.ground_truth && converged) summary.amcl_pose.add(e.pose, *frame.ground_truth);
  };
  read_log(input, summary, projector_, on_odometry, on_frame);
  summary.mean_solve_us = summary.frames ? 1e6 * frame_seconds / static_cast<double>(summary.frames) : 0.0;
  summary.mean_motion_us =
      summary.odometry_samples ? 1e6 * motion_seconds / static_cast<double>(summary.odometry_samples) : 0.0;
  return summary;
}

void print_summary(const SessionSummary& s, std::ostream& out) {
  const auto percent = [&](long n) {
    return s.frames ? 100.0 * static_cast<double>(n) / static_cast<double>(s.frames) : 0.0;
  };
  const long ok = s.statuses.count("ok") ? s.statuses.at("ok") : 0;
  out << "ilm-localize: " << s.frames << " frames, " << ok << " localized (" << percent(ok) << " %), "
      << s.malformed_lines << " malformed lines skipped, " << s.odometry_samples << " odometry samples\n";
  out << "  statuses:";
  for (const auto& [status, n] : s.statuses) out << ' ' << status << '=' << n;
  out << "\n  mean time per frame: " << s.mean_solve_us << " us\n";
  if (s.amcl) out << "  mean time per odometry sample (aMCL motion update): " << s.mean_motion_us << " us\n";
  if (s.camera_frames > 0) {
    const camera::ProjectionCounts& p = s.projection;
    out << "  camera frames: " << s.camera_frames << ", " << p.projected + p.refused_total() << " pixels, "
        << p.projected << " projected; refused:";
    for (int r = 0; r < camera::kRefusalCount; ++r)
      out << ' ' << camera::to_string(static_cast<camera::Refusal>(r)) << '=' << p.refused[r];
    out << "; mean projection time per camera frame: " << s.mean_projection_us << " us\n";
  }
  const auto print_accuracy = [&](const char* name, const AccuracyStats& a) {
    if (a.count() == 0) return;
    out << "  " << name << " vs ground truth over " << a.count() << " frames: position RMSE "
        << a.position_rmse() << " m (max " << a.max_position() << " m), heading RMSE "
        << a.heading_rmse() * 180.0 / M_PI << " deg (max " << a.max_heading() * 180.0 / M_PI << " deg)\n";
  };
  print_accuracy("ILM per frame", s.ilm);
  if (s.amcl) print_accuracy("aMCL (heaviest cluster, from its first ok frame)", s.amcl_pose);
  if (s.fusion) print_accuracy(("ILM + odometry " + s.fusion_filter).c_str(), s.fused);
}

}  // namespace ilm
