add_executable(ilm-log-player main.cpp log_player_app.cpp log_player.cpp log_player_service.cpp)
target_link_libraries(ilm-log-player PRIVATE ilm_core ilm_dds ilm_recording CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-log-player)
