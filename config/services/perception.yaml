# ilm-perception: the perception adapter (services/ilm-perception), detections -> landmarks.
#
# Read by ilm::load_perception_config (common/config/src/perception_config.cpp) into
# ilm::DetectionFilterConfig (common/core/include/ilm/core/tracking/detection_filter.hpp). Every key is
# optional and defaults to the value shown here; unknown keys, values of the wrong type and values
# out of range are errors naming the file and the key. The command line options --min-confidence,
# --min-range, --max-range and --max-age override the file. Lengths in metres, angles in radians,
# times in seconds. The body frame has x forward, y left, origin between the feet.

# Pose of the camera in the body frame: a detection p_camera becomes
# p_body = R(yaw) p_camera + (x, y). Identity when the vision already reports body-frame points.
# A log is recorded in the body frame and ilm-log-player plays it as a camera at the body origin
# (as ilm-sim's): with the identity pose here its landmarks come out as they were recorded.
camera:
  x: 0.0    # [m] forward offset of the camera, in [-max_abs_coordinate, max_abs_coordinate]
  y: 0.0    # [m] leftward offset of the camera, same bounds
  yaw: 0.0  # [rad] heading of the camera's x axis in the body frame, in [-pi, pi]

# Detections with a confidence below this are dropped (counted as low_confidence), in [0, 1].
min_confidence: 0.0

# Body-frame distance window [m]: detections nearer than min_range (the robot's own feet) or
# farther than max_range (beyond what the detector reports reliably) are dropped (out_of_range).
# min_range >= 0; max_range > min_range.
min_range: 0.0
max_range: 12.0

# A detection whose |x| or |y| in the input frame exceeds this [m] is absurd on any RoboCup field and
# dropped as malformed (out_of_bounds), as are NaN/infinite coordinates and confidences outside
# [0, 1]. Must be > 0.
max_abs_coordinate: 20.0

# [s] A whole frame whose stamp is older than the newest frame seen is dropped: counted as stale
# when it is older by more than max_age, as backwards (reordered) otherwise. Must be > 0.
max_age: 1.0
