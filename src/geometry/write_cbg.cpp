// Writer of format v1 (design §6): what parse_cbg reads back to the same domain, bit for bit.
#include "geometry/parse.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

void put_point(std::pmr::string& out, const char* keyword, Vec2 p) {
    out += keyword;
    out += ' ';
    append_number(out, p.x);
    out += ' ';
    append_number(out, p.y);
    out += '\n';
}

// "loop\n", or "loop NAME\n" for a part with a name of its own (not a default one).
template <class Part>
void put_opening(std::pmr::string& out, const char* keyword, const Part& part) {
    out += keyword;
    if (part.named) {
        out += ' ';
        out += part.name;
    }
    out += '\n';
}

}  // namespace

void write_cbg(const Domain& d, std::pmr::string& out) {
    out += "crossblock 1\n";
    double size = d.size > 0 ? d.size : d.target_size;
    if (size > 0) {
        out += "size ";
        append_number(out, size);
        out += '\n';
    }
    out += "weights ";
    append_number(out, d.w1);
    out += ' ';
    append_number(out, d.w2);
    out += '\n';
    for (const Loop& l : d.loops) {
        put_opening(out, "loop", l);
        for (std::size_t i = 0; i < l.points.size(); ++i)
            put_point(out, l.marked_corner[i] ? "  c" : "  p", l.points[i]);
        out += "end\n";
    }
    for (const Feature& f : d.features) {
        put_opening(out, "feature", f);
        for (Vec2 p : f.points) put_point(out, "  p", p);
        out += "end\n";
    }
    for (const MetricSample& s : d.metric) {
        out += "metric ";
        for (double v : {s.at.x, s.at.y, s.h1, s.h2, s.angle_deg}) {
            append_number(out, v);
            out += ' ';
        }
        out.back() = '\n';
    }
    for (const Grade& g : d.grades) {
        out += "grade ";
        out += g.name;
        out += ' ';
        append_number(out, g.h);
        out += ' ';
        append_number(out, g.rate);
        out += '\n';
    }
    for (const Layer& l : d.layers) {
        out += "layer ";
        out += l.name;
        for (double v : {l.h1, l.rate, l.thickness}) {
            out += ' ';
            append_number(out, v);
        }
        out += '\n';
    }
}

}  // namespace crossblock
