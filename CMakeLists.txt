cmake_minimum_required(VERSION 3.22)
project(froth VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Portable -O3: no -march, the binary may run on other nodes of a cluster.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

option(FROTH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FROTH_BUILD_BENCH "Build the Google Benchmark micro-suite" OFF)
option(FROTH_OPENMP "Use OpenMP threads" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
if(FROTH_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# Common warnings and include root: sources include "engine/...", "db/...", "sweep/...".
add_library(froth_options INTERFACE)
target_compile_options(froth_options INTERFACE -Wall -Wextra)
target_include_directories(froth_options INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
if(FROTH_OPENMP)
  target_link_libraries(froth_options INTERFACE OpenMP::OpenMP_CXX)
else()
  target_compile_options(froth_options INTERFACE -Wno-unknown-pragmas)  # the loops run serially
endif()

# Version header, regenerated on every build so `froth --version` names the current revision.
add_custom_target(froth_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/froth_build_info.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/froth_build_info.hpp)

add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(sweep)
add_subdirectory(cli)

if(FROTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FROTH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
