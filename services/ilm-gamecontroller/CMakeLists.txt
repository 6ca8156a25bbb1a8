# The logic without DDS or sockets: a library of its own, so that tests/unit can test it.
add_library(ilm_gamecontroller_app STATIC gamecontroller_app.cpp)
target_include_directories(ilm_gamecontroller_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_gamecontroller_app PUBLIC ilm_gamecontroller PRIVATE ilm_warnings)

# The component (gamecontroller_component.hpp), run alone by ilm-gamecontroller and beside others by ilm-node.
add_library(ilm_gamecontroller_component STATIC gamecontroller_component.cpp gamecontroller_service.cpp)
target_include_directories(ilm_gamecontroller_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_gamecontroller_component PUBLIC ilm_gamecontroller_app ilm_gamecontroller_udp ilm_dds
                                                   PRIVATE CLI11::CLI11 spdlog::spdlog ilm_warnings)
add_executable(ilm-gamecontroller main.cpp)
target_link_libraries(ilm-gamecontroller PRIVATE ilm_gamecontroller_component ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-gamecontroller)
