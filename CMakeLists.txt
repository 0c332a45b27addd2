cmake_minimum_required(VERSION 3.16)
project(hexplan VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HEXPLAN_TESTS "Build the test suites (GoogleTest, the install test); ./test turns it on" OFF)
option(HEXPLAN_BENCH "Build the Google Benchmark microbenchmarks (tests/bench)" OFF)
option(HEXPLAN_WERROR "Treat warnings as errors" OFF)
option(HEXPLAN_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
# libFuzzer targets in tests/fuzz (clang only; scripts/fuzz configures build-fuzz/ with it).
option(HEXPLAN_FUZZ "Build the libFuzzer targets (clang, with ASan)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Warnings for the project's own code (not for third-party headers).
add_library(hexplan_warnings INTERFACE)
target_compile_options(hexplan_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor)
if(HEXPLAN_WERROR)
  target_compile_options(hexplan_warnings INTERFACE -Werror)
endif()
if(HEXPLAN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address)
endif()
if(HEXPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Static libraries go into the loadable renderer (server/render) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The installed layout: PREFIX/bin/hexplan, the renderer in PREFIX/lib/hexplan/, the data
# (web/, maps/, assets/) in PREFIX/share/hexplan/. The binary finds both relative to itself.
include(GNUInstallDirs)
set(HEXPLAN_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/hexplan")
set(HEXPLAN_INSTALL_PKGLIBDIR "${CMAKE_INSTALL_LIBDIR}/hexplan")
file(RELATIVE_PATH HEXPLAN_DATA_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${HEXPLAN_INSTALL_DATADIR}")
file(RELATIVE_PATH HEXPLAN_LIB_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${HEXPLAN_INSTALL_PKGLIBDIR}")
# A binary inside this build tree uses the source tree's data and the build tree's renderer.
set(HEXPLAN_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
set(HEXPLAN_BUILD_ROOT "${CMAKE_BINARY_DIR}")

# The libraries and the hexplan binary build as unity builds (CMake joins their sources, 8
# to a translation unit, so the heavy headers are parsed once per 8 files): about half the
# compile CPU of one unit per file (README, "Performance"). The test suites build file by
# file. -DHEXPLAN_UNITY=OFF builds every file alone.
option(HEXPLAN_UNITY "Unity build of the libraries and the hexplan binary" ON)
# A static library's objects need no other library built first (only headers, and the
# commit header, which hexplan_cli names by add_dependencies): without this the Makefile
# generator built the libraries one after the other, one core idle for much of the time
# (hexplan from scratch 97.8 s wall, 73.3 s with it; README, "Performance").
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)  # CMake 3.19 and later (Debian 12: 3.25)
set(CMAKE_UNITY_BUILD ${HEXPLAN_UNITY})
add_subdirectory(planner)
add_subdirectory(server)
set(CMAKE_UNITY_BUILD OFF)

install(TARGETS hexplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hexplan_render_module LIBRARY DESTINATION ${HEXPLAN_INSTALL_PKGLIBDIR})
install(DIRECTORY web maps assets DESTINATION ${HEXPLAN_INSTALL_DATADIR})

if(HEXPLAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXPLAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HEXPLAN_BENCH)
  add_subdirectory(tests/bench)
endif()
