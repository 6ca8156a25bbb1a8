# The amcl component (amcl_component.hpp), run alone by ilm-amcl and beside others by ilm-node.
add_library(ilm_amcl_component STATIC amcl_component.cpp amcl_solver_algorithm.cpp)
target_include_directories(ilm_amcl_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_amcl_component PUBLIC ilm_solver_common ilm_core ilm_dds PRIVATE ilm_warnings)
add_executable(ilm-amcl main.cpp)
target_link_libraries(ilm-amcl PRIVATE ilm_amcl_component ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-amcl)
