add_subdirectory(ilm-solver)
