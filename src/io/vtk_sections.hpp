// What the legacy VTK writers share: a data array's header, and an array of integers.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <string>

#include "io/text.hpp"

namespace crossblock {

// "SCALARS <name> <type> 1" and the default lookup table: what every array is headed by.
inline void write_vtk_scalars_header(const char* name, const char* type, std::pmr::string& out) {
    out += "SCALARS ";
    out += name;
    out += ' ';
    out += type;
    out += " 1\nLOOKUP_TABLE default\n";
}

// An int array, one value a line; Values holds integers or enums of them.
template <class Values>
void write_vtk_int_scalars(const char* name, const Values& values, std::pmr::string& out) {
    write_vtk_scalars_header(name, "int", out);
    for (auto v : values) {
        append_integer(out, int64_t(v));
        out += '\n';
    }
}

}  // namespace crossblock
