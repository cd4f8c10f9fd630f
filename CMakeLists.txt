# sheetflow: discrete-element model of sheet-flow sediment transport under waves.
cmake_minimum_required(VERSION 3.25)
project(sheetflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHEETFLOW_WERROR "Treat warnings as errors" OFF)
option(SHEETFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHEETFLOW_BUILD_TESTS "Build the test suite" ON)
option(SHEETFLOW_BUILD_BENCH "Build the benchmarks" ON)
option(SHEETFLOW_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)

# Optimisation target. "auto" (the default) builds for x86-64-v3 (AVX2 and FMA: Intel since 2013, AMD since
# 2015) when the building machine runs it, else for x86-64-v2 (every x86-64 machine since ~2009); v3 is
# ~15 % faster on the King bed (docs/PERFORMANCE.md, session 9). A binary for other machines: set
# -DSHEETFLOW_MARCH=x86-64-v2. FMA changes round-off, so runs built for v2 and v3 differ like runs with
# different thread counts (the same statistics, not the same bits).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(SHEETFLOW_MARCH "auto" CACHE STRING "x86-64 target (-march=...): auto, x86-64-v2, x86-64-v3, native")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(sheetflow_march "${SHEETFLOW_MARCH}")
  if(sheetflow_march STREQUAL "auto")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                          SHEETFLOW_HOST_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(SHEETFLOW_HOST_RUNS_X86_64_V3)
      set(sheetflow_march "x86-64-v3")
    else()
      set(sheetflow_march "x86-64-v2")
    endif()
  endif()
  message(STATUS "sheetflow: -march=${sheetflow_march}")
  add_compile_options(-march=${sheetflow_march})
endif()

add_library(sheetflow_warnings INTERFACE)
target_compile_options(sheetflow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(SHEETFLOW_WERROR)
  target_compile_options(sheetflow_warnings INTERFACE -Werror)
endif()
if(SHEETFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SHEETFLOW_FUZZ)
  # Coverage for libFuzzer and ASan+UBSan in everything, so that the readers' own code guides the search
  # and any memory or undefined-behaviour error stops it (fuzz/README.md).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHEETFLOW_FUZZ needs clang (CXX=clang++): libFuzzer is part of LLVM")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
# HDF5 through pkg-config (Debian libhdf5-dev, serial): FindHDF5 needs the C language enabled.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
find_package(ZLIB REQUIRED)
# OpenMPI (Debian libopenmpi-dev): `sheetflow sweep` spreads its cases over the ranks of an mpirun or srun job.
find_package(MPI REQUIRED COMPONENTS CXX)

# The engine and everything but main(): one library, so tests and benchmarks link what the program runs.
file(GLOB_RECURSE SHEETFLOW_SOURCES CONFIGURE_DEPENDS src/sheetflow/*.cpp)
list(FILTER SHEETFLOW_SOURCES EXCLUDE REGEX ".*/app/main\\.cpp$")
add_library(sheetflow_core STATIC ${SHEETFLOW_SOURCES})
# The pair loop's batched contact law vectorizes only with these (src/sheetflow/contact/pair_contacts.cpp).
set_source_files_properties(src/sheetflow/contact/pair_contacts.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_include_directories(sheetflow_core PUBLIC src)
target_link_libraries(sheetflow_core PUBLIC tomlplusplus::tomlplusplus CLI11::CLI11 OpenMP::OpenMP_CXX PkgConfig::HDF5
                      ZLIB::ZLIB PRIVATE sheetflow_warnings)
# Only app/mpi_ranks.cpp includes mpi.h: nothing else sees MPI.
target_link_libraries(sheetflow_core PRIVATE MPI::MPI_CXX)
target_compile_definitions(sheetflow_core PUBLIC SHEETFLOW_VERSION="${PROJECT_VERSION}"
                           SHEETFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sheetflow src/sheetflow/app/main.cpp)
target_link_libraries(sheetflow PRIVATE sheetflow_core sheetflow_warnings)

if(SHEETFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHEETFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHEETFLOW_FUZZ)
  add_subdirectory(fuzz)
endif()
