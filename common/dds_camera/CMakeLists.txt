# ilm_dds_camera: the `camera_detections` IDL type <-> the camera library's CameraFrame, and the
# plausibility checks a sample from the wire must pass first. A target of its own so that ilm_core
# and ilm_camera stay free of DDS, and ilm_dds free of OpenCV.
add_library(ilm_dds_camera STATIC src/camera_convert.cpp)
target_include_directories(ilm_dds_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_dds_camera PUBLIC ilm_dds ilm_camera_frame PRIVATE ilm_warnings)
