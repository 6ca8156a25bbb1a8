# ilm_camera: the camera model of the perception adapter (pinhole intrinsics with plumb-bob or
# equidistant distortion, the camera's pose on the robot, pixel -> ground point with its
# covariance). OpenCV (cv::undistortPoints) and Eigen only: no DDS, no YAML. OpenCV stays in the
# sources; the public headers speak Eigen.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
set(ILM_CAMERA_SOURCES src/intrinsics.cpp src/camera_pose.cpp src/ground_projection.cpp)
add_library(ilm_camera STATIC ${ILM_CAMERA_SOURCES})
target_include_directories(ilm_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ilm_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ilm_camera PUBLIC Eigen3::Eigen PRIVATE opencv_core opencv_calib3d ilm_warnings)
target_compile_options(ilm_camera PRIVATE -fno-math-errno)

# ilm_camera_frame: a camera frame of landmark pixels -> ilm_core Observations with covariances
# (camera_frame.cpp). Apart from ilm_camera, so that the camera model itself stays OpenCV + Eigen.
add_library(ilm_camera_frame STATIC src/camera_frame.cpp)
target_link_libraries(ilm_camera_frame PUBLIC ilm_camera ilm_core PRIVATE ilm_warnings)
