cmake_minimum_required(VERSION 3.16)

# deal.II's own CMake defaults to Debug for this install (40x slower): default to Release here,
# before deal.II's macros get a chance to choose.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug, Release or RelWithDebInfo" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

project(interlock VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(INTERLOCK_NATIVE "Compile the DEM kernels for this machine's CPU (-march=native)" ON)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/deal.II/cmake $ENV{DEAL_II_DIR})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX C)
find_package(GTest REQUIRED)
# HDF5: deal.II's (the openmpi build, /usr/include/hdf5/openmpi) comes with deal.II's targets;
# a separate find_package(HDF5) would pick the serial build and mix two libhdf5.

# Warnings for the project's own code (deal.II's headers come in as system headers).
set(INTERLOCK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-unused-parameter)

include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native INTERLOCK_HAS_MARCH_NATIVE)

# interlock_setup_target(<target>): deal.II include paths, definitions and the release library,
# our warnings and optimisation flags.
function(interlock_setup_target target)
  # deal_ii_setup_target() links with the plain target_link_libraries signature, so every
  # target_link_libraries() call in this project uses the plain signature too.
  deal_ii_setup_target(${target} RELEASE)
  target_compile_options(${target} PRIVATE ${INTERLOCK_WARNINGS})
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    # Not -fno-math-errno: it lets GCC vectorise log/cos through libmvec, whose last-bit
    # results differ from the scalar ones and change the generated shape templates.
    target_compile_options(${target} PRIVATE -O3)
    if(INTERLOCK_NATIVE AND INTERLOCK_HAS_MARCH_NATIVE)
      target_compile_options(${target} PRIVATE -march=native)
    endif()
  endif()
endfunction()

add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(apps)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
