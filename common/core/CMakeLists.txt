# ilm_core: the algorithm library. Eigen only: no DDS, no YAML, no logging, no exceptions on the
# hot path. If a header here ever includes anything else, the layering is broken.
# Sources in folders by concept (src/<concept>/), as the public headers (include/ilm/core/<concept>/).
file(GLOB_RECURSE ILM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ilm_core STATIC ${ILM_CORE_SOURCES})
target_include_directories(ilm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ilm_core PUBLIC Eigen3::Eigen PRIVATE ilm_warnings)
# Nothing here reads errno, and keeping it for sqrt of a negative stops GCC from vectorizing
# (or even inlining) the square roots of the association's distances.
target_compile_options(ilm_core PRIVATE -fno-math-errno)
set_target_properties(ilm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
