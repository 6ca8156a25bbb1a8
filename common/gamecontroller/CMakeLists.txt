# ilm_gamecontroller: the RoboCup Humanoid League GameController's UDP packets
# (RoboCupGameControlData versions 18 and 19, RoboCupGameControlReturnData version 4), decoded and
# encoded byte by byte, little-endian, without casting structs onto the wire. No DDS, no sockets:
# the process that receives and sends them is built on top.
add_library(ilm_gamecontroller STATIC src/packets.cpp)
target_include_directories(ilm_gamecontroller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_gamecontroller PRIVATE ilm_warnings)
