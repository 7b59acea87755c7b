cmake_minimum_required(VERSION 3.25)
project(cmracd VERSION 0.1.0 LANGUAGES CXX)

# Layout and contracts: ../shared/DESIGN.md. Dependencies come from Debian
# packages only (scripts/install_deps.sh) and are found with find_package.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CMRACD_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CMRACD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CMRACD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CMRACD_BUILD_BENCH "Build the Google Benchmark programs" ON)

include(cmake/Warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Every target includes from the project root: #include "ident/rls.hpp".
add_subdirectory(ident)
add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(testing)
add_subdirectory(tools)

if(CMRACD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(CMRACD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)
