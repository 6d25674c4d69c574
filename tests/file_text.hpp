// Test helper: a data file's whole text, the test failing with its path if it cannot be read.
#pragma once
#include <fstream>
#include <sstream>
#include <string>

#include <doctest/doctest.h>

namespace cbtest {

inline std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), "cannot read " << path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace cbtest
