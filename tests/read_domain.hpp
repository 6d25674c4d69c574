// Test helper: parse and validate format v1 text as the C API does, keeping the outcome.
#pragma once
#include <string>

#include "core/failure.hpp"
#include "geometry/domain.hpp"
#include "geometry/parse.hpp"

namespace cbtest {

struct Outcome {
    bool ok = false;
    crossblock::Status status = crossblock::Status::ok;
    crossblock::SourceLocation where;
    std::string message;
};

// The domain keeps what was read even on failure; its name is "t.cbg" in every message.
inline Outcome read_into(crossblock::Domain& d, const std::string& text) {
    Outcome r;
    d.name = "t.cbg";
    try {
        crossblock::parse_cbg(d, text.data(), text.size());
        crossblock::validate_domain(d);
        r.ok = true;
    } catch (const crossblock::Failure& f) {
        r.status = f.status();
        r.where = f.where();
        r.message = f.message();
    }
    return r;
}

}  // namespace cbtest
