cmake_minimum_required(VERSION 3.25)
project(ilm_localization VERSION 0.1.0 LANGUAGES CXX)

# Layered targets (see ../shared/DESIGN.md and README.md):
#   ilm_core    common/core    the algorithms; links Eigen only
#   ilm_sim     common/sim     camera and noise model for generators and tests; links ilm_core
#   ilm_config  common/config  YAML -> typed config structs with validation; links yaml-cpp
#   tools/      offline programs (ilm-localize, the sample-log generator, benchmarks)
option(ILM_BUILD_TESTS "Build the unit tests" ON)
option(ILM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ILM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings on for every target of the project (not for the system headers it includes).
add_library(ilm_warnings INTERFACE)
target_compile_options(ilm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion -Wnon-virtual-dtor)
if(ILM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(common/core)
add_subdirectory(common/sim)
add_subdirectory(common/config)
add_subdirectory(tools)

if(ILM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
