# crossblock: the same library, CLI and tests as the Makefile (which remains the reference).
cmake_minimum_required(VERSION 3.16)
project(crossblock VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CROSSBLOCK_BUILD_TESTS "Build the tests (needs doctest)" ON)
set(CROSSBLOCK_WARNINGS -Wall -Wextra -Wpedantic)

file(GLOB CROSSBLOCK_SOURCES CONFIGURE_DEPENDS src/*.cpp src/*/*.cpp)
add_library(crossblock STATIC ${CROSSBLOCK_SOURCES})
add_library(crossblock::crossblock ALIAS crossblock)
target_include_directories(crossblock
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(crossblock PRIVATE ${CROSSBLOCK_WARNINGS})
# A C or Fortran program linking the static library needs the C++ runtime.
set_target_properties(crossblock PROPERTIES LINKER_LANGUAGE CXX)

add_executable(crossblock_cli examples/cli/main.cpp)
set_target_properties(crossblock_cli PROPERTIES OUTPUT_NAME crossblock)
target_link_libraries(crossblock_cli PRIVATE crossblock)
target_compile_options(crossblock_cli PRIVATE ${CROSSBLOCK_WARNINGS})

if(CROSSBLOCK_BUILD_TESTS)
  enable_testing()
  find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h)
  if(NOT DOCTEST_INCLUDE_DIR)
    message(FATAL_ERROR "doctest not found: install it (Debian: apt-get install doctest-dev), "
                        "or configure with -DCROSSBLOCK_BUILD_TESTS=OFF")
  endif()
  file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(unit_tests ${UNIT_SOURCES})
  target_include_directories(unit_tests PRIVATE ${DOCTEST_INCLUDE_DIR} src)
  target_link_libraries(unit_tests PRIVATE crossblock)
  target_compile_options(unit_tests PRIVATE ${CROSSBLOCK_WARNINGS})

  add_executable(c_api tests/c/c_api.c)
  set_target_properties(c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                         LINKER_LANGUAGE CXX)
  target_compile_options(c_api PRIVATE -pedantic -Wall -Wextra -Werror)
  target_link_libraries(c_api PRIVATE crossblock)

  add_executable(readme_example examples/c/readme.c)
  set_target_properties(readme_example PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
  target_link_libraries(readme_example PRIVATE crossblock)

  add_executable(zero_alloc tests/alloc/zero_alloc.cpp)
  target_link_libraries(zero_alloc PRIVATE crossblock)

  add_executable(fuzz_replay fuzz/replay.cpp fuzz/fuzz_geometry.cpp)
  target_link_libraries(fuzz_replay PRIVATE crossblock)

  set(WD ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME unit COMMAND unit_tests WORKING_DIRECTORY ${WD})
  add_test(NAME c_api COMMAND c_api examples/geometries WORKING_DIRECTORY ${WD})
  add_test(NAME zero_alloc COMMAND zero_alloc examples/geometries WORKING_DIRECTORY ${WD})
  add_test(NAME fuzz_replay COMMAND fuzz_replay fuzz/corpus fuzz/regressions WORKING_DIRECTORY ${WD})
  add_test(NAME readme_example COMMAND readme_example)
  set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "\"status\": \"ok\"")
  add_test(NAME cli COMMAND sh tests/cli/cli_test.sh $<TARGET_FILE:crossblock_cli> WORKING_DIRECTORY ${WD})
endif()

# The same layout as `make install`, with the same package file (lib/, include/, bin/).
install(TARGETS crossblock ARCHIVE DESTINATION lib)
install(TARGETS crossblock_cli RUNTIME DESTINATION bin)
install(FILES include/crossblock.h DESTINATION include)
install(FILES cmake/crossblockConfig.cmake DESTINATION lib/cmake/crossblock)
