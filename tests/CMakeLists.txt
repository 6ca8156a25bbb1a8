find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/unit/test_<name>.cpp is its own executable, registered with ctest per test case.
file(GLOB ILM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
# test_security_files checks DDS-Security files with ilm_dds (Fast DDS, OpenSSL): services only.
if(NOT ILM_BUILD_SERVICES)
  list(FILTER ILM_UNIT_TESTS EXCLUDE REGEX "/test_security_files\\.cpp$")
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
endif()
# test_sim_offline_live runs ilm-make-sample-log and compares its log with the simulated robot.
target_link_libraries(test_sim_offline_live PRIVATE ilm_log)
target_compile_definitions(test_sim_offline_live PRIVATE ILM_MAKE_SAMPLE_LOG="$<TARGET_FILE:ilm-make-sample-log>")
add_dependencies(test_sim_offline_live ilm-make-sample-log)

add_subdirectory(tools)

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
if(ILM_BUILD_SERVICES)
  get_property(ILM_SERVICE_TARGETS GLOBAL PROPERTY ILM_SERVICE_TARGETS)
  file(GLOB ILM_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_*.cpp)
  foreach(test_source ${ILM_INTEGRATION_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/unit)
    target_link_libraries(${test_name} PRIVATE ilm_core ilm_sim ilm_config ilm_log ilm_dds GTest::gtest_main
                                               GTest::gmock ilm_warnings)
    # Service binaries by name: ILM_SERVICE_BINARY("ilm-solver") in child_process.hpp.
    target_compile_definitions(${test_name} PRIVATE ILM_SERVICES_BUILD_DIR="${PROJECT_BINARY_DIR}/services"
                                                    ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    foreach(service ${ILM_SERVICE_TARGETS})
      add_dependencies(${test_name} ${service})
    endforeach()
    # The shared-memory check must not see the segments of other tests' killed processes; the
    # two-host tests run nine processes each and measure switch times in 100s of ms; the failover
    # tests run six each and count every odometry sample fusion answers, and odometry is best
    # effort: beside another failover pipeline on the 2 cores, a starved fusion lost 3 of 881; the
    # security tests run secured pipelines that must discover, authenticate and localize in seconds
    # (beside another test on a busy host, one robot had not localized when its check came); the
    # fault tests time the recovery after a fault to within 2 s.
    if(test_name STREQUAL "test_clean_shutdown" OR test_name STREQUAL "test_two_hosts" OR
       test_name STREQUAL "test_failover" OR test_name STREQUAL "test_security" OR
       test_name STREQUAL "test_faults")
      gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60 RUN_SERIAL TRUE)
    else()
      gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)
    endif()
  endforeach()
endif()

# Fuzz tests: seeded, bounded runs of the file readers, the services' sample handlers and their
# RTPS ports (tests/fuzz/, docs/fuzzing.md).
add_subdirectory(fuzz)
