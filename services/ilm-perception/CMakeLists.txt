add_executable(ilm-perception main.cpp perception_app.cpp perception_service.cpp mcap_replay.cpp)
target_link_libraries(ilm-perception PRIVATE ilm_core ilm_config ilm_dds ilm_dds_camera ilm_mcap_log CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-perception)
