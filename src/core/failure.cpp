// Failure construction and the status strings.
#include "core/failure.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace crossblock {

Failure::Failure(Status status, SourceLocation where, const char* message)
    : status_(status), where_(where) {
    std::snprintf(message_, sizeof message_, "%s", message);
}

void fail(Status status, SourceLocation where, const char* format, ...) {
    char text[Failure::kMessageCapacity];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    throw Failure(status, where, text);
}

const char* status_string(Status s) {
    switch (s) {
    case Status::ok: return "ok";
    case Status::usage: return "invalid argument";
    case Status::parse: return "syntax error in input";
    case Status::geometry: return "invalid geometry";
    case Status::nomem: return "out of memory";
    case Status::limit: return "a documented limit was exceeded";
    case Status::io: return "input/output error";
    case Status::not_implemented: return "stage not implemented yet";
    case Status::stage: return "a pipeline stage failed";
    case Status::cancelled: return "cancelled by the progress callback";
    case Status::internal: return "internal error";
    }
    return "unknown status";
}

}  // namespace crossblock
