# Process-level tests of the command-line tools: they run the real binaries on real files.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(ILM_TOOL_CASES
    sample_log_accuracy noiseless_exact per_frame_accuracy hard_detections_fused malformed_lines_are_skipped standard_input
    print_map initial_pose bad_arguments field_file icp_method amcl_solver fusion_filters tracker_switch)
foreach(case ${ILM_TOOL_CASES})
  add_test(NAME tools.ilm_localize.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_ilm_localize.py ${case}
                   --localize $<TARGET_FILE:ilm-localize> --generate $<TARGET_FILE:ilm-make-sample-log>
                   --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(tools.ilm_localize.${case} PROPERTIES LABELS tools TIMEOUT 120)
endforeach()

# ilm-experiments --quick: files, results.json shapes, the paper's qualitative claims, REPORT.md.
set(ILM_EXPERIMENTS_CASES files results_shape paper_claims report seeded progress_and_errors)
foreach(case ${ILM_EXPERIMENTS_CASES})
  add_test(NAME tools.ilm_experiments.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_ilm_experiments.py ${case}
                   --experiments $<TARGET_FILE:ilm-experiments> --work ${CMAKE_CURRENT_BINARY_DIR}/experiments_${case})
  set_tests_properties(tools.ilm_experiments.${case} PROPERTIES LABELS tools TIMEOUT 300)
endforeach()

# The checked-in systemd units (deploy/systemd/) are what ilm-launch --emit-systemd makes of
# config/deploy/robot.yaml and laptop.yaml: a deployment changed without its units fails here.
if(ILM_BUILD_SERVICES)
  add_test(NAME tools.ilm_launch.systemd_units_match_deployments
           COMMAND ${PROJECT_SOURCE_DIR}/deploy/systemd/generate.sh --check --launch $<TARGET_FILE:ilm-launch>)
  set_tests_properties(tools.ilm_launch.systemd_units_match_deployments PROPERTIES LABELS tools TIMEOUT 60)
endif()
