# ilm_mcap: MCAP files (https://mcap.dev/spec), written and read from the specification: the
# container Foxglove and rosbag2 open. No DDS: a caller hands it schemas, channels and serialized
# messages, and gets them back. zlib for the specification's CRC-32; libzstd and liblz4 (Debian's
# libzstd-dev, liblz4-dev) to read chunks other writers compress ("zstd", "lz4").
find_package(ZLIB REQUIRED)
find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
add_library(ilm_mcap STATIC src/mcap_writer.cpp src/mcap_reader.cpp)
target_include_directories(ilm_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ilm_mcap SYSTEM PRIVATE ${ZSTD_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
target_link_libraries(ilm_mcap PRIVATE ZLIB::ZLIB ${ZSTD_LIBRARY} ${LZ4_LIBRARY} ilm_warnings)
