// The mathematical constants the stages share, so that each is written once.
#pragma once

namespace crossblock {

constexpr double kPi = 3.14159265358979323846;

}  // namespace crossblock
