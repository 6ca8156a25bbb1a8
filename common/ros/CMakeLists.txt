# ilm_ros: ROS 2 messages <-> the core's types (fused pose -> PoseWithCovarianceStamped, vision's
# MarkingArray / GoalpostArray -> observations, nav_msgs/Odometry -> odometry, /initialpose -> a
# set pose), ROS topic and type names, and the ros2msg schema text of each type. No DDS entities:
# only the generated ROS 2 types (ilm_ros_msgs, fastcdr), so that a bag reader or an MCAP writer
# uses the same conversions as ilm-ros-bridge.
file(GLOB ILM_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_ros STATIC ${ILM_ROS_SOURCES})
target_include_directories(ilm_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_ros PUBLIC ilm_core ilm_ros_msgs PRIVATE ilm_warnings)
set_target_properties(ilm_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
