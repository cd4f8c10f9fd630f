# One test program per folder of tests/, each test discovered by CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TEST_DIRS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_DIRS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
    if(srcs)
      add_executable(test_${dir} ${srcs})
      target_link_libraries(test_${dir} PRIVATE sheetflow_core sheetflow_warnings GTest::gtest_main)
      target_compile_definitions(test_${dir} PRIVATE SHEETFLOW_BINARY="$<TARGET_FILE:sheetflow>")
      add_dependencies(test_${dir} sheetflow)
      # Tests run side by side (ctest -j): OpenMP threads that wait by sleeping, not spinning, so that a
      # two-thread test sharing a core with others does not stall at every barrier.
      gtest_discover_tests(test_${dir} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900
                           ENVIRONMENT "OMP_WAIT_POLICY=passive")
    endif()
  endif()
endforeach()
