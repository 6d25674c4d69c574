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

# The Fortran module, its tests and example, when a Fortran compiler is there.
include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  set(CROSSBLOCK_FORTRAN ON)
else()
  set(CROSSBLOCK_FORTRAN OFF)
  message(STATUS "crossblock: no Fortran compiler, the Fortran module is not built or tested")
endif()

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

# The examples an integrator reads first (examples/c, examples/fortran).
add_executable(decompose_c examples/c/decompose.c)
set_target_properties(decompose_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                             LINKER_LANGUAGE CXX)
target_compile_options(decompose_c PRIVATE -pedantic -Wall -Wextra -Werror)
target_link_libraries(decompose_c PRIVATE crossblock)

if(CROSSBLOCK_FORTRAN)
  # include/crossblock.f90 as a library: crossblock.mod in modules/crossblock, crossblock linked.
  add_library(crossblock_fortran STATIC include/crossblock.f90)
  set_target_properties(crossblock_fortran PROPERTIES
    Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/modules/crossblock)
  target_include_directories(crossblock_fortran PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/modules/crossblock)
  target_link_libraries(crossblock_fortran PUBLIC crossblock)
  if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
    set(CROSSBLOCK_FORTRAN_WARNINGS -std=f2008 -Wall -Wextra)
    target_compile_options(crossblock_fortran PRIVATE ${CROSSBLOCK_FORTRAN_WARNINGS} -Werror)
  endif()
  add_executable(decompose_f examples/fortran/decompose.f90)
  target_link_libraries(decompose_f PRIVATE crossblock_fortran)
  target_compile_options(decompose_f PRIVATE ${CROSSBLOCK_FORTRAN_WARNINGS})
endif()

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
  add_executable(fuzz_replay_pipeline fuzz/replay.cpp fuzz/fuzz_pipeline.cpp)
  target_link_libraries(fuzz_replay_pipeline PRIVATE crossblock)
  # The surface target calls the readers directly: it needs the library's own headers.
  add_executable(fuzz_replay_surface fuzz/replay.cpp fuzz/fuzz_surface.cpp)
  target_include_directories(fuzz_replay_surface PRIVATE src)
  target_link_libraries(fuzz_replay_surface PRIVATE crossblock)

  set(WD ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME unit COMMAND unit_tests WORKING_DIRECTORY ${WD})
  add_test(NAME c_api COMMAND c_api examples/geometries WORKING_DIRECTORY ${WD})
  add_test(NAME zero_alloc COMMAND zero_alloc examples/geometries WORKING_DIRECTORY ${WD})
  add_test(NAME fuzz_replay COMMAND fuzz_replay fuzz/corpus fuzz/regressions WORKING_DIRECTORY ${WD})
  add_test(NAME fuzz_replay_pipeline COMMAND fuzz_replay_pipeline fuzz/corpus_pipeline fuzz/regressions
           WORKING_DIRECTORY ${WD})
  add_test(NAME fuzz_replay_surface COMMAND fuzz_replay_surface fuzz/corpus_surface fuzz/regressions
           WORKING_DIRECTORY ${WD})
  add_test(NAME readme_example COMMAND readme_example)
  set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "\"status\": \"ok\"")
  add_test(NAME cli COMMAND sh tests/cli/cli_test.sh $<TARGET_FILE:crossblock_cli> WORKING_DIRECTORY ${WD})
  # The analytic surfaces written afresh, then the CLI on them and on the committed ones.
  add_executable(make_surfaces examples/geometries/make_surfaces.cpp)
  target_compile_options(make_surfaces PRIVATE ${CROSSBLOCK_WARNINGS})
  set(SURFACES_DIR ${CMAKE_CURRENT_BINARY_DIR}/surfaces)
  add_test(NAME surface_cli
           COMMAND sh -c "mkdir -p '${SURFACES_DIR}' && '$<TARGET_FILE:make_surfaces>' '${SURFACES_DIR}' >/dev/null && sh tests/cli/surface_cli_test.sh '$<TARGET_FILE:crossblock_cli>' '${SURFACES_DIR}'"
           WORKING_DIRECTORY ${WD})

  if(CROSSBLOCK_FORTRAN)
    add_library(fortran_checks STATIC tests/fortran/checks.f90)
    set_target_properties(fortran_checks PROPERTIES
      Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/modules/checks)
    target_include_directories(fortran_checks PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/modules/checks)
    foreach(name geometry errors memory results surface)
      add_executable(fortran_${name} tests/fortran/test_${name}.f90)
      set_target_properties(fortran_${name} PROPERTIES
        Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/modules/${name})
      target_link_libraries(fortran_${name} PRIVATE crossblock_fortran fortran_checks)
      if(CROSSBLOCK_FORTRAN_WARNINGS)
        target_compile_options(fortran_${name} PRIVATE ${CROSSBLOCK_FORTRAN_WARNINGS} -Wno-compare-reals)
      endif()
      add_test(NAME fortran_${name} COMMAND fortran_${name} examples/geometries WORKING_DIRECTORY ${WD})
    endforeach()
    add_executable(fortran_error_stop tests/fortran/error_stop.f90)
    target_link_libraries(fortran_error_stop PRIVATE crossblock_fortran)
    add_test(NAME fortran_error_stop
             COMMAND sh tests/fortran/error_stop.sh $<TARGET_FILE:fortran_error_stop> WORKING_DIRECTORY ${WD})
    add_executable(fortran_readme tests/fortran/readme.f90)
    target_link_libraries(fortran_readme PRIVATE crossblock_fortran)
    add_test(NAME fortran_readme COMMAND fortran_readme WORKING_DIRECTORY ${WD})
    set_tests_properties(fortran_readme PROPERTIES PASS_REGULAR_EXPRESSION "\"status\": \"ok\"")
    add_test(NAME fortran_bindings
             COMMAND ${CMAKE_COMMAND} -E env CC=${CMAKE_C_COMPILER} FC=${CMAKE_Fortran_COMPILER}
                     sh tests/fortran/check_bindings.sh include/crossblock.h include/crossblock.f90
             WORKING_DIRECTORY ${WD})
    add_test(NAME fortran_bindings_selftest
             COMMAND ${CMAKE_COMMAND} -E env CC=${CMAKE_C_COMPILER} FC=${CMAKE_Fortran_COMPILER}
                     sh tests/fortran/check_bindings.sh --selftest
             WORKING_DIRECTORY ${WD})
    add_test(NAME examples
             COMMAND sh tests/install/run_examples.sh $<TARGET_FILE:decompose_c> $<TARGET_FILE:decompose_f>
             WORKING_DIRECTORY ${WD})
  else()
    add_test(NAME examples COMMAND sh tests/install/run_examples.sh $<TARGET_FILE:decompose_c>
             WORKING_DIRECTORY ${WD})
  endif()
endif()

# The same layout as `make install`, with the same package file (lib/, include/, bin/).
install(TARGETS crossblock ARCHIVE DESTINATION lib)
install(TARGETS crossblock_cli RUNTIME DESTINATION bin)
# The Fortran module as source: .mod files are compiler-specific, so users compile it
# (crossblockConfig.cmake does, as crossblock::fortran, in a project with Fortran enabled).
install(FILES include/crossblock.h include/crossblock.f90 DESTINATION include)
install(FILES cmake/crossblockConfig.cmake DESTINATION lib/cmake/crossblock)
