// A point or vector in space: tangent frames of the cross-field carry one (design §5).
#pragma once

namespace crossblock {

struct Vec3 {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
};

}  // namespace crossblock
