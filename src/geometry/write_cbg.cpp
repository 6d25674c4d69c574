// Writer of format v1 (design §6): what parse_cbg reads back to the same domain, bit for bit.
#include <charconv>

#include "geometry/parse.hpp"

namespace crossblock {

namespace {

// Shortest text that reads back to the same double, independent of the C locale.
void put_number(std::pmr::string& out, double v) {
    char buffer[32];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}

void put_point(std::pmr::string& out, const char* keyword, Vec2 p) {
    out += keyword;
    out += ' ';
    put_number(out, p.x);
    out += ' ';
    put_number(out, p.y);
    out += '\n';
}

}  // namespace

void write_cbg(const Domain& d, std::pmr::string& out) {
    out += "crossblock 1\n";
    double size = d.size > 0 ? d.size : d.target_size;
    if (size > 0) {
        out += "size ";
        put_number(out, size);
        out += '\n';
    }
    out += "weights ";
    put_number(out, d.w1);
    out += ' ';
    put_number(out, d.w2);
    out += '\n';
    for (const Loop& l : d.loops) {
        out += "loop\n";
        for (std::size_t i = 0; i < l.points.size(); ++i)
            put_point(out, l.marked_corner[i] ? "  c" : "  p", l.points[i]);
        out += "end\n";
    }
    for (const Feature& f : d.features) {
        out += "feature\n";
        for (Vec2 p : f.points) put_point(out, "  p", p);
        out += "end\n";
    }
    for (const MetricSample& s : d.metric) {
        out += "metric ";
        for (double v : {s.at.x, s.at.y, s.h1, s.h2, s.angle_deg}) {
            put_number(out, v);
            out += ' ';
        }
        out.back() = '\n';
    }
}

}  // namespace crossblock
