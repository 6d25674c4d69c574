// libFuzzer target for the surface readers (design §9: OBJ, OFF, PLY, STL, MSH), called directly, not through the C API.
//
// The first byte picks the reader (its value mod 5: obj, off, ply, stl, msh); the rest is the
// file. Each input is read
//   (a) in an arena capped at kMemoryLimit, for the outcome with ample memory;
//   (b) in a fixed buffer of 1 KiB to 64 KiB chosen from the input, where many reads run out of
//       memory: the outcome must then be (a)'s, unless it is std::bad_alloc;
//   (c) for the pure text formats (OBJ, OFF, MSH) and an input without '\r', once more with
//       CRLF line endings: the same outcome at the same lines and columns.
// A soup read is then cleaned (geometry/surface.hpp), with the same memory: the cleaning either
// refuses it (status geometry or limit, a one-line message naming the file, a place in the
// input where it gives one) or makes a surface whose faces' indices are in range, whose loops
// and features use its vertices and whose angle defects keep Gauss-Bonnet.
// Checked every time: nothing but a Failure of status parse, geometry or limit (or bad_alloc)
// leaves a reader; its message is one line of printable ASCII, "t.obj:LINE:COL: error: ..." or
// "t.stl: byte N: error: ...", and agrees with its location, which lies in the input (line =
// newlines before the offset + 1, column = bytes from that line's start + 1); a soup read keeps
// the promises of triangle_soup.hpp (indices in range, finite points within 1e150, a location in
// the input for each point and triangle, lines of 2 points or more, at least one triangle).
// A broken invariant prints what broke and aborts, so the fuzzer records the input. Builds with
// g++ too: fuzz/replay.cpp runs the corpus through it in `make test`.
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "core/arena.hpp"
#include "core/failure.hpp"
#include "geometry/limits.hpp"
#include "geometry/surface.hpp"
#include "geometry/triangle_soup.hpp"

namespace {

using crossblock::Failure;
using crossblock::SourceLocation;
using crossblock::Status;
using crossblock::SurfaceFormat;
using crossblock::TriangleSoup;

constexpr std::size_t kMemoryLimit = std::size_t(64) << 20;
constexpr std::size_t kFixedUnit = 1024;
constexpr std::size_t kFixedSteps = 64;  // buffer sizes 1 KiB, 2 KiB, ... 64 KiB
alignas(64) unsigned char g_fixed[kFixedUnit * kFixedSteps];

[[noreturn]] void broken(const char* format, ...) {
    std::fprintf(stderr, "fuzz_surface: ");
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
    std::fprintf(stderr, "\n");
    std::abort();
}

#define CHECK(cond) \
    do {            \
        if (!(cond)) broken("%s:%d: %s", __FILE__, __LINE__, #cond); \
    } while (0)

const char* const kNames[5] = {"t.obj", "t.off", "t.ply", "t.stl", "t.msh"};
const SurfaceFormat kFormats[5] = {SurfaceFormat::obj, SurfaceFormat::off, SurfaceFormat::ply, SurfaceFormat::stl,
                                   SurfaceFormat::msh};

// What one read gave, copied out of its arena.
struct Outcome {
    enum Kind { ok, failure, nomem } kind = ok;
    Status status = Status::ok;
    SourceLocation where;
    std::string message;
    std::vector<double> points;            // x y z each
    std::vector<int32_t> triangles;        // 3 each
    std::vector<SourceLocation> places;    // of the points, then of the triangles
    std::vector<std::vector<int32_t>> lines;
    std::vector<std::string> line_names;
    int32_t input_faces = 0;
    bool binary = false;
    // The cleaning of a soup read: refused (its status and message) or the surface's counts.
    Status cleaning = Status::ok;
    std::string cleaning_message;
    int32_t vertices = 0, faces = 0, loops = 0, features = 0, corners = 0, chi = 0;
};

// The location agrees with the input: a line and column of its text, or a byte in it.
void check_place(const SourceLocation& w, const char* text, std::size_t size, bool binary_allowed) {
    CHECK(w.offset >= 0 && std::size_t(w.offset) <= size);
    if (w.line == 0) {
        CHECK(binary_allowed);
        CHECK(w.column == 0);
        return;
    }
    int32_t line = 1;
    std::size_t start = 0;
    for (std::size_t i = 0; i < std::size_t(w.offset); ++i)
        if (text[i] == '\n') ++line, start = i + 1;
    CHECK(w.line == line);
    CHECK(w.column == int32_t(std::size_t(w.offset) - start + 1));
}

void check_message(const Outcome& o, const char* name) {
    CHECK(o.status == Status::parse || o.status == Status::geometry || o.status == Status::limit);
    CHECK(!o.message.empty() && o.message.size() < Failure::kMessageCapacity);
    for (char ch : o.message) CHECK(static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7f);
    char prefix[128];
    if (o.where.line > 0)
        std::snprintf(prefix, sizeof prefix, "%s:%d:%d: error: ", name, int(o.where.line), int(o.where.column));
    else
        std::snprintf(prefix, sizeof prefix, "%s: byte %lld: error: ", name, static_cast<long long>(o.where.offset));
    if (o.message.compare(0, std::strlen(prefix), prefix) != 0)
        broken("message '%s' does not start with '%s'", o.message.c_str(), prefix);
    CHECK(o.message.size() > std::strlen(prefix));
}

void check_soup(const TriangleSoup& s, const char* text, std::size_t size) {
    CHECK(s.point_where.size() == s.points.size());
    CHECK(s.triangle_where.size() == s.triangles.size());
    CHECK(!s.triangles.empty());
    CHECK(s.input_faces > 0 && std::size_t(s.input_faces) <= s.triangles.size());
    CHECK(int64_t(s.points.size()) <= crossblock::kMaxInputVertices);
    CHECK(int64_t(s.triangles.size()) <= crossblock::kMaxInputTriangles);
    for (const auto& p : s.points)
        for (double c : {p.x, p.y, p.z}) CHECK(std::isfinite(c) && std::fabs(c) <= crossblock::kMaxInputCoordinate);
    for (const auto& t : s.triangles)
        for (int32_t v : t) CHECK(v >= 0 && std::size_t(v) < s.points.size());
    for (const auto& w : s.point_where) check_place(w, text, size, s.binary);
    for (const auto& w : s.triangle_where) check_place(w, text, size, s.binary);
    for (const auto& l : s.lines) {
        CHECK(l.points.size() >= 2);
        for (int32_t v : l.points) CHECK(v >= 0 && std::size_t(v) < s.points.size());
        check_place(l.where, text, size, false);
    }
}

void check_surface(const crossblock::Surface& f) {
    const int32_t nv = f.vertex_count();
    CHECK(nv > 0 && f.triangle_count() > 0 && f.triangles.size() == 3 * std::size_t(f.triangle_count()));
    for (int32_t v : f.triangles) CHECK(v >= 0 && v < nv);
    for (const auto& l : f.loops) {
        CHECK(l.vertices.size() >= 3);
        for (int32_t v : l.vertices) CHECK(v >= 0 && v < nv);
    }
    for (const auto& l : f.features) {
        CHECK(l.vertices.size() >= 2);
        for (int32_t v : l.vertices) CHECK(v >= 0 && v < nv);
    }
    for (const auto& c : f.corners) CHECK(c.vertex >= 0 && c.vertex < nv && c.n >= 1);
    CHECK(f.components == 1);
    CHECK(f.gauss_bonnet_holds());
}

// The cleaning's refusal: its status, one printable line naming the file, a place in the input.
void check_cleaning_failure(const Failure& e, const char* name, const char* text, std::size_t size) {
    CHECK(e.status() == Status::geometry || e.status() == Status::limit);
    const std::string m = e.message();
    CHECK(!m.empty() && m.compare(0, std::strlen(name), name) == 0);
    for (char ch : m) CHECK(static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7f);
    if (e.where().line > 0 || e.where().offset >= 0) check_place(e.where(), text, size, true);
}

Outcome read(int format, const char* text, std::size_t size, std::pmr::memory_resource* memory) {
    Outcome o;
    try {
        TriangleSoup soup(memory);
        soup.name = kNames[format];
        crossblock::read_surface(soup, kFormats[format], text, size);
        check_soup(soup, text, size);
        for (const auto& p : soup.points) o.points.insert(o.points.end(), {p.x, p.y, p.z});
        for (const auto& t : soup.triangles) o.triangles.insert(o.triangles.end(), t.begin(), t.end());
        o.places.assign(soup.point_where.begin(), soup.point_where.end());
        o.places.insert(o.places.end(), soup.triangle_where.begin(), soup.triangle_where.end());
        for (const auto& l : soup.lines) {
            o.lines.emplace_back(l.points.begin(), l.points.end());
            o.line_names.emplace_back(l.name.data(), l.name.size());
        }
        o.input_faces = soup.input_faces;
        o.binary = soup.binary;
        try {
            crossblock::Surface surface(memory);
            crossblock::build_surface(surface, soup, crossblock::SurfaceOptions{}, memory);
            check_surface(surface);
            o.vertices = surface.vertex_count(), o.faces = surface.triangle_count();
            o.loops = int32_t(surface.loops.size()), o.features = int32_t(surface.features.size());
            o.corners = int32_t(surface.corners.size()), o.chi = surface.euler_characteristic;
        } catch (const Failure& f) {
            check_cleaning_failure(f, kNames[format], text, size);
            o.cleaning = f.status();
            o.cleaning_message = f.message();
        }
    } catch (const Failure& f) {
        o.kind = Outcome::failure;
        o.status = f.status();
        o.where = f.where();
        o.message = f.message();
        check_message(o, kNames[format]);
        check_place(o.where, text, size, true);
    } catch (const std::bad_alloc&) {
        o.kind = Outcome::nomem;
    }
    return o;
}

bool same_place(const SourceLocation& a, const SourceLocation& b, bool offsets) {
    return a.line == b.line && a.column == b.column && (!offsets || a.offset == b.offset);
}

// Two outcomes agree; the offsets of text places are left out when the line endings differ.
void check_same(const Outcome& a, const Outcome& b, bool offsets, const char* what) {
    if (a.kind != b.kind || a.status != b.status || a.message != b.message || !same_place(a.where, b.where, offsets))
        broken("%s: '%s' (status %d) against '%s' (status %d)", what, a.message.c_str(), int(a.status),
               b.message.c_str(), int(b.status));
    CHECK(a.points.size() == b.points.size());
    CHECK(a.points.empty() || std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(double)) == 0);
    CHECK(a.triangles == b.triangles);
    CHECK(a.places.size() == b.places.size());
    for (std::size_t i = 0; i < a.places.size(); ++i) CHECK(same_place(a.places[i], b.places[i], offsets || a.binary));
    CHECK(a.lines == b.lines && a.line_names == b.line_names);
    CHECK(a.input_faces == b.input_faces && a.binary == b.binary);
    if (a.cleaning != b.cleaning || a.cleaning_message != b.cleaning_message)
        broken("%s: cleaning '%s' against '%s'", what, a.cleaning_message.c_str(), b.cleaning_message.c_str());
    CHECK(a.vertices == b.vertices && a.faces == b.faces && a.loops == b.loops && a.features == b.features &&
          a.corners == b.corners && a.chi == b.chi);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    int format = data[0] % 5;
    const char* text = reinterpret_cast<const char*>(data + 1);
    std::size_t length = size - 1;

    crossblock::Arena ample(nullptr, nullptr, nullptr, kMemoryLimit);
    Outcome first = read(format, text, length, &ample);

    std::size_t steps = (std::size_t(data[0]) + data[size - 1] + size) % kFixedSteps + 1;
    crossblock::Arena fixed(g_fixed, steps * kFixedUnit);
    Outcome small = read(format, text, length, &fixed);
    if (small.kind != Outcome::nomem && first.kind != Outcome::nomem) check_same(first, small, true, "fixed buffer");

    bool text_format = format == 0 || format == 1 || format == 4;
    if (text_format && std::memchr(text, '\r', length) == nullptr) {
        std::string with_crlf;
        for (std::size_t i = 0; i < length; ++i) {
            if (text[i] == '\n') with_crlf += '\r';
            with_crlf += text[i];
        }
        crossblock::Arena again(nullptr, nullptr, nullptr, kMemoryLimit);
        Outcome crlf = read(format, with_crlf.data(), with_crlf.size(), &again);
        if (crlf.kind != Outcome::nomem && first.kind != Outcome::nomem) check_same(first, crlf, false, "CRLF");
    }
    return 0;
}
