// Test helper: strict readers of the formatted 2-D multiblock PLOT3D text and of the block connectivity text (docs/connectivity.md).
//
// Each returns an error string, empty when the text is well-formed, so a test can CHECK it. They
// are written from the format descriptions alone, independent of the library's writers.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <system_error>
#include <vector>

#include "core/vec2.hpp"

namespace cbtest {

struct Plot3dGrid {
    int32_t points_i = 0, points_j = 0;     // vertex counts: StructuredGrid ni + 1, nj + 1
    std::vector<crossblock::Vec2> points;   // points[j * points_i + i]
};

struct ConnectivityEntry {
    enum Kind { to_grid, on_loop, on_lone_feature };
    int32_t grid_index = 0, side = 0, first = 0, last = 0;  // 1-based, as on the page
    Kind kind = to_grid;
    int32_t other_grid = 0, other_side = 0, other_first = 0, other_last = 0;  // kind to_grid
    int32_t loop = -1;     // kind on_loop
    int32_t feature = -1;  // kind on_lone_feature, or a grid run's "feature F"
    std::string name;      // after the loop's or feature's number, where the part has one
    int32_t line = 0;      // 1-based, for messages
};

namespace reader_detail {

// The text's lines without their '\n'; a missing final newline is an error of its own.
inline std::string split_lines(const std::string& text, std::vector<std::string>& lines) {
    lines.clear();
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos) return "the last line has no newline";
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return "";
}

// Tokens split by single spaces: an empty token (two spaces, a leading or trailing one) is an error.
inline bool split_single_spaces(const std::string& line, std::vector<std::string>& tokens) {
    tokens.clear();
    std::size_t start = 0;
    for (;;) {
        const std::size_t end = line.find(' ', start);
        const std::string token = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
        if (token.empty()) return false;
        tokens.push_back(token);
        if (end == std::string::npos) return true;
        start = end + 1;
    }
}

// Whitespace-separated tokens of a line (PLOT3D is list-directed: any blanks will do).
inline void split_blanks(const std::string& line, std::vector<std::string>& tokens) {
    tokens.clear();
    std::size_t k = 0;
    while (k < line.size()) {
        while (k < line.size() && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r')) ++k;
        const std::size_t start = k;
        while (k < line.size() && line[k] != ' ' && line[k] != '\t' && line[k] != '\r') ++k;
        if (k > start) tokens.push_back(line.substr(start, k - start));
    }
}

inline bool parse_int(const std::string& token, int32_t& value) {
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    return !token.empty() && result.ec == std::errc() && result.ptr == end;
}

// [A-Za-z_][A-Za-z0-9_.-]*: the names of loops and features (docs/geometry-format.md).
inline bool is_name(const std::string& token) {
    auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    if (token.empty() || !letter(token[0])) return false;
    for (char c : token)
        if (!letter(c) && !(c >= '0' && c <= '9') && c != '.' && c != '-') return false;
    return true;
}

inline bool parse_double(const std::string& token, double& value) {
    const char* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    return !token.empty() && result.ec == std::errc() && result.ptr == end;
}

}  // namespace reader_detail

// Line 1 the grid count alone, then one "ni nj" line per grid, then per grid all x then all y
// (i fastest), as many numbers a line as the writer likes, nothing after them.
inline std::string read_plot3d(const std::string& text, std::vector<Plot3dGrid>& grids) {
    using namespace reader_detail;
    grids.clear();
    std::vector<std::string> lines, tokens;
    if (std::string e = split_lines(text, lines); !e.empty()) return e;
    if (lines.empty()) return "empty text";
    split_blanks(lines[0], tokens);
    int32_t count = 0;
    if (tokens.size() != 1 || !parse_int(tokens[0], count) || count < 0) return "line 1 is not a grid count";
    if (lines.size() < std::size_t(count) + 1) return "fewer dimension lines than grids";
    int64_t numbers_wanted = 0;
    for (int32_t g = 0; g < count; ++g) {
        split_blanks(lines[std::size_t(g) + 1], tokens);
        Plot3dGrid grid;
        if (tokens.size() != 2 || !parse_int(tokens[0], grid.points_i) || !parse_int(tokens[1], grid.points_j) ||
            grid.points_i < 2 || grid.points_j < 2)
            return "line " + std::to_string(g + 2) + " is not two dimensions of at least 2";
        numbers_wanted += 2 * int64_t(grid.points_i) * grid.points_j;
        grids.push_back(grid);
    }
    std::vector<double> numbers;
    for (std::size_t k = std::size_t(count) + 1; k < lines.size(); ++k) {
        split_blanks(lines[k], tokens);
        if (tokens.empty()) return "line " + std::to_string(k + 1) + " is empty";
        for (const std::string& t : tokens) {
            double v = 0;
            if (!parse_double(t, v)) return "line " + std::to_string(k + 1) + ": '" + t + "' is not a number";
            numbers.push_back(v);
        }
    }
    if (int64_t(numbers.size()) != numbers_wanted)
        return std::to_string(numbers.size()) + " coordinates, the dimensions want " + std::to_string(numbers_wanted);
    std::size_t at = 0;
    for (Plot3dGrid& grid : grids) {
        const std::size_t n = std::size_t(grid.points_i) * std::size_t(grid.points_j);
        grid.points.resize(n);
        for (std::size_t k = 0; k < n; ++k) grid.points[k].x = numbers[at + k];
        for (std::size_t k = 0; k < n; ++k) grid.points[k].y = numbers[at + n + k];
        at += 2 * n;
    }
    return "";
}

// "# crossblock block connectivity 1", the grid count, then run lines (and '#' comment lines).
// Checks the syntax and the ranges that need no grid dimensions: grids 1..count, sides 1..4,
// first < last, first >= 1, other_first != other_last, loops and features >= 0; a name after
// a loop's or feature's number, if any, of the characters a name may have.
inline std::string read_connectivity(const std::string& text, int32_t& grid_count, std::vector<ConnectivityEntry>& entries) {
    using namespace reader_detail;
    entries.clear();
    grid_count = 0;
    std::vector<std::string> lines, t;
    if (std::string e = split_lines(text, lines); !e.empty()) return e;
    if (lines.size() < 2) return "no header and grid count";
    if (lines[0] != "# crossblock block connectivity 1") return "line 1 is not the header";
    if (!parse_int(lines[1], grid_count) || grid_count < 0) return "line 2 is not a grid count";
    for (std::size_t k = 2; k < lines.size(); ++k) {
        const std::string where = "line " + std::to_string(k + 1) + ": ";
        if (!lines[k].empty() && lines[k][0] == '#') continue;
        if (!split_single_spaces(lines[k], t)) return where + "not single-space separated";
        ConnectivityEntry e;
        e.line = int32_t(k + 1);
        if (t.size() < 7 || !parse_int(t[0], e.grid_index) || !parse_int(t[1], e.side) || !parse_int(t[2], e.first) ||
            !parse_int(t[3], e.last) || t[4] != "->")
            return where + "no 'g side i1 i2 ->'";
        if (e.grid_index < 1 || e.grid_index > grid_count || e.side < 1 || e.side > 4 || e.first < 1 || e.first >= e.last)
            return where + "grid, side or range out of bounds";
        if (t[5] == "grid") {
            e.kind = ConnectivityEntry::to_grid;
            if ((t.size() != 10 && t.size() != 12 && t.size() != 13) || !parse_int(t[6], e.other_grid) ||
                !parse_int(t[7], e.other_side) || !parse_int(t[8], e.other_first) || !parse_int(t[9], e.other_last))
                return where + "not 'grid g2 s2 k1 k2 [feature F [NAME]]'";
            if (e.other_grid < 1 || e.other_grid > grid_count || e.other_side < 1 || e.other_side > 4 ||
                e.other_first < 1 || e.other_last < 1 || e.other_first == e.other_last)
                return where + "partner grid, side or range out of bounds";
            if (t.size() >= 12 && (t[10] != "feature" || !parse_int(t[11], e.feature) || e.feature < 0))
                return where + "not 'feature F' after the partner";
            if (t.size() == 13) e.name = t[12];
        } else if (t[5] == "boundary" && (t.size() == 8 || t.size() == 9) && t[6] == "loop") {
            e.kind = ConnectivityEntry::on_loop;
            if (!parse_int(t[7], e.loop) || e.loop < 0) return where + "not a loop index";
        } else if (t[5] == "boundary" && (t.size() == 8 || t.size() == 9) && t[6] == "feature") {
            e.kind = ConnectivityEntry::on_lone_feature;
            if (!parse_int(t[7], e.feature) || e.feature < 0) return where + "not a feature index";
        } else {
            return where + "neither 'grid' nor 'boundary loop' nor 'boundary feature'";
        }
        if (t[5] == "boundary" && t.size() == 9) e.name = t[8];
        if ((t.size() == 9 || t.size() == 13) && !is_name(e.name)) return where + "'" + e.name + "' is not a name";
        entries.push_back(e);
    }
    return "";
}

}  // namespace cbtest
