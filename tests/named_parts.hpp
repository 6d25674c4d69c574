// Test helper: the names of loops and features (issue 16) as the files should give them, and a format v1 text with every part named, so that a domain can be run with and without names.
#pragma once
#include <cstddef>
#include <string>

#include "geometry/domain.hpp"

namespace cbtest {

// The name the files call loop i or feature j: the one the input gave, or loop_<i> / feature_<j>.
inline std::string loop_group(const crossblock::Domain& d, std::size_t i) {
    return d.loops[i].named ? std::string(d.loops[i].name) : "loop_" + std::to_string(i);
}
inline std::string feature_group(const crossblock::Domain& d, std::size_t j) {
    return d.features[j].named ? std::string(d.features[j].name) : "feature_" + std::to_string(j);
}

// The text with a name on every bare "loop" and "feature" line (as tests/domains.hpp writes
// them), in file order: "wall-0", "wall-1", ... and "cut.0", ..., spellings that use the
// characters a name may have beyond letters and digits.
inline std::string with_part_names(const std::string& text) {
    std::string out;
    int loops = 0, features = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        if (line == "loop")
            out += "loop wall-" + std::to_string(loops++);
        else if (line == "feature")
            out += "feature cut." + std::to_string(features++);
        else
            out += line;
        if (end < text.size()) out += '\n';
        start = end + 1;
    }
    return out;
}

}  // namespace cbtest
