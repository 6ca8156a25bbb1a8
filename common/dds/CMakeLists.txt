# ilm_dds: participant and typed reader/writer helpers over Fast DDS, XML-profile QoS, the
# conversions between the IDL types and the core's, and the process plumbing every service shares
# (signals, command line). The core never sees any of this.
file(GLOB ILM_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_dds STATIC ${ILM_DDS_SOURCES})
target_include_directories(ilm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenSSL (libcrypto): security.cpp checks DDS-Security files before Fast DDS sees them, because
# Fast DDS reports every bad file with the same generic error (NETWORK.md).
find_package(OpenSSL REQUIRED)
target_link_libraries(ilm_dds PUBLIC ilm_core ilm_msgs fastrtps spdlog::spdlog PRIVATE ilm_warnings OpenSSL::Crypto)
target_compile_definitions(ilm_dds PUBLIC ILM_DEFAULT_DDS_PROFILES="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
