// The library's version; crossblock.h repeats it as CB_VERSION_* (capi.cpp checks they agree).
#pragma once
#include <cstdint>

namespace crossblock {

constexpr int32_t kVersionMajor = 0;
constexpr int32_t kVersionMinor = 1;
constexpr int32_t kVersionPatch = 0;
constexpr int32_t kVersionNumber = kVersionMajor * 10000 + kVersionMinor * 100 + kVersionPatch;
constexpr const char* kVersionString = "0.1.0";

}  // namespace crossblock
