// Proves design §4: parsing, decomposing (to the quad mesh), reporting and writing touch no global heap at all.
//
// The global operator new/delete (every variant) and malloc/calloc/realloc/free/aligned_alloc/
// posix_memalign/memalign/valloc/pvalloc are replaced here and count the calls made while a
// counted region is open. glibc lets a program define these: its own code calls them through
// the PLT, and the real allocator stays reachable as __libc_malloc and friends. Under
// AddressSanitizer, which owns malloc, the counting is done by the sanitizer's allocation
// hooks instead, which see both malloc and operator new.
//
// Run: zero_alloc examples/geometries
#include "crossblock.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define CB_ZERO_ALLOC_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CB_ZERO_ALLOC_HOOKS 1
#endif
#endif

namespace {

// Relaxed atomics: nothing here is ordered, but the library may be built with threads.
std::atomic<bool> g_counting{false};
std::atomic<long> g_counted{0};  // allocations inside the counted region
std::atomic<long> g_new{0}, g_malloc{0};  // by kind, inside the region

void note(std::atomic<long>& kind) {
    if (g_counting.load(std::memory_order_relaxed)) {
        g_counted.fetch_add(1, std::memory_order_relaxed);
        kind.fetch_add(1, std::memory_order_relaxed);
    }
}

}  // namespace

#if defined(CB_ZERO_ALLOC_HOOKS)

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {

// The hook cannot tell new from malloc; it counts both as malloc.
void malloc_hook(const volatile void*, size_t) { note(g_malloc); }
void free_hook(const volatile void*) {}

bool install_counting() { return __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook) != 0; }

}  // namespace

#else  // replace the allocator

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t align, size_t size);
void* __libc_valloc(size_t size);
void* __libc_pvalloc(size_t size);
void __libc_free(void* p);

void* malloc(size_t size) noexcept {
    note(g_malloc);
    return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) noexcept {
    note(g_malloc);
    return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) noexcept {
    note(g_malloc);
    return __libc_realloc(p, size);
}
void* reallocarray(void* p, size_t n, size_t size) noexcept {
    note(g_malloc);
    if (size != 0 && n > SIZE_MAX / size) {
        errno = ENOMEM;
        return nullptr;
    }
    return __libc_realloc(p, n * size);
}
void* aligned_alloc(size_t align, size_t size) noexcept {
    note(g_malloc);
    return __libc_memalign(align, size);
}
void* memalign(size_t align, size_t size) noexcept {
    note(g_malloc);
    return __libc_memalign(align, size);
}
int posix_memalign(void** out, size_t align, size_t size) noexcept {
    note(g_malloc);
    if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
    void* p = __libc_memalign(align, size);
    if (!p && size != 0) return ENOMEM;
    *out = p;
    return 0;
}
void* valloc(size_t size) noexcept {
    note(g_malloc);
    return __libc_valloc(size);
}
void* pvalloc(size_t size) noexcept {
    note(g_malloc);
    return __libc_pvalloc(size);
}
void free(void* p) noexcept { __libc_free(p); }
}  // extern "C"

namespace {

void* new_block(std::size_t size, std::size_t align, bool nothrow) {
    note(g_new);
    if (size == 0) size = 1;
    void* p = align > alignof(std::max_align_t) ? __libc_memalign(align, size) : __libc_malloc(size);
    if (!p && !nothrow) throw std::bad_alloc();
    return p;
}

bool install_counting() { return true; }

}  // namespace

void* operator new(std::size_t n) { return new_block(n, 0, false); }
void* operator new[](std::size_t n) { return new_block(n, 0, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return new_block(n, 0, true); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return new_block(n, 0, true); }
void* operator new(std::size_t n, std::align_val_t a) { return new_block(n, std::size_t(a), false); }
void* operator new[](std::size_t n, std::align_val_t a) { return new_block(n, std::size_t(a), false); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    return new_block(n, std::size_t(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    return new_block(n, std::size_t(a), true);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }

#endif

namespace {

int passed = 0, failed = 0;

void check(bool ok, const char* what, const std::string& detail = "") {
    if (ok) {
        ++passed;
        return;
    }
    ++failed;
    std::fprintf(stderr, "zero_alloc: FAILED: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
}

// Opens and closes the counted region; reports how many allocations happened inside.
struct Region {
    long before_new = 0, before_malloc = 0;
    Region() {
        g_counted.store(0, std::memory_order_relaxed);
        before_new = g_new.load();
        before_malloc = g_malloc.load();
        g_counting.store(true, std::memory_order_seq_cst);
    }
    long close() {
        g_counting.store(false, std::memory_order_seq_cst);
        return g_counted.load();
    }
    std::string detail() const {
        return std::to_string(g_new.load() - before_new) + " operator new, " +
               std::to_string(g_malloc.load() - before_malloc) + " malloc family";
    }
};

// Stores pointers where the optimiser must assume they are read, so the deliberate
// allocations of the self-test cannot be elided (new/delete and malloc/free pairs can be).
void* volatile g_sink = nullptr;

// The counter must see each allocation entry point, or a zero below would prove nothing.
void self_test() {
    struct Probe {
        const char* name;
        void (*run)();
    };
    const Probe probes[] = {
        {"std::vector growth", [] {
             std::vector<int> v;
             for (int i = 0; i < 100; ++i) v.push_back(i);
             g_sink = v.data();
         }},
        {"std::string", [] {
             std::string s(200, 'x');
             g_sink = &s[0];
         }},
        {"operator new", [] {
             int* p = new int(3);
             g_sink = p;
             delete p;
         }},
        {"operator new[]", [] {
             char* p = new char[77];
             g_sink = p;
             delete[] p;
         }},
        {"nothrow new", [] {
             int* p = new (std::nothrow) int(4);
             g_sink = p;
             delete p;
         }},
        {"aligned new", [] {
             struct alignas(128) Wide {
                 char c[128];
             };
             Wide* p = new Wide;
             g_sink = p;
             delete p;
         }},
        {"malloc", [] {
             void* p = std::malloc(33);
             g_sink = p;
             std::free(p);
         }},
        {"calloc", [] {
             void* p = std::calloc(3, 11);
             g_sink = p;
             std::free(p);
         }},
        {"realloc", [] {
             void* p = std::realloc(nullptr, 40);
             g_sink = p;
             std::free(p);
         }},
        {"aligned_alloc", [] {
             void* p = std::aligned_alloc(64, 128);
             g_sink = p;
             std::free(p);
         }},
        {"posix_memalign", [] {
             void* p = nullptr;
             if (posix_memalign(&p, 64, 100) == 0) g_sink = p;
             std::free(p);
         }},
    };
    for (const Probe& probe : probes) {
        Region region;
        probe.run();
        long n = region.close();
        check(n > 0, "the counter sees an allocation", std::string(probe.name) + " was not counted");
    }
    // And nothing is counted when nothing allocates.
    Region region;
    int local = 0;
    g_sink = &local;
    long n = region.close();
    check(n == 0, "the counter stays at zero without allocations", region.detail());
}

struct Input {
    std::string name;
    std::string text;
};

bool read_file(const std::string& path, std::string* text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream s;
    s << in.rdbuf();
    *text = s.str();
    return true;
}

// Triangle's .poly: a square with a square hole, the hole marked by a point inside it.
const char kPoly[] =
    "# a 4 x 4 square with a 2 x 2 hole\n"
    "8 2 0 1\n"
    "1 0 0 1\n2 4 0 1\n3 4 4 1\n4 0 4 1\n"
    "5 1 1 2\n6 3 1 2\n7 3 3 2\n8 1 3 2\n"
    "8 1\n"
    "1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n"
    "5 5 6 2\n6 6 7 2\n7 7 8 2\n8 8 5 2\n"
    "1\n"
    "1 2 2\n";

// The result's text writers: the report aside, every file a caller may ask for.
struct Writer {
    const char* name;
    cb_status (*write)(cb_result*, const char**, size_t*);
    bool landed;  // false: a stub (CB_ERR_NOT_IMPLEMENTED), skipped; see find_stubs
};
Writer g_writers[] = {{"svg", cb_result_svg, true},       {"msh", cb_result_msh, true},
                      {"vtk", cb_result_vtk, true},       {"plot3d", cb_result_plot3d, true},
                      {"connectivity", cb_result_connectivity, true}, {"su2", cb_result_su2, true}};

// Everything a caller does with one input after it is in memory; statuses in *ok.
void run_pipeline(cb_context* ctx, const Input& in, bool* ok, std::string* why) {
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    cb_options options;
    const char* text = nullptr;
    size_t length = 0;
    int32_t loops = 0, stage = -1, singularities = -1;
    const double* theta = nullptr;
    *ok = false;
    if (cb_geometry_parse(ctx, in.text.data(), in.text.size(), in.name.c_str(), CB_FORMAT_AUTO, &g) != CB_OK) {
        *why = cb_context_errmsg(ctx);
        return;
    }
    // A name longer than a short string holds, so that it takes memory: the arena's.
    const char* name = nullptr;
    if (cb_geometry_set_loop_name(g, 0, "the_outer_loop_by_a_name_of_some_length") != CB_OK ||
        cb_geometry_loop_name(g, 0, &name) != CB_OK || std::strcmp(name, "the_outer_loop_by_a_name_of_some_length") != 0) {
        *why = "names";
        return;
    }
    if (cb_options_init(&options, sizeof options) != CB_OK) return;
    options.until = CB_STAGE_MESH;  // every stage
    if (cb_decompose(ctx, g, &options, &r) != CB_OK || cb_result_stage(r, &stage) != CB_OK ||
        stage != CB_STAGE_MESH) {
        *why = cb_context_errmsg(ctx);
        return;
    }
    if (cb_result_report(r, &text, &length) != CB_OK || length == 0 ||
        std::strstr(text, "\"status\": \"ok\"") == nullptr || std::strstr(text, "\"layout\": {") == nullptr ||
        std::strstr(text, "\"divisions\": {") == nullptr || std::strstr(text, "\"mesh\": {") == nullptr) {
        *why = "report";
        return;
    }
    if (cb_geometry_write(g, &text, &length) != CB_OK || length == 0) {
        *why = "write";
        return;
    }
    // What was written parses back, still without the heap.
    cb_geometry* back = nullptr;
    if (cb_geometry_parse(ctx, text, length, "copy.cbg", CB_FORMAT_CBG, &back) != CB_OK ||
        cb_geometry_counts(back, &loops, nullptr, nullptr, nullptr) != CB_OK || loops < 1) {
        *why = std::string("reparse: ") + cb_context_errmsg(ctx);
        return;
    }
    for (const Writer& w : g_writers) {
        if (!w.landed) continue;
        if (w.write(r, &text, &length) != CB_OK || length == 0) {
            *why = w.name;
            return;
        }
    }
    if (cb_result_field_counts(r, &singularities, nullptr, nullptr) != CB_OK || singularities < 0 ||
        (singularities > 0 &&
         cb_result_singularity(r, singularities - 1, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_OK) ||
        cb_result_crosses(r, &theta, nullptr, nullptr) != CB_OK || theta == nullptr) {
        *why = "field views";
        return;
    }
    // A failing view (index out of range) sets a message, still without the heap.
    if (cb_result_singularity(r, singularities, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_ERR_USAGE) {
        *why = "field view out of range";
        return;
    }
    // Every layout view, the last node, arc and block, each side of it.
    int32_t nodes = 0, arcs = 0, blocks = 0, corners[4] = {-1, -1, -1, -1}, n = 0;
    const double* xy = nullptr;
    const int32_t* side = nullptr;
    if (cb_result_layout_counts(r, &nodes, &arcs, &blocks, nullptr, nullptr) != CB_OK || nodes < 1 || arcs < 1 ||
        blocks < 1 || cb_result_layout_node(r, nodes - 1, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_OK ||
        cb_result_layout_arc(r, arcs - 1, nullptr, nullptr, nullptr, nullptr, &xy, &n) != CB_OK || xy == nullptr ||
        cb_result_block(r, blocks - 1, corners, nullptr) != CB_OK || corners[3] < 0) {
        *why = "layout views";
        return;
    }
    for (int32_t s = 0; s < 4; ++s)
        if (cb_result_block_side(r, blocks - 1, s, &side, &n) != CB_OK || side == nullptr || n < 1) {
            *why = "block side";
            return;
        }
    if (cb_result_layout_node(r, nodes, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_ERR_USAGE ||
        cb_result_block_side(r, 0, 4, &side, &n) != CB_ERR_USAGE) {
        *why = "layout view out of range";
        return;
    }
    // Every divisions view, the last arc and block; then one out of range.
    int32_t status = -1, sides[4] = {-1, -1, -1, -1}, transition = -1;
    double objective = -1;
    if (cb_result_divisions_summary(r, &status, &objective, nullptr, nullptr, nullptr, nullptr) != CB_OK ||
        objective < 0 || cb_result_segment_divisions(r, arcs - 1, nullptr, nullptr, &n) != CB_OK || n < 0 ||
        cb_result_block_divisions(r, blocks - 1, sides, &transition) != CB_OK || sides[3] < 0 || transition < 0) {
        *why = "divisions views";
        return;
    }
    if (cb_result_segment_divisions(r, arcs, nullptr, nullptr, &n) != CB_ERR_USAGE) {
        *why = "divisions view out of range";
        return;
    }
    // Every mesh view, the last grid; then one out of range.
    int32_t vertices = 0, quads = 0, grids = 0, ni = 0, nj = 0;
    const int32_t* quad_vertices = nullptr;
    const int32_t* points = nullptr;
    if (cb_result_mesh_summary(r, &vertices, &quads, &grids, nullptr, nullptr, nullptr) != CB_OK || vertices < 4 ||
        quads < 1 || grids < 1 || cb_result_quad_mesh(r, &xy, nullptr, &quad_vertices, nullptr, nullptr) != CB_OK ||
        xy == nullptr || quad_vertices == nullptr ||
        cb_result_grid(r, grids - 1, nullptr, nullptr, &ni, &nj, &points, &xy) != CB_OK || points == nullptr ||
        ni < 1 || nj < 1) {
        *why = "mesh views";
        return;
    }
    if (cb_result_grid(r, grids, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_ERR_USAGE) {
        *why = "mesh view out of range";
        return;
    }
    *ok = true;
}

// A triangulated surface (issue 17): read and cleaned by cb_geometry_parse (or given by
// cb_geometry_from_triangles when in.text is empty: a square of two triangles), run to the
// divisions stage (the last a surface has, issue 19: its field, separatrices and blocks on
// it), reported, and every surface view read.
void run_surface(cb_context* ctx, const Input& in, bool* ok, std::string* why) {
    static const double xyz[] = {0, 0, 0, 1, 0, 0, 1, 1, 0.5, 0, 1, 0};
    static const int32_t square[] = {0, 1, 2, 0, 2, 3};
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    cb_options options;
    const char* text = nullptr;
    size_t length = 0;
    *ok = false;
    cb_status s = cb_context_set_surface_options(ctx, 1e-12, 45);
    if (s == CB_OK)
        s = in.text.empty() ? cb_geometry_from_triangles(ctx, xyz, 4, square, 2, &g)
                            : cb_geometry_parse(ctx, in.text.data(), in.text.size(), in.name.c_str(), CB_FORMAT_AUTO, &g);
    if (s != CB_OK) {
        *why = cb_context_errmsg(ctx);
        return;
    }
    if (cb_options_init(&options, sizeof options) != CB_OK) return;
    options.until = CB_STAGE_DIVISIONS;
    if (cb_decompose(ctx, g, &options, &r) != CB_OK) {
        *why = cb_context_errmsg(ctx);
        return;
    }
    if (cb_result_report(r, &text, &length) != CB_OK || std::strstr(text, "\"surface\": {") == nullptr ||
        std::strstr(text, "\"gauss_bonnet_ok\": true") == nullptr ||
        std::strstr(text, "\"blocks_valid\": true") == nullptr) {
        *why = "report";
        return;
    }
    int32_t nv = 0, nt = 0, loops = 0, corners = 0, vertex = -1, n = 0, is_surface = 0;
    const double *points = nullptr, *defects = nullptr;
    const int32_t *triangles = nullptr, *loop = nullptr, *origin = nullptr;
    if (cb_geometry_is_surface(g, &is_surface) != CB_OK || !is_surface ||
        cb_geometry_surface_summary(g, &nv, &nt, nullptr, nullptr, nullptr, nullptr, nullptr) != CB_OK || nv < 3 ||
        cb_geometry_surface_mesh(g, &points, &triangles, nullptr, nullptr) != CB_OK || points == nullptr ||
        cb_geometry_counts(g, &loops, nullptr, &corners, nullptr) != CB_OK ||
        (loops > 0 && (cb_geometry_surface_loop(g, loops - 1, &loop, &n) != CB_OK || n < 3)) ||
        (corners > 0 && cb_geometry_surface_corner(g, corners - 1, &vertex, nullptr, nullptr, nullptr, nullptr) != CB_OK) ||
        cb_geometry_surface_curvature(g, &defects) != CB_OK || defects == nullptr ||
        cb_geometry_surface_origin(g, &origin, nullptr) != CB_OK || origin == nullptr) {
        *why = std::string("surface views: ") + cb_context_errmsg(ctx);
        return;
    }
    // A view out of range, and a planar view of a surface, set a message without the heap.
    if (cb_geometry_surface_loop(g, loops, &loop, &n) != CB_ERR_USAGE ||
        cb_geometry_loop(g, 0, nullptr, nullptr) != CB_ERR_USAGE) {
        *why = "surface view out of range";
        return;
    }
    *ok = true;
}

// The text writers being written now are stubs that return CB_ERR_NOT_IMPLEMENTED, through an
// exception whose object the C++ runtime may take from the heap. Until they land they are
// left out of the counted runs (and named), so that the rest stays checked; a writer that
// has landed is checked like any other call.
void find_stubs(const std::string& text) {
    cb_context* ctx = nullptr;
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    if (cb_context_create(nullptr, nullptr, nullptr, &ctx) != CB_OK ||
        cb_geometry_parse(ctx, text.data(), text.size(), "probe.cbg", CB_FORMAT_CBG, &g) != CB_OK ||
        cb_decompose(ctx, g, nullptr, &r) != CB_OK) {
        check(false, "the writers' probe runs to the mesh", cb_context_errmsg(ctx));
        cb_context_destroy(ctx);
        return;
    }
    for (Writer& w : g_writers) {
        const char* out = nullptr;
        size_t length = 0;
        w.landed = w.write(r, &out, &length) != CB_ERR_NOT_IMPLEMENTED;
        if (!w.landed) std::printf("zero_alloc: cb_result_%s is not implemented yet: not counted\n", w.name);
    }
    cb_context_destroy(ctx);
}

// Caller callbacks that serve chunks from a private static pool, so that whatever the
// library takes through them is not a global allocation.
struct Pool {
    alignas(64) static unsigned char memory[64 << 20];
    std::size_t top = 0;
    long allocs = 0, frees = 0;
    std::size_t live = 0, bytes = 0;

    static void* alloc(void* user, size_t size, size_t align) {
        auto* p = static_cast<Pool*>(user);
        std::size_t at = (p->top + align - 1) / align * align;
        if (at + size > sizeof memory) return nullptr;
        p->top = at + size;
        ++p->allocs;
        p->live += size;
        p->bytes += size;
        return memory + at;
    }
    static void release(void* user, void*, size_t size) {
        auto* p = static_cast<Pool*>(user);
        ++p->frees;
        p->live -= size;
    }
};
alignas(64) unsigned char Pool::memory[64 << 20];

alignas(64) unsigned char g_fixed[16 << 20];

}  // namespace

int main(int argc, char** argv) {
    const char* folder = argc > 1 ? argv[1] : "examples/geometries";
    if (!install_counting()) {
        std::fprintf(stderr, "zero_alloc: cannot install the allocation hooks\n");
        return 1;
    }
#if defined(CB_ZERO_ALLOC_HOOKS)
    std::printf("zero_alloc: counting through the sanitizer's allocation hooks\n");
#endif
    self_test();

    // Every input is read into memory first: reading files is outside the counted region.
    std::vector<Input> inputs;
    for (const char* name : {"square.cbg", "disk.cbg", "lshape.cbg", "square_hole.cbg", "naca0012.cbg",
                             "feature.cbg"}) {
        Input in;
        in.name = name;
        bool ok = read_file(std::string(folder) + "/" + name, &in.text);
        check(ok, "read the example", std::string(folder) + "/" + name);
        if (ok) inputs.push_back(in);
    }
    inputs.push_back({"hole.poly", kPoly});
    // Triangulated surfaces, the last one built from arrays (an empty text).
    std::vector<Input> surfaces;
    for (const char* name : {"sphere_octant.obj", "hemisphere.off", "cube.obj"}) {
        Input in;
        in.name = name;
        bool ok = read_file(std::string(folder) + "/" + name, &in.text);
        check(ok, "read the example", std::string(folder) + "/" + name);
        if (ok) surfaces.push_back(in);
    }
    surfaces.push_back({"triangles", ""});
    find_stubs("crossblock 1\nrect 0 0 2 1\n");

    // 1. A context over a fixed static buffer, fresh for each input so that its peak is that
    //    input's: creating, running and destroying it never touch the global heap.
    for (const Input& in : inputs) {
        Region region;
        cb_context* ctx = nullptr;
        bool ok = cb_context_create_fixed(g_fixed, sizeof g_fixed, &ctx) == CB_OK;
        std::string why = ok ? "" : "cb_context_create_fixed failed";
        if (ok) run_pipeline(ctx, in, &ok, &why);
        size_t peak = 0;
        cb_context_memory(ctx, nullptr, &peak, nullptr, nullptr);
        cb_context_destroy(ctx);
        long n = region.close();
        check(ok, "pipeline succeeds on a fixed buffer", in.name + ": " + why);
        check(n == 0, "no global allocation with a fixed buffer", in.name + ": " + region.detail());
        std::printf("zero_alloc: fixed buffer  %-16s %ld global allocations, arena peak %6zu bytes\n",
                    in.name.c_str(), n, peak);
    }
    for (const Input& in : surfaces) {
        Region region;
        cb_context* ctx = nullptr;
        bool ok = cb_context_create_fixed(g_fixed, sizeof g_fixed, &ctx) == CB_OK;
        std::string why = ok ? "" : "cb_context_create_fixed failed";
        if (ok) run_surface(ctx, in, &ok, &why);
        size_t peak = 0;
        cb_context_memory(ctx, nullptr, &peak, nullptr, nullptr);
        cb_context_destroy(ctx);
        long n = region.close();
        check(ok, "surface to the divisions stage on a fixed buffer", in.name + ": " + why);
        check(n == 0, "no global allocation for a surface with a fixed buffer", in.name + ": " + region.detail());
        std::printf("zero_alloc: fixed buffer  %-16s %ld global allocations, arena peak %6zu bytes\n",
                    in.name.c_str(), n, peak);
    }

    // 2. A context over the caller's callbacks: every byte comes through them.
    {
        static Pool pool;
        Region region;
        cb_context* ctx = nullptr;
        cb_status s = cb_context_create(&Pool::alloc, &Pool::release, &pool, &ctx);
        bool all_ok = s == CB_OK;
        std::string why;
        if (ctx) {
            for (const Input& in : inputs) {
                bool ok = false;
                run_pipeline(ctx, in, &ok, &why);
                if (!ok) why = in.name + ": " + why;
                all_ok = all_ok && ok;
                cb_context_reset(ctx);
            }
            for (const Input& in : surfaces) {
                bool ok = false;
                run_surface(ctx, in, &ok, &why);
                if (!ok) why = in.name + ": " + why;
                all_ok = all_ok && ok;
                cb_context_reset(ctx);
            }
        }
        long allocs_before_destroy = pool.allocs;
        cb_context_destroy(ctx);
        long n = region.close();
        check(all_ok, "pipeline succeeds over caller callbacks", why);
        check(n == 0, "no global allocation with caller callbacks", region.detail());
        check(allocs_before_destroy >= 2, "the context and its arena came from the callbacks");
        check(pool.allocs == pool.frees && pool.live == 0, "every callback block was given back",
              std::to_string(pool.allocs) + " allocs, " + std::to_string(pool.frees) + " frees");
        std::printf("zero_alloc: callbacks     all inputs       %ld global allocations, %ld callback blocks, %zu bytes\n",
                    n, pool.allocs, pool.bytes);
    }

    // 3. The counter sees the library's own heap use: NULL callbacks mean aligned_alloc.
    {
        Region region;
        cb_context* ctx = nullptr;
        cb_context_create(nullptr, nullptr, nullptr, &ctx);
        bool ok = false;
        std::string why;
        if (ctx) run_pipeline(ctx, inputs.front(), &ok, &why);
        cb_context_destroy(ctx);
        long n = region.close();
        check(ok, "pipeline succeeds with the default allocator", why);
        check(n > 0, "the default allocator is seen by the counter");
    }

    std::printf("zero_alloc: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
