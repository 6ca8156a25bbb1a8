# ilm_msgs: the DDS types, generated from ilm_msgs.idl by fastddsgen at build time into the build
# tree (never committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(ILM_MSGS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/ilm_msgs)
set(ILM_MSGS_GENERATED ${ILM_MSGS_GEN_DIR}/ilm_msgs.cxx ${ILM_MSGS_GEN_DIR}/ilm_msgs.h
                       ${ILM_MSGS_GEN_DIR}/ilm_msgsPubSubTypes.cxx ${ILM_MSGS_GEN_DIR}/ilm_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${ILM_MSGS_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ILM_MSGS_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${ILM_MSGS_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl
  COMMENT "fastddsgen ilm_msgs.idl"
  VERBATIM)
add_library(ilm_msgs STATIC ${ILM_MSGS_GENERATED})
# Generated code: its own warnings are not ours to fix.
target_include_directories(ilm_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ilm_msgs PUBLIC fastrtps fastcdr)
set_target_properties(ilm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
# ilm_msgs_idl.hpp: the IDL text itself, for recordings that carry their schema (MCAP's omgidl
# schemas: ilm/dds/mcap_recorder.hpp). Written at configure time; a change of the IDL reconfigures.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl ILM_MSGS_IDL_TEXT)
file(CONFIGURE OUTPUT ${ILM_MSGS_GEN_DIR}/ilm_msgs_idl.hpp
     CONTENT "#pragma once\n// Generated from idl/ilm_msgs.idl at configure time: the IDL text (omgidl schemas).\nnamespace ilm::msg {\ninline constexpr const char* kIlmMsgsIdl = R\"ILM_IDL(@ILM_MSGS_IDL_TEXT@)ILM_IDL\";\n}\n"
     @ONLY)

# ilm_ros_msgs: the ROS 2 message types the bridge (services/ilm-ros-bridge) and the ROS bag
# readers speak, from the public ROS 2 .msg files in idl/ros (README.md there). At configure time
# idl/ros/generate_ros_types.py (rosidl's own .msg parser, Debian's python3-rosidl) writes them as
# DDS IDL named as ROS 2 puts them on the wire (pkg::msg::dds_::Name_) and the ros2msg schema text
# of each type; fastddsgen then makes the Fast DDS types at build time, as for ilm_msgs above.
# Debian's /usr/bin/python3: a python3 earlier on PATH (pyenv) does not see python3-rosidl.
find_program(ILM_ROSIDL_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(ILM_ROS_MSG_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/ros)
set(ILM_ROS_MSGS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/ilm_ros_msgs)
file(GLOB ILM_ROS_MSG_FILES CONFIGURE_DEPENDS ${ILM_ROS_MSG_ROOT}/*/msg/*.msg)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ILM_ROS_MSG_FILES}
                                                               ${ILM_ROS_MSG_ROOT}/generate_ros_types.py)
file(MAKE_DIRECTORY ${ILM_ROS_MSGS_GEN_DIR})
execute_process(
  COMMAND ${ILM_ROSIDL_PYTHON} ${ILM_ROS_MSG_ROOT}/generate_ros_types.py ${ILM_ROS_MSG_ROOT}
          ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgs.idl ${ILM_ROS_MSGS_GEN_DIR}/ros2msg_schemas.hpp
  RESULT_VARIABLE ILM_ROS_GEN_RESULT
  ERROR_VARIABLE ILM_ROS_GEN_ERROR)
if(NOT ILM_ROS_GEN_RESULT EQUAL 0)
  message(FATAL_ERROR "idl/ros/generate_ros_types.py failed (is python3-rosidl installed? deploy/setup.sh):\n"
                      "${ILM_ROS_GEN_ERROR}")
endif()
# The generated IDL is also the input of other vendors' compilers: tools/ilm-ros-cyclone-peer
# builds it with idlc.
set(ILM_ROS_MSGS_GENERATED ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgs.cxx ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgs.h
                           ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgsPubSubTypes.cxx
                           ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${ILM_ROS_MSGS_GENERATED}
  COMMAND ${FASTDDSGEN} -replace -d ${ILM_ROS_MSGS_GEN_DIR} ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgs.idl
  DEPENDS ${ILM_ROS_MSGS_GEN_DIR}/ilm_ros_msgs.idl
  COMMENT "fastddsgen ilm_ros_msgs.idl"
  VERBATIM)
add_library(ilm_ros_msgs STATIC ${ILM_ROS_MSGS_GENERATED})
target_include_directories(ilm_ros_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ilm_ros_msgs PUBLIC fastrtps fastcdr)
set_target_properties(ilm_ros_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
