# find_package(crossblock) for an installation made by `make install PREFIX=...`:
# gives the imported target crossblock::crossblock (static library, C API header).
get_filename_component(_crossblock_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET crossblock::crossblock)
  add_library(crossblock::crossblock STATIC IMPORTED)
  set_target_properties(crossblock::crossblock PROPERTIES
    IMPORTED_LOCATION "${_crossblock_prefix}/lib/libcrossblock.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_crossblock_prefix}/include"
    IMPORTED_LINK_INTERFACE_LANGUAGES CXX)
endif()
unset(_crossblock_prefix)
