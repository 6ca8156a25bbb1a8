# ilm-ros-bridge: one robot's topics <-> ROS 2 topics, types and QoS (docs/ros.md).
add_library(ilm_ros_bridge_app STATIC ros_bridge.cpp)
target_include_directories(ilm_ros_bridge_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_ros_bridge_app PUBLIC ilm_dds ilm_ros spdlog::spdlog PRIVATE ilm_warnings)
add_executable(ilm-ros-bridge main.cpp)
target_link_libraries(ilm-ros-bridge PRIVATE ilm_ros_bridge_app CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-ros-bridge)
