# libFuzzer targets of the case-file, CSV, state-file and checkpoint readers (SHEETFLOW_FUZZ=ON, clang;
# scripts/fuzz.sh builds and runs them). Everything here is compiled with -fsanitize=fuzzer-no-link and
# the sanitizers (top-level CMakeLists.txt); each target then links libFuzzer's main.

# The core library without app/: no reader lives there, and its CLI11 (and MPI) files take most of the
# build. Its dependencies and definitions follow sheetflow_core's in the top-level CMakeLists.txt.
set(FUZZ_CORE_SOURCES ${SHEETFLOW_SOURCES})
list(FILTER FUZZ_CORE_SOURCES EXCLUDE REGEX ".*/app/.*")
add_library(sheetflow_fuzz_core STATIC ${FUZZ_CORE_SOURCES})
target_include_directories(sheetflow_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sheetflow_fuzz_core PUBLIC tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX PkgConfig::HDF5 ZLIB::ZLIB
                      PRIVATE sheetflow_warnings)
target_compile_definitions(sheetflow_fuzz_core PUBLIC SHEETFLOW_VERSION="${PROJECT_VERSION}"
                           SHEETFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(SHEETFLOW_FUZZERS case_text_fuzzer sizes_csv_fuzzer series_csv_fuzzer state_file_fuzzer checkpoint_fuzzer)
foreach(target ${SHEETFLOW_FUZZERS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE sheetflow_fuzz_core sheetflow_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes the valid checkpoint seeds (they hold the version and the scene's layout: scripts/fuzz.sh --seeds).
add_executable(checkpoint_seeds checkpoint_seeds.cpp)
target_link_libraries(checkpoint_seeds PRIVATE sheetflow_fuzz_core sheetflow_warnings)

# `cmake --build build-fuzz --target fuzzers`: these alone, not the program or the tests.
add_custom_target(fuzzers DEPENDS ${SHEETFLOW_FUZZERS} checkpoint_seeds)
