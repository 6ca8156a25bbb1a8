# ilm_mcap: MCAP files (https://mcap.dev/spec), written from the specification: the container
# Foxglove and rosbag2 open. No DDS: a caller hands it schemas, channels and serialized messages.
# zlib for the specification's CRC-32.
find_package(ZLIB REQUIRED)
add_library(ilm_mcap STATIC src/mcap_writer.cpp)
target_include_directories(ilm_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_mcap PRIVATE ZLIB::ZLIB ilm_warnings)
