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
# ilm_msgs_idl.hpp: the IDL text itself, for recordings that carry their schema (MCAP's omgidl
# schemas: ilm/dds/mcap_recorder.hpp). Written at configure time; a change of the IDL reconfigures.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/ilm_msgs.idl ILM_MSGS_IDL_TEXT)
file(CONFIGURE OUTPUT ${ILM_MSGS_GEN_DIR}/ilm_msgs_idl.hpp
     CONTENT "#pragma once\n// Generated from idl/ilm_msgs.idl at configure time: the IDL text (omgidl schemas).\nnamespace ilm::msg {\ninline constexpr const char* kIlmMsgsIdl = R\"ILM_IDL(@ILM_MSGS_IDL_TEXT@)ILM_IDL\";\n}\n"
     @ONLY)
