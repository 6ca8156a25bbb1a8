# ilm_sim: the camera and noise model shared by the sample-log generator, the tests and (later)
# the ilm-sim service. Eigen + ilm_core only.
file(GLOB ILM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_sim STATIC ${ILM_SIM_SOURCES})
target_include_directories(ilm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_sim PUBLIC ilm_core PRIVATE ilm_warnings)
