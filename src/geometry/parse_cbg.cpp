// Reader of the geometry text format, version 1 (design §6).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string_view>

#include "core/constants.hpp"
#include "geometry/diagnostic.hpp"
#include "geometry/limits.hpp"
#include "geometry/line_reader.hpp"
#include "geometry/parse.hpp"
#include "geometry/part_names.hpp"

namespace crossblock {

namespace {


// A circle keeps its centre until the whole file is read, since the number of its
// points follows the target size, which may be given later or come from the bounding box.
struct PendingCircle {
    std::size_t loop;
    Vec2 centre;
    double radius;
    int64_t points;  // 0: from the target size
};

// Where each name was given, by name: a name is unique in the file (issue 16).
using NameTable = std::pmr::map<std::string_view, SourceLocation>;

class CbgReader {
public:
    CbgReader(Domain& domain, const char* text, std::size_t length)
        : d_(domain), in_(domain, text, length), circles_(domain.loops.get_allocator().resource()),
          names_(domain.loops.get_allocator().resource()) {}

    void read() {
        read_header();
        while (in_.next_statement()) statement();
        if (open_ != Open::none)
            in_.fail_at(Status::parse, open_where_, "%s is never closed with 'end'",
                        open_ == Open::loop ? "loop" : "feature");
        if (d_.loops.empty())
            in_.fail_at(Status::geometry, in_.end_of_input(),
                        "no loop: a domain needs an outer boundary loop");
        place_circles();
    }

private:
    enum class Open { none, loop, feature };

    void read_header() {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "empty input: expected 'crossblock 1' as the first statement");
        Token t = in_.next();
        if (t.text != "crossblock")
            in_.fail_at(Status::parse, t.where,
                        "expected 'crossblock 1' as the first statement");
        SourceLocation version_at = in_.here();
        // Any integer is a version number; only its value decides whether it is supported.
        int64_t version = in_.integer("the format version", INT64_MIN, INT64_MAX);
        if (version != 1)
            in_.fail_at(Status::parse, version_at,
                        "format version %lld is not supported (this library reads version 1)",
                        static_cast<long long>(version));
        in_.expect_line_end("'crossblock 1'");
    }

    void statement() {
        Token t = in_.next();
        std::string_view k = t.text;
        if (k == "p" || k == "c") return point(t, k == "c");
        if (k == "end") return end(t);
        if (k == "loop" || k == "feature" || k == "circle" || k == "rect" || k == "size" ||
            k == "weights" || k == "metric" || k == "grade" || k == "layer" || k == "crossblock") {
            if (open_ != Open::none)
                in_.fail_at(Status::parse, t.where,
                            "'%.*s' inside the %s started at line %d: close it with 'end' first",
                            int(k.size()), k.data(), open_ == Open::loop ? "loop" : "feature",
                            int(open_where_.line));
        }
        if (k == "loop") return begin(t, Open::loop);
        if (k == "feature") return begin(t, Open::feature);
        if (k == "circle") return circle(t);
        if (k == "rect") return rect(t);
        if (k == "size") return size(t);
        if (k == "weights") return weights(t);
        if (k == "metric") return metric(t);
        if (k == "grade") return grade();
        if (k == "layer") return layer();
        if (k == "crossblock")
            in_.fail_at(Status::parse, t.where, "'crossblock' may only be the first statement");
        char quoted[256];
        in_.fail_at(Status::parse, t.where, "unknown keyword '%s'",
                    quote_token(k.data(), k.size(), quoted, sizeof quoted));
    }

    void count_vertex(SourceLocation where) {
        if (++vertices_ > kMaxInputVertices)
            in_.fail_at(Status::limit, where, "more than %lld vertices in the input",
                        static_cast<long long>(kMaxInputVertices));
    }

    // The optional NAME that ends a loop, feature, rect or circle statement (issue 16), or empty.
    // `after` is the statement before it, for the message about a token that is no name at all.
    std::string_view optional_name(const char* after) {
        if (in_.at_line_end()) return {};
        Token t = in_.next();
        char quoted[256];
        quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted);
        if (!starts_like_a_name(t.text))
            in_.fail_at(Status::parse, t.where, "unexpected '%s' after %s (a name starts with a letter or '_')",
                        quoted, after);
        if (const char* why = name_problem(t.text))
            in_.fail_at(Status::parse, t.where, "'%s' is not a name: %s", quoted, why);
        auto [first, fresh] = names_.emplace(t.text, t.where);
        if (!fresh)
            in_.fail_at(Status::parse, t.where, "the name '%s' is already given at line %d, column %d", quoted,
                        int(first->second.line), int(first->second.column));
        return t.text;
    }

    template <class Part>
    static void set_name(Part& part, std::string_view name) {
        part.name = name;
        part.named = !name.empty();
    }

    void begin(const Token& t, Open what) {
        std::string_view name = optional_name(what == Open::loop ? "'loop'" : "'feature'");
        in_.expect_line_end(what == Open::loop ? "'loop name'" : "'feature name'");
        open_ = what;
        open_where_ = t.where;
        auto* m = d_.loops.get_allocator().resource();
        if (what == Open::loop) {
            d_.loops.emplace_back(m);
            d_.loops.back().start = t.where;
            set_name(d_.loops.back(), name);
        } else {
            d_.features.emplace_back(m);
            d_.features.back().start = t.where;
            set_name(d_.features.back(), name);
        }
    }

    void point(const Token& t, bool corner) {
        if (open_ == Open::none)
            in_.fail_at(Status::parse, t.where, "'%s' outside a loop or feature block",
                        corner ? "c" : "p");
        if (corner && open_ == Open::feature)
            in_.fail_at(Status::parse, t.where,
                        "'c' marks a corner of a loop; a feature takes 'p' points only");
        Vec2 v;
        v.x = in_.number("x");
        v.y = in_.number("y");
        in_.expect_line_end(corner ? "'c x y'" : "'p x y'");
        count_vertex(t.where);
        if (open_ == Open::loop) {
            Loop& loop = d_.loops.back();
            loop.points.push_back(v);
            loop.marked_corner.push_back(corner ? 1 : 0);
            loop.where.push_back(t.where);
        } else {
            Feature& f = d_.features.back();
            f.points.push_back(v);
            f.where.push_back(t.where);
        }
    }

    void end(const Token& t) {
        if (open_ == Open::none)
            in_.fail_at(Status::parse, t.where, "'end' without a loop or feature block");
        in_.expect_line_end("'end'");
        open_ = Open::none;
    }

    double positive(const char* what) {
        SourceLocation at = in_.here();
        double v = in_.number(what);
        if (!(v > 0)) in_.fail_at(Status::geometry, at, "%s must be > 0, found %g", what, v);
        return v;
    }

    void circle(const Token& t) {
        PendingCircle c{};
        c.centre.x = in_.number("the centre x");
        c.centre.y = in_.number("the centre y");
        c.radius = positive("the radius");
        // A name never starts like a number, so what follows the radius tells which it is.
        if (!in_.at_line_end() && !starts_like_a_name(in_.peek().text)) {
            // Too few points is a shape error like a loop of 2 vertices; too many is a limit.
            SourceLocation at = in_.here();
            c.points = in_.integer("the number of points", INT64_MIN, kMaxInputVertices);
            if (c.points < 3)
                in_.fail_at(Status::geometry, at, "a circle needs at least 3 points, found %lld",
                            static_cast<long long>(c.points));
        }
        std::string_view name = optional_name("'circle x y r [points]'");
        in_.expect_line_end("'circle x y r [points] [name]'");
        // The ends of the extent must stay finite and apart, or the points coincide.
        double lo = c.centre.x - c.radius, hi = c.centre.x + c.radius;
        double bottom = c.centre.y - c.radius, top = c.centre.y + c.radius;
        if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(bottom) || !std::isfinite(top))
            in_.fail_at(Status::geometry, t.where, "circle extends beyond the range of a double");
        d_.loops.emplace_back(d_.loops.get_allocator().resource());
        d_.loops.back().start = t.where;
        set_name(d_.loops.back(), name);
        c.loop = d_.loops.size() - 1;
        circles_.push_back(c);
    }

    void rect(const Token& t) {
        double x0 = in_.number("x0"), y0 = in_.number("y0");
        double x1 = in_.number("x1"), y1 = in_.number("y1");
        std::string_view name = optional_name("'rect x0 y0 x1 y1'");
        in_.expect_line_end("'rect x0 y0 x1 y1 [name]'");
        if (x0 == x1 || y0 == y1)
            in_.fail_at(Status::geometry, t.where, "rectangle has zero %s",
                        x0 == x1 ? "width" : "height");
        if (x0 > x1) std::swap(x0, x1);
        if (y0 > y1) std::swap(y0, y1);
        d_.loops.emplace_back(d_.loops.get_allocator().resource());
        Loop& loop = d_.loops.back();
        loop.start = t.where;
        set_name(loop, name);
        const Vec2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        for (Vec2 v : corners) {
            count_vertex(t.where);
            loop.points.push_back(v);
            loop.marked_corner.push_back(0);
            loop.where.push_back(t.where);
        }
    }

    void size(const Token& t) {
        if (d_.size_where.line > 0)
            in_.fail_at(Status::parse, t.where, "size given twice (first at line %d)",
                        int(d_.size_where.line));
        d_.size = positive("the size");
        d_.size_where = t.where;
        in_.expect_line_end("'size h'");
    }

    void weights(const Token& t) {
        if (weights_where_.line > 0)
            in_.fail_at(Status::parse, t.where, "weights given twice (first at line %d)",
                        int(weights_where_.line));
        weights_where_ = t.where;
        SourceLocation at = in_.here();
        d_.w1 = in_.number("w1");
        if (d_.w1 < 0) in_.fail_at(Status::geometry, at, "w1 must be >= 0, found %g", d_.w1);
        at = in_.here();
        d_.w2 = in_.number("w2");
        if (d_.w2 < 0) in_.fail_at(Status::geometry, at, "w2 must be >= 0, found %g", d_.w2);
        in_.expect_line_end("'weights w1 w2'");
    }

    void metric(const Token& t) {
        if (int64_t(d_.metric.size()) >= kMaxMetricSamples)
            in_.fail_at(Status::limit, t.where, "more than %lld metric samples",
                        static_cast<long long>(kMaxMetricSamples));
        MetricSample s;
        s.where = t.where;
        s.at.x = in_.number("x");
        s.at.y = in_.number("y");
        s.h1 = positive("h1");
        s.h2 = positive("h2");
        s.angle_deg = in_.number("the angle");
        in_.expect_line_end("'metric x y h1 h2 angle'");
        d_.metric.push_back(s);
    }

    // The NAME a size rule starts with: any token that starts like a name (a default name such
    // as loop_1 too, and one given later in the file), so validation looks it up.
    Token rule_name(const char* keyword, const char* parts) {
        if (in_.at_line_end())
            in_.fail_at(Status::parse, in_.here(), "expected the name of a %s after '%s'", parts, keyword);
        Token name = in_.next();
        if (!starts_like_a_name(name.text)) {
            char quoted[256];
            in_.fail_at(Status::parse, name.where, "expected the name of a %s, found '%s'", parts,
                        quote_token(name.text.data(), name.text.size(), quoted, sizeof quoted));
        }
        return name;
    }

    // A size rule's growth rate: a number >= 1 (each cell about that many times its neighbour).
    double growth_rate(const char* what) {
        const SourceLocation at = in_.here();
        const double rate = in_.number(what);
        if (!(rate >= 1)) in_.fail_at(Status::geometry, at, "%s must be >= 1, found %g", what, rate);
        return rate;
    }

    // `grade NAME H G` (issue 16). The name may be given later in the file, or be a default
    // name (loop_<i>), so validation looks it up; its token's place is kept for that message.
    void grade() {
        Grade g(d_.loops.get_allocator().resource());
        Token name = rule_name("grade", "loop or feature");
        g.name = name.text;
        g.where = name.where;
        g.h = positive("the grade's size h");
        g.rate = growth_rate("the grade's rate g");
        in_.expect_line_end("'grade name h g'");
        d_.grades.push_back(std::move(g));
    }

    // `layer NAME H1 G T` (issue 16): a boundary layer on a loop, looked up at validation as a grade's.
    void layer() {
        Layer l(d_.loops.get_allocator().resource());
        Token name = rule_name("layer", "loop");
        l.name = name.text;
        l.where = name.where;
        l.h1 = positive("the layer's first height h1");
        l.rate = growth_rate("the layer's rate g");
        l.thickness = positive("the layer's thickness t");
        in_.expect_line_end("'layer name h1 g t'");
        d_.layers.push_back(std::move(l));
    }

    void place_circles() {
        if (circles_.empty()) return;
        double h = d_.size > 0 ? d_.size : circle_aware_default_size();
        for (const PendingCircle& c : circles_) {
            int64_t n = c.points;
            if (n == 0) {
                // NaN where the default size overflowed (a circle's box past the range of a
                // double): the fewest points, and validation names the coordinates.
                double wanted = std::ceil(2 * kPi * c.radius / h);
                n = !(wanted >= double(kMinCirclePoints)) ? kMinCirclePoints
                    : wanted > double(kMaxInputVertices) ? kMaxInputVertices + 1
                    : int64_t(wanted);
            }
            Loop& loop = d_.loops[c.loop];
            if (vertices_ + n > kMaxInputVertices)
                in_.fail_at(Status::limit, loop.start,
                            "circle needs %lld points, over the limit of %lld vertices in the input",
                            static_cast<long long>(n), static_cast<long long>(kMaxInputVertices));
            vertices_ += n;
            loop.points.reserve(std::size_t(n));
            for (int64_t i = 0; i < n; ++i) {
                double a = 2 * kPi * double(i) / double(n);
                loop.points.push_back({c.centre.x + c.radius * std::cos(a),
                                       c.centre.y + c.radius * std::sin(a)});
                loop.marked_corner.push_back(0);
                loop.where.push_back(loop.start);
            }
        }
    }

    // default_size() with the circles' extents, which have no points yet.
    double circle_aware_default_size() {
        for (const PendingCircle& c : circles_) {
            Loop& loop = d_.loops[c.loop];
            loop.points.push_back({c.centre.x - c.radius, c.centre.y - c.radius});
            loop.points.push_back({c.centre.x + c.radius, c.centre.y + c.radius});
        }
        double h = default_size(d_);
        for (const PendingCircle& c : circles_) d_.loops[c.loop].points.clear();
        return h;
    }

    Domain& d_;
    LineReader in_;
    Vector<PendingCircle> circles_;
    NameTable names_;
    Open open_ = Open::none;
    SourceLocation open_where_;
    SourceLocation weights_where_;
    int64_t vertices_ = 0;
};

}  // namespace

void parse_cbg(Domain& domain, const char* text, std::size_t length) {
    domain.from_text = true;
    CbgReader(domain, text, length).read();
}

}  // namespace crossblock
