// Readers and the writer of geometry text: format v1 (design §6) and Triangle's .poly.
#pragma once
#include <cstddef>
#include <memory_resource>
#include <string>

#include "geometry/domain.hpp"

namespace crossblock {

// Each reader fills an empty domain (its name already set, for messages) and throws
// Failure on bad input. They check the syntax and the values; validate_domain checks
// the shapes.
void parse_cbg(Domain& domain, const char* text, std::size_t length);
void parse_poly(Domain& domain, const char* text, std::size_t length);

// Writes the domain as format v1 text that parse_cbg reads back to the same domain:
// numbers in shortest round-trip form, circles as their points, the target size explicit.
void write_cbg(const Domain& domain, std::pmr::string& out);

}  // namespace crossblock
