// The config of time without odometry (a stalled walking engine or state estimator): the shipped
// localizer file states FusionHistoryConfig's odometry timeout and gap bounds, the filters get what
// the file says, and a bad value names its key. What the filters do with them is part of the
// PoseFusion contract (test_pose_fusion_contract.cpp).
#include <gtest/gtest.h>

#include <string>

#include "ilm/config/localizer_config.hpp"
#include "ilm/core/fusion/pose_fusion_factory.hpp"
#include "temp_dir.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

TEST(FusionGapConfig, TheShippedFileStatesTheDefaultsAndTheFilterGetsThem) {
  const LocalizerConfig shipped =
      load_localizer_config(std::string(ILM_SOURCE_DIR) + "/config/localizer/ilm.yaml");
  const FusionHistoryConfig defaults;
  EXPECT_EQ(shipped.fusion.odometry_timeout, defaults.odometry_timeout);
  EXPECT_EQ(shipped.fusion.max_speed, defaults.gap_max_speed);
  EXPECT_EQ(shipped.fusion.max_turn_rate, defaults.gap_max_turn_rate);
  const TempDir dir;
  const LocalizerConfig c = load_localizer_config(
      dir.write("fusion.yaml", "fusion:\n  odometry_timeout: 0.5\n  max_speed: 1.0\n  max_turn_rate: 0\n"));
  const PoseFusionConfig fusion = pose_fusion_config(c, FusionHistoryConfig{});
  EXPECT_EQ(fusion.history.odometry_timeout, 0.5);
  EXPECT_EQ(fusion.history.gap_max_speed, 1.0);
  EXPECT_EQ(fusion.history.gap_max_turn_rate, 0.0);
}

TEST(FusionGapConfig, BadValuesNameTheKey) {
  const TempDir dir;
  for (const char* bad : {"fusion:\n  odometry_timeout: 0\n", "fusion:\n  max_speed: -1\n",
                          "fusion:\n  max_turn_rate: .nan\n", "fusion:\n  max_speed: fast\n"}) {
    try {
      load_localizer_config(dir.write("bad.yaml", bad));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      const std::string text = bad;
      const std::string key = "fusion." + text.substr(10, text.find(':', 10) - 10);
      EXPECT_EQ(e.key(), key) << bad;
    }
  }
}

}  // namespace
}  // namespace ilm
