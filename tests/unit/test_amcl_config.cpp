// The localizer file's amcl section: the shipped file states the defaults of ilm::AmclConfig, every
// key is applied, and bad values name the file and the dotted key (amcl.motion.x for nested ones).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/localizer_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = std::string(ILM_SOURCE_DIR) + "/config/localizer/ilm.yaml";

TEST(AmclSection, ShippedFileStatesTheDefaults) {
  const AmclConfig c = load_localizer_config(kShipped).amcl, d;
  EXPECT_EQ(c.particles, d.particles);
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_DOUBLE_EQ(c.motion.translation_per_metre, d.motion.translation_per_metre);
  EXPECT_DOUBLE_EQ(c.motion.rotation_per_radian, d.motion.rotation_per_radian);
  EXPECT_DOUBLE_EQ(c.motion.rotation_per_metre, d.motion.rotation_per_metre);
  EXPECT_DOUBLE_EQ(c.motion.translation_per_second, d.motion.translation_per_second);
  EXPECT_DOUBLE_EQ(c.motion.rotation_per_second, d.motion.rotation_per_second);
  EXPECT_DOUBLE_EQ(c.measurement_sigma, d.measurement_sigma);
  EXPECT_DOUBLE_EQ(c.likelihood_floor, d.likelihood_floor);
  EXPECT_DOUBLE_EQ(c.resample_threshold, d.resample_threshold);
  EXPECT_DOUBLE_EQ(c.alpha_slow, d.alpha_slow);
  EXPECT_DOUBLE_EQ(c.alpha_fast, d.alpha_fast);
  EXPECT_DOUBLE_EQ(c.field_margin, d.field_margin);
  EXPECT_DOUBLE_EQ(c.initial_position_sigma, d.initial_position_sigma);
  EXPECT_DOUBLE_EQ(c.initial_heading_sigma, d.initial_heading_sigma);
  EXPECT_DOUBLE_EQ(c.cluster_cell_size, d.cluster_cell_size);
  EXPECT_EQ(c.cluster_heading_bins, d.cluster_heading_bins);
  EXPECT_DOUBLE_EQ(c.significant_cluster_weight, d.significant_cluster_weight);
  EXPECT_DOUBLE_EQ(c.converged_cluster_weight, d.converged_cluster_weight);
}

TEST(AmclSection, KeysAreApplied) {
  const TempDir dir;
  const AmclConfig c =
      load_localizer_config(dir.write("a.yaml",
                                      "amcl:\n  particles: 500\n  seed: 9\n  measurement_sigma: 0.5\n"
                                      "  alpha_fast: 0.2\n  motion:\n    rotation_per_second: 0.03\n"))
          .amcl;
  EXPECT_EQ(c.particles, 500);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_DOUBLE_EQ(c.measurement_sigma, 0.5);
  EXPECT_DOUBLE_EQ(c.alpha_fast, 0.2);
  EXPECT_DOUBLE_EQ(c.motion.rotation_per_second, 0.03);
  EXPECT_DOUBLE_EQ(c.motion.translation_per_second, AmclMotionNoise{}.translation_per_second);
}

struct BadAmcl {
  const char* name;
  const char* yaml;
  const char* key;
};

class AmclSectionErrors : public ::testing::TestWithParam<BadAmcl> {};

TEST_P(AmclSectionErrors, NameTheFileAndTheDottedKey) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", GetParam().yaml);
  try {
    load_localizer_config(path);
    FAIL() << "accepted " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key);
    EXPECT_THAT(e.what(), HasSubstr(GetParam().key));
    EXPECT_FALSE(e.reason().empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, AmclSectionErrors,
    ::testing::Values(
        BadAmcl{"UnknownKey", "amcl:\n  particle: 10\n", "amcl.particle"},
        BadAmcl{"ZeroParticles", "amcl:\n  particles: 0\n", "amcl.particles"},
        BadAmcl{"FractionalParticles", "amcl:\n  particles: 2.5\n", "amcl.particles"},
        BadAmcl{"NegativeSeed", "amcl:\n  seed: -1\n", "amcl.seed"},
        BadAmcl{"ZeroSigma", "amcl:\n  measurement_sigma: 0\n", "amcl.measurement_sigma"},
        BadAmcl{"FloorAboveOne", "amcl:\n  likelihood_floor: 2\n", "amcl.likelihood_floor"},
        BadAmcl{"ThresholdAboveOne", "amcl:\n  resample_threshold: 1.5\n", "amcl.resample_threshold"},
        BadAmcl{"SlowNotBelowFast", "amcl:\n  alpha_slow: 0.5\n  alpha_fast: 0.1\n", "amcl.alpha_slow"},
        BadAmcl{"FastBelowDefaultSlow", "amcl:\n  alpha_fast: 0.0005\n", "amcl.alpha_slow"},
        BadAmcl{"QuotedNumber", "amcl:\n  alpha_fast: '0.1'\n", "amcl.alpha_fast"},
        BadAmcl{"NegativeMotionNoise", "amcl:\n  motion:\n    rotation_per_metre: -0.1\n",
                "amcl.motion.rotation_per_metre"},
        BadAmcl{"UnknownMotionKey", "amcl:\n  motion:\n    drift: 1\n", "amcl.motion.drift"},
        BadAmcl{"TooManyHeadingBins", "amcl:\n  cluster_heading_bins: 720\n", "amcl.cluster_heading_bins"},
        BadAmcl{"SignificantAboveHalf", "amcl:\n  significant_cluster_weight: 0.6\n",
                "amcl.significant_cluster_weight"}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace ilm
