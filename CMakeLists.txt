cmake_minimum_required(VERSION 3.25)
project(kicklab VERSION 0.1.0 LANGUAGES CXX)

# Where the reference material (specs, papers, rcssserver3d recordings) lives. Tests that need it are
# skipped with a message when it is absent, e.g. on a user's fresh clone.
set(KICKLAB_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder with spec/, fixtures/ and papers/")
option(KICKLAB_WERROR "Treat warnings as errors" ON)
option(KICKLAB_BUILD_TESTS "Build the tests" ON)
option(KICKLAB_BUILD_FUZZ "Build libFuzzer targets with clang (if found)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
# Optimization across machines: rank 0 optimizes, the other ranks evaluate (src/opt/eval).
find_package(MPI REQUIRED COMPONENTS CXX)
# `kicklab plot`: PNG plots of optimization runs.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

include(cmake/kicklab.cmake)

add_subdirectory(src)
add_subdirectory(bench)

if(KICKLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
