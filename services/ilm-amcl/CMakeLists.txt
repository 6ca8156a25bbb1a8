add_executable(ilm-amcl main.cpp amcl_app.cpp)
target_link_libraries(ilm-amcl PRIVATE ilm_core ilm_config ilm_dds CLI11::CLI11 spdlog::spdlog ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-amcl)
