# ilm_solver_common: what ilm-solver and ilm-amcl share around their algorithms: the topics, the
# frame checks, the control commands, health, the command line and the component (solver_node.hpp,
# solver_process.hpp). Each solver links it and adds only its algorithm (solver_algorithm.hpp).
# Not in common/dds: it loads the YAML config, which the DDS layer does not depend on.
add_library(ilm_solver_common STATIC solver_node.cpp solver_process.cpp)
target_include_directories(ilm_solver_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_solver_common PUBLIC ilm_core ilm_config ilm_dds PRIVATE CLI11::CLI11 spdlog::spdlog
                                                                               ilm_warnings)
