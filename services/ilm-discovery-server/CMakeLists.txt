# The team network's discovery server (config/dds/two_host_discovery.xml). Deployed as a service,
# but its binary stays where the systemd unit (deploy/systemd/ilm-discovery-server.service) and the
# two-host tests start it: build/<preset>/tools/ilm-discovery-server.
add_executable(ilm-discovery-server main.cpp discovery_server.cpp)
target_link_libraries(ilm-discovery-server PRIVATE ilm_dds CLI11::CLI11 spdlog::spdlog ilm_warnings)
target_compile_definitions(ilm-discovery-server PRIVATE ILM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ilm-discovery-server PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-discovery-server)
