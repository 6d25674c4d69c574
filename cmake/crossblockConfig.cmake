# find_package(crossblock) for an installation made by `make install PREFIX=...`:
# gives the imported target crossblock::crossblock (static library, C API header), and, in a
# project that enabled Fortran before find_package, crossblock::fortran: the module
# include/crossblock.f90 compiled by the project's own Fortran compiler (.mod files are
# compiler-specific), with crossblock::crossblock linked. CROSSBLOCK_FORTRAN_SOURCE is the
# path of that source, for projects that build the module themselves.
get_filename_component(_crossblock_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET crossblock::crossblock)
  add_library(crossblock::crossblock STATIC IMPORTED)
  set_target_properties(crossblock::crossblock PROPERTIES
    IMPORTED_LOCATION "${_crossblock_prefix}/lib/libcrossblock.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_crossblock_prefix}/include"
    IMPORTED_LINK_INTERFACE_LANGUAGES CXX)
  # CMake adds the C++ runtime only in projects that enabled CXX; a C or Fortran project
  # links it by name, as `pkg-config --libs crossblock` does.
  get_property(_crossblock_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if(NOT "CXX" IN_LIST _crossblock_languages)
    set_target_properties(crossblock::crossblock PROPERTIES INTERFACE_LINK_LIBRARIES "stdc++;m")
  endif()
endif()
set(CROSSBLOCK_FORTRAN_SOURCE "${_crossblock_prefix}/include/crossblock.f90")
get_property(_crossblock_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
if("Fortran" IN_LIST _crossblock_languages AND NOT TARGET crossblock::fortran)
  add_library(crossblock_fortran_module STATIC "${CROSSBLOCK_FORTRAN_SOURCE}")
  set_target_properties(crossblock_fortran_module PROPERTIES
    Fortran_MODULE_DIRECTORY "${CMAKE_BINARY_DIR}/crossblock_fortran_module")
  target_include_directories(crossblock_fortran_module PUBLIC "${CMAKE_BINARY_DIR}/crossblock_fortran_module")
  target_link_libraries(crossblock_fortran_module PUBLIC crossblock::crossblock)
  add_library(crossblock::fortran ALIAS crossblock_fortran_module)
endif()
unset(_crossblock_languages)
unset(_crossblock_prefix)
