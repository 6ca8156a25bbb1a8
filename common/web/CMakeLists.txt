# ilm_web: a small HTTP and WebSocket server (websocketpp on standalone Asio, both header-only
# Debian packages: libwebsocketpp-dev, libasio-dev) for the monitor's live view. websocketpp is
# what Foxglove's own C++ WebSocket server is built on, and it serves plain HTTP on the same port,
# so one dependency covers the page, its push channel and the Foxglove protocol. Only
# src/web_server.cpp includes it (a slow header set): the class is a pimpl.
find_package(websocketpp REQUIRED)
find_path(ILM_ASIO_INCLUDE_DIR asio.hpp REQUIRED)
add_library(ilm_web STATIC src/web_server.cpp)
target_include_directories(ilm_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ilm_web SYSTEM PRIVATE ${ILM_ASIO_INCLUDE_DIR} ${WEBSOCKETPP_INCLUDE_DIR})
target_compile_definitions(ilm_web PRIVATE ASIO_STANDALONE)
target_link_libraries(ilm_web PRIVATE Threads::Threads ilm_warnings)

# embed_web_files(TARGET BASE_DIR FILE...): TARGET gets a source defining
# ilm::web::embedded_files() with FILEs (relative to BASE_DIR), rebuilt when one changes.
function(ilm_embed_web_files target base)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/${target}_web_files.cpp)
  set(inputs "")
  foreach(file ${ARGN})
    list(APPEND inputs ${base}/${file})
  endforeach()
  string(REPLACE ";" "\\;" files_arg "${ARGN}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DNAMESPACE=ilm::web -DBASE=${base} "-DFILES=${files_arg}" -P
            ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "embedding the web files of ${target}")
  target_sources(${target} PRIVATE ${output})
endfunction()
