# The perception component (perception_component.hpp), run alone by ilm-perception and beside
# others by ilm-node.
add_library(ilm_perception_component STATIC perception_component.cpp perception_app.cpp perception_service.cpp
                                            mcap_replay.cpp)
target_include_directories(ilm_perception_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_perception_component PUBLIC ilm_core ilm_config ilm_dds ilm_dds_camera ilm_mcap_log
                                               PRIVATE CLI11::CLI11 spdlog::spdlog ilm_warnings)
add_executable(ilm-perception main.cpp)
target_link_libraries(ilm-perception PRIVATE ilm_perception_component ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-perception)
