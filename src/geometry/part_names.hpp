// Names of loops and features (issue 16): the input's, or loop_<i> / feature_<j> by their place in the domain.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <string>
#include <string_view>

#include "geometry/domain.hpp"

namespace crossblock {

// Whether a token starts like a name ([A-Za-z_]): never like a number, so that the circle's
// optional point count and its optional name cannot be mistaken for each other.
bool starts_like_a_name(std::string_view token);

// Why `name` cannot name a loop or feature, or nullptr when it can. A name matches
// [A-Za-z_][A-Za-z0-9_.-]*, is never a number (inf, infinity, nan in any case), and is not of
// the forms loop_<digits> and feature_<digits>, which are the names of the parts without one.
const char* name_problem(std::string_view name);

// The name a loop or feature goes by in every output: its own, or loop_<i> / feature_<j>,
// i and j its index in the domain (once validated the outer loop is loop 0: loop_0, and
// validation stores these names in the parts).
void append_loop_name(const Domain& d, int32_t loop, std::pmr::string& out);
void append_feature_name(const Domain& d, int32_t feature, std::pmr::string& out);

// Whether any loop or feature has a name of its own (given by the input: `named`). The files that said nothing of names
// before (VTK field data) say them only then, so that unnamed input keeps its files byte for byte.
bool has_part_names(const Domain& d);

// The loop or feature whose own (given) name is `name`: feature false for a loop; index -1 if none.
struct NamedPart {
    bool feature = false;
    int32_t index = -1;
};
NamedPart find_named_part(const Domain& d, std::string_view name);

}  // namespace crossblock
