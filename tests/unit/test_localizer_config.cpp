// The localizer file's global/tracker/ekf sections: the shipped file states the defaults, every key
// is applied, and bad values name the file and the dotted key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/localizer_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = std::string(ILM_SOURCE_DIR) + "/config/localizer/ilm.yaml";

TEST(LocalizerConfig, ShippedFileStatesTheDefaults) {
  const LocalizerConfig c = load_localizer_config(kShipped);
  const TrackerConfig t;
  const EkfConfig e;
  EXPECT_EQ(c.tracker.global.start_x_fractions, t.global.start_x_fractions);
  EXPECT_EQ(c.tracker.global.start_heading_offsets, t.global.start_heading_offsets);
  EXPECT_EQ(c.tracker.global.min_landmarks_exclusive, t.global.min_landmarks_exclusive);
  EXPECT_DOUBLE_EQ(c.tracker.global.max_mean_error, t.global.max_mean_error);
  EXPECT_DOUBLE_EQ(c.tracker.global.start_max_x, t.global.start_max_x);
  EXPECT_DOUBLE_EQ(c.tracker.global.grid_spacing, t.global.grid_spacing);
  EXPECT_EQ(c.tracker.global.grid_headings, t.global.grid_headings);
  EXPECT_EQ(c.tracker.global.grid_max_iterations, t.global.grid_max_iterations);
  EXPECT_DOUBLE_EQ(c.tracker.global.ambiguity_margin, t.global.ambiguity_margin);
  EXPECT_DOUBLE_EQ(c.tracker.global.distinct_distance, t.global.distinct_distance);
  EXPECT_DOUBLE_EQ(c.tracker.global.distinct_heading, t.global.distinct_heading);
  EXPECT_EQ(c.tracker.enabled, t.enabled);
  EXPECT_DOUBLE_EQ(c.tracker.detection_noise, t.detection_noise);
  EXPECT_DOUBLE_EQ(c.tracker.residual_noise_factor, t.residual_noise_factor);
  EXPECT_DOUBLE_EQ(c.tracker.residual_floor, t.residual_floor);
  EXPECT_EQ(c.tracker.lost_after_rejections, t.lost_after_rejections);
  EXPECT_DOUBLE_EQ(c.tracker.max_speed, t.max_speed);
  EXPECT_DOUBLE_EQ(c.tracker.max_turn_rate, t.max_turn_rate);
  EXPECT_DOUBLE_EQ(c.tracker.jump_margin, t.jump_margin);
  EXPECT_DOUBLE_EQ(c.tracker.prior_gate, t.prior_gate);
  EXPECT_DOUBLE_EQ(c.tracker.prior_max_age, t.prior_max_age);
  EXPECT_DOUBLE_EQ(c.tracker.prior_max_position_sigma, t.prior_max_position_sigma);
  EXPECT_DOUBLE_EQ(c.tracker.prior_max_heading_sigma, t.prior_max_heading_sigma);
  EXPECT_DOUBLE_EQ(c.tracker.max_jump, t.max_jump);
  EXPECT_DOUBLE_EQ(c.tracker.heading_margin, t.heading_margin);
  EXPECT_EQ(c.tracker.relocalize_anywhere, t.relocalize_anywhere);
  EXPECT_EQ(c.tracker.relocalization_confirmations, t.relocalization_confirmations);
  EXPECT_EQ(c.tracker.heading_hypotheses, t.heading_hypotheses);
  EXPECT_DOUBLE_EQ(c.tracker.search_headings_after_gap, t.search_headings_after_gap);
  EXPECT_EQ(c.tracker.confident_min_inliers, t.confident_min_inliers);
  EXPECT_DOUBLE_EQ(c.tracker.confident_max_mean_error, t.confident_max_mean_error);
  EXPECT_DOUBLE_EQ(c.tracker.single_landmark.gate, t.single_landmark.gate);
  EXPECT_DOUBLE_EQ(c.tracker.single_landmark.separation, t.single_landmark.separation);
  EXPECT_DOUBLE_EQ(c.tracker.single_landmark.heading_sigma, t.single_landmark.heading_sigma);
  EXPECT_DOUBLE_EQ(c.ekf.position_noise_density, e.position_noise_density);
  EXPECT_DOUBLE_EQ(c.ekf.heading_noise_density, e.heading_noise_density);
  EXPECT_DOUBLE_EQ(c.ekf.mahalanobis_gate, e.mahalanobis_gate);
  EXPECT_EQ(c.ekf.reset_after_rejections, e.reset_after_rejections);
  EXPECT_DOUBLE_EQ(c.ekf.max_prediction_step, e.max_prediction_step);
  const ParticleFusionConfig p;
  EXPECT_EQ(c.fusion.filter, FusionFilter::Ekf);
  EXPECT_EQ(c.fusion.particle.particles, p.particles);
  EXPECT_EQ(c.fusion.particle.seed, p.seed);
  EXPECT_DOUBLE_EQ(c.fusion.particle.position_noise_density, p.position_noise_density);
  EXPECT_DOUBLE_EQ(c.fusion.particle.heading_noise_density, p.heading_noise_density);
  EXPECT_DOUBLE_EQ(c.fusion.particle.max_prediction_step, p.max_prediction_step);
  EXPECT_DOUBLE_EQ(c.fusion.particle.resample_threshold, p.resample_threshold);
  EXPECT_DOUBLE_EQ(c.fusion.particle.mahalanobis_gate, p.mahalanobis_gate);
  EXPECT_EQ(c.fusion.particle.reset_after_rejections, p.reset_after_rejections);
}

TEST(LocalizerConfig, FusionSectionSelectsAndConfiguresTheParticleFilter) {
  const TempDir dir;
  const LocalizerConfig c = load_localizer_config(
      dir.write("f.yaml",
                "ekf:\n  mahalanobis_gate: 9\nfusion:\n  filter: particle\n  particle:\n    particles: 64\n"
                "    seed: 7\n    position_noise_density: 0.02\n    heading_noise_density: 0.03\n"
                "    max_prediction_step: 0.25\n    resample_threshold: 0.3\n    mahalanobis_gate: 0\n"
                "    reset_after_rejections: 4\n"));
  EXPECT_EQ(c.fusion.filter, FusionFilter::Particle);
  EXPECT_EQ(c.fusion.particle.particles, 64);
  EXPECT_EQ(c.fusion.particle.seed, 7u);
  EXPECT_DOUBLE_EQ(c.fusion.particle.position_noise_density, 0.02);
  EXPECT_DOUBLE_EQ(c.fusion.particle.heading_noise_density, 0.03);
  EXPECT_DOUBLE_EQ(c.fusion.particle.max_prediction_step, 0.25);
  EXPECT_DOUBLE_EQ(c.fusion.particle.resample_threshold, 0.3);
  EXPECT_DOUBLE_EQ(c.fusion.particle.mahalanobis_gate, 0.0);
  EXPECT_EQ(c.fusion.particle.reset_after_rejections, 4);
  EXPECT_DOUBLE_EQ(c.ekf.mahalanobis_gate, 9.0);
  // The factory builds what the file chose, with the process's history window.
  FusionHistoryConfig history;
  history.buffer_seconds = 1.0;
  const PoseFusionConfig pc = pose_fusion_config(c, history);
  EXPECT_EQ(pc.filter, FusionFilter::Particle);
  EXPECT_DOUBLE_EQ(pc.history.buffer_seconds, 1.0);
  EXPECT_DOUBLE_EQ(pc.ekf.mahalanobis_gate, 9.0);
  const auto fusion = make_pose_fusion(c, history);
  const auto* pf = dynamic_cast<const ParticleFusion*>(fusion.get());
  ASSERT_NE(pf, nullptr);
  EXPECT_EQ(pf->particle_count(), 64);
  EXPECT_NE(dynamic_cast<const EkfFusion*>(make_pose_fusion(LocalizerConfig{}).get()), nullptr);
}

TEST(LocalizerConfig, SectionKeysAreApplied) {
  const TempDir dir;
  const LocalizerConfig c = load_localizer_config(dir.write(
      "l.yaml",
      "max_iterations: 6\nglobal:\n  start_x_fractions: [0.25, 0.5, 0.75]\n  start_heading_offsets: [0]\n"
      "  grid_spacing: 1.0\ntracker:\n  lost_after_rejections: 3\n  relocalize_anywhere: false\n"
      "  enabled: false\n  detection_noise: 0.1\n  prior_max_age: 0.2\n  prior_max_heading_sigma: 0.4\n"
      "ekf:\n  mahalanobis_gate: 0\n  reset_after_rejections: 4\n"));
  EXPECT_EQ(c.solver.max_iterations, 6);
  EXPECT_EQ(c.tracker.global.start_x_fractions, (std::vector<double>{0.25, 0.5, 0.75}));
  EXPECT_EQ(c.tracker.global.start_heading_offsets, (std::vector<double>{0.0}));
  EXPECT_DOUBLE_EQ(c.tracker.global.grid_spacing, 1.0);
  EXPECT_EQ(c.tracker.lost_after_rejections, 3);
  EXPECT_FALSE(c.tracker.relocalize_anywhere);
  EXPECT_FALSE(c.tracker.enabled);
  EXPECT_DOUBLE_EQ(c.tracker.detection_noise, 0.1);
  EXPECT_DOUBLE_EQ(c.tracker.prior_max_age, 0.2);
  EXPECT_DOUBLE_EQ(c.tracker.prior_max_heading_sigma, 0.4);
  EXPECT_DOUBLE_EQ(c.ekf.mahalanobis_gate, 0.0);
  EXPECT_EQ(c.ekf.reset_after_rejections, 4);
}

struct BadSection {
  const char* name;
  const char* yaml;
  const char* key;
};

class LocalizerConfigErrors : public ::testing::TestWithParam<BadSection> {};

TEST_P(LocalizerConfigErrors, NameTheFileAndTheDottedKey) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", GetParam().yaml);
  try {
    load_localizer_config(path);
    FAIL() << "accepted " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key);
    EXPECT_THAT(e.what(), HasSubstr(GetParam().key));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sections, LocalizerConfigErrors,
    ::testing::Values(
        BadSection{"UnknownGlobalKey", "global:\n  grid_spacin: 1\n", "global.grid_spacin"},
        BadSection{"NegativeDetectionNoise", "tracker:\n  detection_noise: -0.1\n",
                   "tracker.detection_noise"},
        BadSection{"TrackerEnabledNotABoolean", "tracker:\n  enabled: maybe\n", "tracker.enabled"},
        BadSection{"FractionOutOfRange", "global:\n  start_x_fractions: [0.5, 1.5]\n",
                   "global.start_x_fractions"},
        BadSection{"EmptyList", "global:\n  start_heading_offsets: []\n", "global.start_heading_offsets"},
        BadSection{"NegativeSpeed", "tracker:\n  max_speed: -1\n", "tracker.max_speed"},
        BadSection{"ZeroPriorAge", "tracker:\n  prior_max_age: 0\n", "tracker.prior_max_age"},
        BadSection{"NegativePriorSigma", "tracker:\n  prior_max_position_sigma: -0.5\n",
                   "tracker.prior_max_position_sigma"},
        BadSection{"NotABoolean", "tracker:\n  relocalize_anywhere: maybe\n", "tracker.relocalize_anywhere"},
        BadSection{"ZeroNoise", "ekf:\n  position_noise_density: 0\n", "ekf.position_noise_density"},
        BadSection{"UnknownEkfKey", "ekf:\n  gate: 3\n", "ekf.gate"},
        BadSection{"UnknownFilter", "fusion:\n  filter: ukf\n", "fusion.filter"},
        BadSection{"FilterNotAScalar", "fusion:\n  filter: [ekf]\n", "fusion.filter"},
        BadSection{"UnknownFusionKey", "fusion:\n  particles: 200\n", "fusion.particles"},
        BadSection{"TooFewParticles", "fusion:\n  particle:\n    particles: 1\n",
                   "fusion.particle.particles"},
        BadSection{"ParticlesNotAnInteger", "fusion:\n  particle:\n    particles: 2.5\n",
                   "fusion.particle.particles"},
        BadSection{"ZeroParticleNoise", "fusion:\n  particle:\n    heading_noise_density: 0\n",
                   "fusion.particle.heading_noise_density"},
        BadSection{"ResampleThresholdAboveOne", "fusion:\n  particle:\n    resample_threshold: 1.5\n",
                   "fusion.particle.resample_threshold"},
        BadSection{"NegativeGate", "fusion:\n  particle:\n    mahalanobis_gate: -1\n",
                   "fusion.particle.mahalanobis_gate"},
        BadSection{"UnknownParticleKey", "fusion:\n  particle:\n    particle: 3\n",
                   "fusion.particle.particle"}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace ilm
