# ilm_gamecontroller: the RoboCup Humanoid League GameController's UDP packets
# (RoboCupGameControlData versions 18 and 19, RoboCupGameControlReturnData version 4), decoded and
# encoded byte by byte, little-endian, without casting structs onto the wire. No DDS, no sockets:
# those are below (ilm_gamecontroller_udp) and in the processes built on top.
add_library(ilm_gamecontroller STATIC src/packets.cpp)
target_include_directories(ilm_gamecontroller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_gamecontroller PRIVATE ilm_warnings)

# ilm_gamecontroller_udp: the packets' UDP socket (plain POSIX, IPv4, no broadcast), for
# ilm-gamecontroller (receives, answers) and ilm-sim --gamecontroller (sends a script's packets).
add_library(ilm_gamecontroller_udp STATIC src/udp_socket.cpp)
target_include_directories(ilm_gamecontroller_udp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_gamecontroller_udp PRIVATE ilm_warnings)
