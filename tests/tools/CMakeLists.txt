# Process-level tests of the command-line tools under pytest: they run the real binaries on real
# files. One ctest entry per pytest test (`pytest FILE::TEST`), so ctest -j runs them side by side.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The interpreter must have pytest and Pillow (deploy/setup.sh installs python3-pytest and
# python3-pil); a Python of its own on PATH (a virtualenv, pyenv) may lack them, the system's has them.
set(ILM_PYTEST_PYTHON "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  execute_process(COMMAND ${candidate} -c "import pytest, PIL" RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  if(missing EQUAL 0)
    set(ILM_PYTEST_PYTHON ${candidate})
    break()
  endif()
endforeach()

# Registers every test_<name> that pytest collects in tests/tools/<file> as ctest entry
# tools.<prefix>.<name>, with the options that follow `timeout` (the binaries under test).
# Collected at configure time; editing the file configures again.
function(ilm_add_pytests file prefix timeout)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path} ${CMAKE_CURRENT_SOURCE_DIR}/conftest.py)
  if(NOT ILM_PYTEST_PYTHON)
    # Registered anyway, failing with the reason, rather than vanishing from the count.
    add_test(NAME tools.${prefix}
             COMMAND sh -c "echo 'python3 with pytest and Pillow not found: run deploy/setup.sh' >&2; exit 1")
    set_tests_properties(tools.${prefix} PROPERTIES LABELS tools)
    return()
  endif()
  execute_process(COMMAND ${ILM_PYTEST_PYTHON} -m pytest -p no:cacheprovider --collect-only -q ${path}
                  OUTPUT_VARIABLE collected RESULT_VARIABLE failed WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT failed EQUAL 0)
    message(FATAL_ERROR "pytest cannot collect ${file}:\n${collected}")
  endif()
  string(REGEX MATCHALL "::test_[A-Za-z0-9_]+" names "${collected}")
  if(NOT names)
    message(FATAL_ERROR "pytest collected no test in ${file}")
  endif()
  foreach(name ${names})
    string(REGEX REPLACE "^::test_" "" name ${name})
    add_test(NAME tools.${prefix}.${name}
             COMMAND ${ILM_PYTEST_PYTHON} -m pytest -p no:cacheprovider -q ${path}::test_${name} ${ARGN}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/${prefix}/${name})
    set_tests_properties(tools.${prefix}.${name} PROPERTIES LABELS tools TIMEOUT ${timeout})
  endforeach()
endfunction()

if(NOT ILM_PYTEST_PYTHON)
  message(WARNING "no python3 with pytest and Pillow: the tools tests will fail (deploy/setup.sh installs them)")
endif()

ilm_add_pytests(test_ilm_localize.py ilm_localize 120 --localize $<TARGET_FILE:ilm-localize>
                --generate $<TARGET_FILE:ilm-make-sample-log> --source ${PROJECT_SOURCE_DIR})
# Camera-frame logs: ilm-make-sample-log --camera and ilm-localize --robot (docs/camera.md).
ilm_add_pytests(test_camera_logs.py camera_logs 120 --localize $<TARGET_FILE:ilm-localize>
                --generate $<TARGET_FILE:ilm-make-sample-log> --source ${PROJECT_SOURCE_DIR})
if(ILM_BUILD_SERVICES)
  # ilm-localize --mcap on recordings of an independent writer (Node: tools/mcap-check/log_to_mcap.mjs).
  ilm_add_pytests(test_mcap_logs.py mcap_logs 180 --localize $<TARGET_FILE:ilm-localize>
                  --generate $<TARGET_FILE:ilm-make-sample-log> --source ${PROJECT_SOURCE_DIR})
endif()
# tools/tracker_sweep_tables.py: docs/tracker-sweep.md's tables from the sweep's lines.
ilm_add_pytests(test_tracker_sweep_tables.py tracker_sweep_tables 60 --source ${PROJECT_SOURCE_DIR})
# ilm-experiments --quick: files, results.json shapes, the paper's qualitative claims, REPORT.md.
ilm_add_pytests(test_ilm_experiments.py ilm_experiments 300 --experiments $<TARGET_FILE:ilm-experiments>)

# The checked-in systemd units (deploy/systemd/) are what ilm-launch --emit-systemd makes of
# config/deploy/robot.yaml and laptop.yaml: a deployment changed without its units fails here.
if(ILM_BUILD_SERVICES)
  add_test(NAME tools.ilm_launch.systemd_units_match_deployments
           COMMAND ${PROJECT_SOURCE_DIR}/deploy/systemd/generate.sh --check --launch $<TARGET_FILE:ilm-launch>)
  set_tests_properties(tools.ilm_launch.systemd_units_match_deployments PROPERTIES LABELS tools TIMEOUT 60)
endif()
