# Seeded fuzz tests (docs/fuzzing.md): a short run in every preset's ctest, a long one by
# environment (ILM_FUZZ_SECONDS, ILM_FUZZ_ITERATIONS, ILM_FUZZ_SEED). Label `fuzz`.

# The readers of files: the JSON-lines log and every YAML loader.
add_executable(test_fuzz_log test_fuzz_log.cpp)
target_link_libraries(test_fuzz_log PRIVATE ilm_recording GTest::gtest_main ilm_warnings)
target_compile_definitions(test_fuzz_log PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 ILM_LOCALIZE_BINARY="$<TARGET_FILE:ilm-localize>")
add_dependencies(test_fuzz_log ilm-localize)
gtest_discover_tests(test_fuzz_log DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz TIMEOUT 120)

# The MCAP reader (ilm-localize --mcap, ilm-perception --replay): damaged files of ours and of
# @mcap/core's (tools/mcap-check/write_mcap.mjs under Node.js).
add_executable(test_fuzz_mcap test_fuzz_mcap.cpp)
target_link_libraries(test_fuzz_mcap PRIVATE ilm_mcap nlohmann_json::nlohmann_json GTest::gtest_main ilm_warnings)
target_compile_definitions(test_fuzz_mcap PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_mcap DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz TIMEOUT 120)

add_executable(test_fuzz_config test_fuzz_config.cpp)
# yaml-cpp directly too: the mutations edit the parsed files.
target_link_libraries(test_fuzz_config PRIVATE ilm_config yaml-cpp GTest::gtest_main ilm_warnings)
target_compile_definitions(test_fuzz_config PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_config DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz TIMEOUT 120)

# The services: their sample handlers over loopback DDS, and their RTPS ports with raw datagrams.
if(ILM_BUILD_SERVICES)
  get_property(ILM_SERVICE_TARGETS GLOBAL PROPERTY ILM_SERVICE_TARGETS)
  foreach(test_name test_fuzz_handlers test_fuzz_udp)
    add_executable(${test_name} ${test_name}.cpp)
    target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
    # ilm_gamecontroller: the GameController's packets, to ilm-gamecontroller's game port.
    # ilm_ros_msgs: the ROS 2 types, to ilm-ros-bridge's ROS topics.
    target_link_libraries(${test_name} PRIVATE ilm_core ilm_dds ilm_ros_msgs ilm_gamecontroller nlohmann_json::nlohmann_json
                                               GTest::gtest_main ilm_warnings)
    target_compile_definitions(${test_name} PRIVATE ILM_SERVICES_BUILD_DIR="${PROJECT_BINARY_DIR}/services"
                                                    ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    ilm_test_domains(${test_name})
    foreach(service ${ILM_SERVICE_TARGETS})
      add_dependencies(${test_name} ${service})
    endforeach()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz TIMEOUT 120)
  endforeach()
endif()
