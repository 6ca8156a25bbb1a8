# ilm_config: YAML -> typed config structs of ilm_core (and of ilm_camera for the robot files),
# with validation errors that name the file, the key and the reason. The only place that parses
# YAML. Also the configs' other forms: the simulator's settings as command-line options (CLI11)
# and a deployment as systemd units.
file(GLOB ILM_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_config STATIC ${ILM_CONFIG_SOURCES})
target_include_directories(ilm_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_config PUBLIC ilm_core ilm_camera CLI11::CLI11 PRIVATE yaml-cpp ilm_warnings)
