// Names of loops and features (issue 16): what a name may be, and the name each part goes by.
#include "geometry/part_names.hpp"

#include "io/text.hpp"

namespace crossblock {

namespace {

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_letter(c) || is_digit(c) || c == '_' || c == '.' || c == '-'; }

bool equals_ignoring_case(std::string_view text, std::string_view lower) {
    if (text.size() != lower.size()) return false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
        if (c != lower[i]) return false;
    }
    return true;
}

// prefix followed by one digit or more: "loop_12" for "loop_".
bool is_numbered(std::string_view name, std::string_view prefix) {
    if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return false;
    for (char c : name.substr(prefix.size()))
        if (!is_digit(c)) return false;
    return true;
}

}  // namespace

bool starts_like_a_name(std::string_view token) {
    return !token.empty() && (is_letter(token[0]) || token[0] == '_');
}

const char* name_problem(std::string_view name) {
    if (!starts_like_a_name(name)) return "a name starts with a letter or '_'";
    for (char c : name)
        if (!is_name_char(c)) return "a name holds only letters, digits, '_', '.' and '-'";
    // What strtod and from_chars read as numbers among the words a name could be.
    for (const char* number : {"inf", "infinity", "nan"})
        if (equals_ignoring_case(name, number)) return "a name is never a number";
    if (is_numbered(name, "loop_") || is_numbered(name, "feature_"))
        return "loop_<digits> and feature_<digits> are the names of the parts without one";
    return nullptr;
}

// The default names are computed here, not read from the parts, so that they are right
// before validation too (and validation stores them, for views that must not allocate).
void append_loop_name(const Domain& d, int32_t loop, std::pmr::string& out) {
    const Loop& l = d.loops[std::size_t(loop)];
    if (l.named) {
        out += l.name;
        return;
    }
    out += "loop_";
    append_integer(out, loop);
}

void append_feature_name(const Domain& d, int32_t feature, std::pmr::string& out) {
    const Feature& f = d.features[std::size_t(feature)];
    if (f.named) {
        out += f.name;
        return;
    }
    out += "feature_";
    append_integer(out, feature);
}

bool has_part_names(const Domain& d) {
    for (const Loop& l : d.loops)
        if (l.named) return true;
    for (const Feature& f : d.features)
        if (f.named) return true;
    return false;
}

NamedPart find_named_part(const Domain& d, std::string_view name) {
    for (std::size_t i = 0; i < d.loops.size(); ++i)
        if (d.loops[i].named && d.loops[i].name == name) return {false, int32_t(i)};
    for (std::size_t j = 0; j < d.features.size(); ++j)
        if (d.features[j].named && d.features[j].name == name) return {true, int32_t(j)};
    return {};
}

}  // namespace crossblock
