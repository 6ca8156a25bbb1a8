# ilm_msgs: the DDS types, generated from ilm_msgs.idl by fastddsgen at build time into the build
# tree (never committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(ILM_MSGS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/ilm_msgs)
set(ILM_MSGS_GENERATED ${ILM_MSGS_GEN_DIR}/ilm_msgs.cxx ${ILM_MSGS_GEN_DIR}/ilm_msgs.h
                       ${ILM_MSGS_GEN_DIR}/ilm_msgsPubSubTypes.cxx ${ILM_MSGS_GEN_DIR}/ilm_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${ILM_MSGS_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ILM_MSGS_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${ILM_MSGS_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl
  COMMENT "fastddsgen ilm_msgs.idl"
  VERBATIM)
add_library(ilm_msgs STATIC ${ILM_MSGS_GENERATED})
# Generated code: its own warnings are not ours to fix.
target_include_directories(ilm_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ilm_msgs PUBLIC fastrtps fastcdr)
set_target_properties(ilm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
