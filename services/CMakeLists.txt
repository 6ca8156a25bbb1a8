# One folder per process of the service set, plus solver-common (the library both solvers share);
# each has its own CMakeLists.txt.
file(GLOB ILM_SERVICE_LISTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list ${ILM_SERVICE_LISTS})
  get_filename_component(service_dir ${list} DIRECTORY)
  add_subdirectory(${service_dir})
endforeach()
