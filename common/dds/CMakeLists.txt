# ilm_dds: participant and typed reader/writer helpers over Fast DDS, XML-profile QoS, the
# conversions between the IDL types and the core's, and the service skeleton every process shares
# (service.hpp: command line, signals, logging, the run loop, health). The core never sees any of this.
file(GLOB ILM_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_dds STATIC ${ILM_DDS_SOURCES})
target_include_directories(ilm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenSSL (libcrypto) and tinyxml2 (the XML parser Fast DDS itself uses): security.cpp checks
# DDS-Security files before Fast DDS sees them, because Fast DDS reports every bad file with the
# same generic error.
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
target_link_libraries(ilm_dds PUBLIC ilm_core ilm_msgs ilm_mcap ilm_ros fastrtps spdlog::spdlog CLI11::CLI11 PRIVATE ilm_warnings OpenSSL::Crypto tinyxml2::tinyxml2)
target_compile_definitions(ilm_dds PUBLIC ILM_DEFAULT_DDS_PROFILES="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
