# Offline programs. They link the core plus the config layer and the CLI/JSON/logging libraries.
add_executable(ilm-localize ilm-localize/main.cpp ilm-localize/localize_session.cpp)
target_link_libraries(ilm-localize PRIVATE ilm_core ilm_config ilm_recording CLI11::CLI11 spdlog::spdlog ilm_warnings)
if(ILM_BUILD_SERVICES)
  # --mcap: recordings decoded with the DDS types (and the ROS 2 ones).
  target_link_libraries(ilm-localize PRIVATE ilm_mcap_log)
  target_compile_definitions(ilm-localize PRIVATE ILM_LOCALIZE_MCAP)
endif()

add_executable(ilm-make-sample-log ilm-make-sample-log/main.cpp)
target_link_libraries(ilm-make-sample-log PRIVATE ilm_core ilm_sim ilm_config ilm_recording CLI11::CLI11 ilm_warnings)

if(ILM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB ILM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_*.cpp)
  add_executable(ilm-benchmarks ${ILM_BENCHMARK_SOURCES})
  target_link_libraries(ilm-benchmarks PRIVATE ilm_core ilm_sim ilm_camera benchmark::benchmark_main ilm_warnings)
endif()

add_executable(ilm-convergence ilm-convergence/main.cpp)
target_link_libraries(ilm-convergence PRIVATE ilm_core ilm_sim CLI11::CLI11 ilm_warnings)

if(ILM_BUILD_SERVICES)
  # ilm-launch's screen (the monitor's frame kept at the bottom): a library, so that tests/unit tests it.
  add_library(ilm_launch_console STATIC ilm-launch/console.cpp)
  target_include_directories(ilm_launch_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ilm-launch)
  target_link_libraries(ilm_launch_console PRIVATE ilm_warnings)
  add_executable(ilm-launch ilm-launch/main.cpp ilm-launch/launcher.cpp ilm-launch/supervised_process.cpp)
  target_link_libraries(ilm-launch PRIVATE ilm_launch_console ilm_config ilm_dds CLI11::CLI11 Threads::Threads
                                           ilm_warnings)
  target_compile_definitions(ilm-launch PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(ILM_BUILD_SERVICES)
  # Drives a running solver with frames at a fixed rate (tools/bench_pipeline.sh).
  add_executable(ilm-solver-load ilm-solver-load/main.cpp)
  target_link_libraries(ilm-solver-load PRIVATE ilm_core ilm_sim ilm_dds CLI11::CLI11 nlohmann_json::nlohmann_json
                                                ilm_warnings)
endif()
if(ILM_BUILD_SERVICES)
  # Operator commands on `control`: primary solver, relocalize, set pose (docs/services.md).
  add_executable(ilm-ctl ilm-ctl/main.cpp)
  target_link_libraries(ilm-ctl PRIVATE ilm_dds CLI11::CLI11 spdlog::spdlog ilm_warnings)
endif()
if(ILM_BUILD_SERVICES)
  # Integration tests run these too (the launcher; ilm-localize reads the monitor's recordings;
  # ilm-ctl swaps the solvers).
  set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-launch ilm-localize ilm-ctl)
endif()

# The paper's experiments 1-6 with figures (OpenCV draws them; its headers are system headers so the
# project's warnings stay on our code only).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
file(GLOB ILM_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ilm-experiments/*.cpp)
add_executable(ilm-experiments ${ILM_EXPERIMENTS_SOURCES})
target_include_directories(ilm-experiments SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ilm-experiments PRIVATE ilm_core ilm_sim opencv_core opencv_imgproc opencv_imgcodecs
                                              CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json ilm_warnings)

# Floors under the pipeline's latency (tools/latency_probes.sh, docs/performance.md).
add_executable(sleep_lag latency-probes/sleep_lag.cpp)
target_link_libraries(sleep_lag PRIVATE ilm_core CLI11::CLI11 nlohmann_json::nlohmann_json ilm_warnings)
add_executable(syscall_cost latency-probes/syscall_cost.cpp)
target_link_libraries(syscall_cost PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json ilm_warnings)
add_executable(udp_pingpong latency-probes/udp_pingpong.cpp)
target_link_libraries(udp_pingpong PRIVATE ilm_core CLI11::CLI11 nlohmann_json::nlohmann_json ilm_warnings)

if(ILM_BUILD_SERVICES)
  # Another vendor reading the topics: the types of idl/ilm_msgs.idl through Eclipse Cyclone DDS's
  # own IDL compiler (C), no Fast DDS.
  idlc_generate(TARGET ilm_msgs_cyclone FILES ${PROJECT_SOURCE_DIR}/idl/ilm_msgs.idl)
  add_executable(ilm-cyclone-echo ilm-cyclone-echo/main.cpp)
  target_link_libraries(ilm-cyclone-echo PRIVATE ilm_msgs_cyclone CycloneDDS::ddsc CLI11::CLI11
                                                 nlohmann_json::nlohmann_json ilm_warnings)
  target_compile_definitions(ilm-cyclone-echo PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A ROS 2 node's side of ilm-ros-bridge, with Cyclone DDS: the ROS 2 types of idl/ros (the IDL that
  # idl/ros/generate_ros_types.py writes from the .msg files) through idlc, no Fast DDS.
  # (Written at configure time by idl/CMakeLists.txt, which CMake reads after this folder.)
  idlc_generate(TARGET ilm_ros_msgs_cyclone FILES ${PROJECT_BINARY_DIR}/idl/generated/ilm_ros_msgs/ilm_ros_msgs.idl)
  add_executable(ilm-ros-cyclone-peer ilm-ros-cyclone-peer/main.cpp)
  target_link_libraries(ilm-ros-cyclone-peer PRIVATE ilm_ros_msgs_cyclone CycloneDDS::ddsc CLI11::CLI11
                                                     nlohmann_json::nlohmann_json ilm_warnings)
  target_compile_definitions(ilm-ros-cyclone-peer PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
