# The fusion component (fusion_component.hpp), run alone by ilm-fusion and beside others by ilm-node.
add_library(ilm_fusion_component STATIC fusion_component.cpp fusion_app.cpp fusion_service.cpp state_file.cpp
                                        team_sharing.cpp)
target_include_directories(ilm_fusion_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_fusion_component PUBLIC ilm_core ilm_config ilm_dds PRIVATE nlohmann_json::nlohmann_json
                                                                              CLI11::CLI11 spdlog::spdlog ilm_warnings)
add_executable(ilm-fusion main.cpp)
target_link_libraries(ilm-fusion PRIVATE ilm_fusion_component ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-fusion)
