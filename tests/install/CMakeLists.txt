# A project outside the tree that uses an installed crossblock, as an integrator would:
#   cmake -S tests/install -B build/install-check -DCMAKE_PREFIX_PATH=/opt/cb
# builds the C example with crossblock::crossblock and the Fortran example with
# crossblock::fortran (the module compiled here, by this project's Fortran compiler).
cmake_minimum_required(VERSION 3.16)
project(crossblock_install_check LANGUAGES C Fortran)

find_package(crossblock REQUIRED CONFIG)

add_executable(decompose_c ../../examples/c/decompose.c)
set_target_properties(decompose_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(decompose_c PRIVATE crossblock::crossblock)

add_executable(decompose_f ../../examples/fortran/decompose.f90)
target_link_libraries(decompose_f PRIVATE crossblock::fortran)
