# ilm_sim: the trajectories, the camera and noise model, and the simulated robot of a SimConfig
# that the sample-log generator, the ilm-sim service and the tests share. Eigen, ilm_core, and
# ilm_config for SimConfig and the robot files, ilm_camera_frame for the camera mode.
file(GLOB ILM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_sim STATIC ${ILM_SIM_SOURCES})
target_include_directories(ilm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_sim PUBLIC ilm_core ilm_config ilm_camera_frame ilm_gamecontroller PRIVATE ilm_warnings)
