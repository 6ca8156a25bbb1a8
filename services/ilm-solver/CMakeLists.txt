add_executable(ilm-solver main.cpp solver_app.cpp)
target_link_libraries(ilm-solver PRIVATE ilm_core ilm_config ilm_dds CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-solver)
