// Status codes of the library, mirrored one-to-one by the CB_ codes of crossblock.h.
#pragma once
#include <cstdint>

namespace crossblock {

// Appended, never renumbered: the values are part of the C ABI (capi.cpp checks them).
enum class Status : int32_t {
    ok = 0,
    usage = 1,
    parse = 2,
    geometry = 3,
    nomem = 4,
    limit = 5,
    io = 6,
    not_implemented = 7,
    stage = 8,
    cancelled = 9,
    internal = 10,
};

const char* status_string(Status s);

}  // namespace crossblock
