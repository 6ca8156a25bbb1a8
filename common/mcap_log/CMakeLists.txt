# ilm_mcap_log: an MCAP recording (ilm-monitor's run.mcap; a ROS 2 bag) as the records of the
# JSON-lines log (common/recording): frames, camera frames, odometry, ground truth, decoded from the
# channels' CDR with the project's generated types. For ilm-localize --mcap and ilm-perception
# --replay. Needs the DDS types: services builds only.
add_library(ilm_mcap_log STATIC src/mcap_log.cpp)
target_include_directories(ilm_mcap_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_mcap_log PUBLIC ilm_recording PRIVATE ilm_mcap ilm_dds ilm_dds_camera ilm_ros ilm_warnings)
