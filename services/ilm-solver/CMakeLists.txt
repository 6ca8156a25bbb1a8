# The solver component (ilm_solver_component.hpp), run alone by ilm-solver and beside others by ilm-node.
add_library(ilm_ilm_solver_component STATIC ilm_solver_component.cpp ilm_solver_algorithm.cpp)
target_include_directories(ilm_ilm_solver_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_ilm_solver_component PUBLIC ilm_solver_common ilm_core ilm_dds PRIVATE ilm_warnings)
add_executable(ilm-solver main.cpp)
target_link_libraries(ilm-solver PRIVATE ilm_ilm_solver_component ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-solver)
