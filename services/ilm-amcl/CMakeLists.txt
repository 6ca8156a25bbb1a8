add_executable(ilm-amcl main.cpp amcl_solver_algorithm.cpp)
target_link_libraries(ilm-amcl PRIVATE ilm_solver_common ilm_core ilm_dds ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-amcl)
