# ilm-node: the components of the other service folders in one process (docs/composition.md).
add_executable(ilm-node main.cpp)
target_link_libraries(ilm-node PRIVATE ilm_perception_component ilm_ilm_solver_component ilm_amcl_component
                                       ilm_fusion_component ilm_gamecontroller_component ilm_dds ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-node)
