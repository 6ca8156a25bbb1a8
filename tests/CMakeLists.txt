find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/unit/test_<name>.cpp is its own executable, registered with ctest per test case.
file(GLOB ILM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
# test_security_files checks DDS-Security files with ilm_dds (Fast DDS, OpenSSL), test_camera_convert
# the camera_detections type (ilm_dds_camera), test_ros_convert the ROS 2 types (ilm_ros), and test_gamecontroller_app the logic of a service's
# folder: services only.
if(NOT ILM_BUILD_SERVICES)
  list(FILTER ILM_UNIT_TESTS EXCLUDE REGEX "/test_(security_files|camera_convert|gamecontroller_app|ros_convert|live_view|launch_console|callback_dispatch)\\.cpp$")
endif()
foreach(test_source ${ILM_UNIT_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_link_libraries(${test_name} PRIVATE ilm_core ilm_sim ilm_config GTest::gtest_main GTest::gmock
                                             ilm_warnings)
  target_compile_definitions(${test_name} PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
if(ILM_BUILD_SERVICES)
  target_link_libraries(test_security_files PRIVATE ilm_dds)
  # When a DDS reader's callback runs (ilm/dds/callback_dispatch.hpp), without DDS.
  target_link_libraries(test_callback_dispatch PRIVATE ilm_dds)
  target_link_libraries(test_camera_convert PRIVATE ilm_dds_camera)
  # The ROS 2 conversions (common/ros) and the generated ROS types' CDR layout.
  target_link_libraries(test_ros_convert PRIVATE ilm_ros)
endif()
# test_web_server: the live view's HTTP and WebSocket server, with a raw socket as its client.
target_link_libraries(test_web_server PRIVATE ilm_web)
target_link_libraries(test_foxglove_server PRIVATE ilm_web nlohmann_json::nlohmann_json)
# These two test ilm_core's internals (the association step and its grid): its private headers.
target_include_directories(test_association PRIVATE ${PROJECT_SOURCE_DIR}/common/core/src)
target_include_directories(test_nearest_grid PRIVATE ${PROJECT_SOURCE_DIR}/common/core/src)
# test_sim_offline_live runs ilm-make-sample-log and compares its log with the simulated robot.
target_link_libraries(test_sim_offline_live PRIVATE ilm_recording)
target_compile_definitions(test_sim_offline_live PRIVATE ILM_MAKE_SAMPLE_LOG="$<TARGET_FILE:ilm-make-sample-log>")
add_dependencies(test_sim_offline_live ilm-make-sample-log)
# test_camera_model holds the camera model to OpenCV's own forward model (cv::projectPoints).
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
target_include_directories(test_camera_model SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(test_camera_model PRIVATE ilm_camera opencv_core opencv_calib3d)
# test_mcap_writer reads its files back with @mcap/core under Node.js (tools/mcap-check/check_mcap.mjs).
target_link_libraries(test_mcap_writer PRIVATE ilm_mcap nlohmann_json::nlohmann_json)
# test_mcap_reader reads files of our writer and of @mcap/core's (tools/mcap-check/write_mcap.mjs).
target_link_libraries(test_mcap_reader PRIVATE ilm_mcap nlohmann_json::nlohmann_json)
# test_gamecontroller_packets builds the GameController's datagrams byte by byte from its layout.
target_link_libraries(test_gamecontroller_packets PRIVATE ilm_gamecontroller)
# test_game_script decodes the simulated GameController's packets (ilm_sim links the packets).
if(ILM_BUILD_SERVICES)
  # ilm-gamecontroller's logic without DDS (services/ilm-gamecontroller/gamecontroller_app).
  target_link_libraries(test_gamecontroller_app PRIVATE ilm_gamecontroller_app)
  # ilm-monitor's live view: the lines a person watching the run reads (services/ilm-monitor).
  target_link_libraries(test_live_view PRIVATE ilm_monitor_app)
  # ilm-launch's screen: the monitor's frames at the bottom, the other lines above (tools/ilm-launch).
  target_link_libraries(test_launch_console PRIVATE ilm_launch_console)
endif()

add_subdirectory(tools)

# DDS domains: one range per test executable and tool script from tests/domains.txt.
include(domains.cmake)
add_test(NAME domains.table_is_valid COMMAND sh ${ILM_DOMAINS_SCRIPT})
# The allocator's own check: a table listing an owner twice must be refused.
add_test(NAME domains.owner_listed_twice_is_refused COMMAND sh ${ILM_DOMAINS_SCRIPT})
set_tests_properties(domains.owner_listed_twice_is_refused PROPERTIES
                     ENVIRONMENT ILM_DOMAINS_TABLE=${CMAKE_CURRENT_SOURCE_DIR}/data/domains_owner_twice.txt
                     PASS_REGULAR_EXPRESSION "domains_owner_twice.txt:5: test_a is listed twice")
set_tests_properties(domains.table_is_valid domains.owner_listed_twice_is_refused PROPERTIES LABELS unit)

# Formatting: every C++ file of the project follows .clang-format. Always registered: without
# clang-format (deploy/setup.sh installs it) the test fails and says so, rather than vanishing.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME format.clang_format
           COMMAND sh -c "git ls-files '*.cpp' '*.hpp' | xargs ${CLANG_FORMAT} --dry-run -Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "clang-format not found: the format test will fail (deploy/setup.sh installs it)")
  add_test(NAME format.clang_format
           COMMAND sh -c "echo 'clang-format not found: run deploy/setup.sh' >&2; exit 1")
endif()
set_tests_properties(format.clang_format PROPERTIES LABELS format)

# Integration tests: real service processes over loopback DDS, each test on its own domain.
# The resources some of them share, as ctest RESOURCE_LOCKs: a test holding one never runs beside
# another test holding it, and runs beside every other test (ctest -j2).
#   shm_segments   /dev/shm: test_clean_shutdown checks that the pipeline left no Fast DDS segment,
#                  and cannot tell its own from those of another test's SIGKILLed processes; so the
#                  tests that SIGKILL services hold it too.
#   netns_iptables the network namespaces, veth pairs and iptables rules of the two-host tests.
#   cpu_timing     the 2 cores, for the tests that run a whole pipeline (4 to 13 processes) and
#                  time it or count its samples: two such pipelines at once starve each other
#                  (docs/testing.md). Tests of one service, the unit, tools and fuzz tests run
#                  beside them.
set(ILM_INTEGRATION_LOCKS_test_clean_shutdown shm_segments cpu_timing)
set(ILM_INTEGRATION_LOCKS_test_robustness shm_segments cpu_timing)
set(ILM_INTEGRATION_LOCKS_test_team_sharing shm_segments cpu_timing)
set(ILM_INTEGRATION_LOCKS_test_failover shm_segments cpu_timing)
set(ILM_INTEGRATION_LOCKS_test_faults shm_segments cpu_timing)
set(ILM_INTEGRATION_LOCKS_test_two_hosts shm_segments netns_iptables cpu_timing)
# test_sim_service too: its simulators beside a pipeline test starved it (Failover's swap test then
# counted odometry samples fusion never got, twice in three full runs).
foreach(test_name test_security test_control test_interop_cyclone test_monitor_service test_pipeline
                  test_team_monitor test_sim_service test_ros_bridge test_web_view)
  set(ILM_INTEGRATION_LOCKS_${test_name} cpu_timing)
endforeach()

# Gives every test case that gtest_discover_tests finds in `target` the RESOURCE_LOCKs that follow.
# Set from a file ctest includes after the discovered list (<target>_TESTS): the PROPERTIES of
# gtest_discover_tests cannot carry a list of locks.
function(ilm_resource_locks target)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_resource_locks.cmake)
  file(WRITE ${file} "set_tests_properties(\${${target}_TESTS} PROPERTIES RESOURCE_LOCK \"${ARGN}\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()
if(ILM_BUILD_SERVICES)
  get_property(ILM_SERVICE_TARGETS GLOBAL PROPERTY ILM_SERVICE_TARGETS)
  file(GLOB ILM_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_*.cpp)
  foreach(test_source ${ILM_INTEGRATION_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/unit)
    target_link_libraries(${test_name} PRIVATE ilm_core ilm_sim ilm_config ilm_recording ilm_dds ilm_dds_camera GTest::gtest_main
                                               GTest::gmock ilm_warnings)
    # Service binaries by name: ILM_SERVICE_BINARY("ilm-solver") in child_process.hpp.
    target_compile_definitions(${test_name} PRIVATE ILM_SERVICES_BUILD_DIR="${PROJECT_BINARY_DIR}/services"
                                                    ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    ilm_test_domains(${test_name})
    foreach(service ${ILM_SERVICE_TARGETS})
      add_dependencies(${test_name} ${service})
    endforeach()
    # A test that plays a scripted game runs its 42 s of game time and the start-up.
    set(timeout 60)
    if(test_name STREQUAL "test_game_recovery")
      set(timeout 120)
    endif()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT ${timeout})
    if(DEFINED ILM_INTEGRATION_LOCKS_${test_name})
      ilm_resource_locks(${test_name} ${ILM_INTEGRATION_LOCKS_${test_name}})
    endif()
  endforeach()
  # test_ros_bridge plays a ROS 2 node with Cyclone DDS (tools/ilm-ros-cyclone-peer) against the
  # pipeline that ilm-launch starts.
  add_dependencies(test_ros_bridge ilm-ros-cyclone-peer ilm-launch)
  # test_gamecontroller_service plays the GameController: it builds its packets.
  target_link_libraries(test_gamecontroller_service PRIVATE ilm_gamecontroller)
endif()

# Fuzz tests: seeded, bounded runs of the file readers, the services' sample handlers and their
# RTPS ports (tests/fuzz/, docs/fuzzing.md).
add_subdirectory(fuzz)
ilm_check_domain_owners()
