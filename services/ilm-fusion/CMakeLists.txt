add_executable(ilm-fusion main.cpp fusion_app.cpp fusion_service.cpp state_file.cpp team_sharing.cpp)
target_link_libraries(ilm-fusion PRIVATE ilm_core ilm_config ilm_dds nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-fusion)
