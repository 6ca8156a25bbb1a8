add_executable(ilm-solver main.cpp ilm_solver_algorithm.cpp)
target_link_libraries(ilm-solver PRIVATE ilm_solver_common ilm_core ilm_dds ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-solver)
