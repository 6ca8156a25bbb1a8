add_executable(ilm-sim main.cpp game_packet_sender.cpp sim_app.cpp sim_options.cpp sim_resume.cpp sim_service.cpp)
target_link_libraries(ilm-sim PRIVATE ilm_core ilm_sim ilm_config ilm_dds ilm_dds_camera ilm_gamecontroller_udp nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-sim)
