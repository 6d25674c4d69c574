/*
 * crossblock.h - automatic multiblock decomposition of surfaces, the whole public C API.
 *
 * crossblock turns a planar domain with holes, corners and feature lines into a
 * cross-field, its singularities, a decomposition into four-sided blocks, integer
 * division numbers and a block-structured quad mesh (Fogg, Armstrong & Robinson,
 * "Automatic generation of multiblock decompositions of surfaces").
 *
 * This header is the manual. It compiles as C99 (and C++), uses no C++ and passes only
 * int32_t, int64_t, double, size_t, const char* and opaque pointers by value.
 *
 * Conventions
 *   - Every function returns a cb_status; CB_OK is 0. On failure, cb_context_errmsg()
 *     gives the message of the failed call (at most 511 bytes); a function that creates
 *     a handle or a text sets it to NULL, and every other out value is left unchanged.
 *   - Handles: cb_context owns everything. A cb_geometry or cb_result lives in its
 *     context's arena until cb_context_reset() or cb_context_destroy(); there is nothing
 *     to free one by one. Arrays handed back are views into the same arena, valid as
 *     long as the object they came from.
 *   - Indices are 0-based. Coordinates are double; "n x 2 doubles" means row-major
 *     (x0, y0, x1, y1, ...).
 *   - The library never prints, never calls exit() or abort(), and has no global
 *     mutable state: distinct contexts may be used from distinct threads at once; one
 *     context must not be used by two threads at once.
 *   - Memory: during cb_geometry_parse, cb_geometry_from_triangles, cb_geometry_validate
 *     and cb_decompose every byte comes from the context's arena (caller callbacks, or one
 *     fixed buffer); the global heap is not touched. Exceptions: cb_geometry_load opens the file with the C
 *     library's fopen (which may allocate its FILE), and on an error path the C++
 *     runtime may allocate the internal exception object that carries the error to
 *     the API boundary.
 */
#ifndef CROSSBLOCK_H
#define CROSSBLOCK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- version -- */

#define CB_VERSION_MAJOR 0
#define CB_VERSION_MINOR 1
#define CB_VERSION_PATCH 0
/* major * 10000 + minor * 100 + patch */
#define CB_VERSION_NUMBER (CB_VERSION_MAJOR * 10000 + CB_VERSION_MINOR * 100 + CB_VERSION_PATCH)
#define CB_VERSION_STRING "0.1.0"

/* The version of the library linked, which may differ from the header's CB_VERSION_NUMBER. */
int32_t cb_version_number(void);
/* "major.minor.patch" of the library linked; static text. */
const char* cb_version_string(void);

/* ----------------------------------------------------------------- status -- */

/* Status codes. They are appended, never renumbered. */
typedef int32_t cb_status;
#define CB_OK 0
#define CB_ERR_USAGE 1           /* a NULL handle or pointer, an index out of range, a bad option */
#define CB_ERR_PARSE 2           /* input text is not well formed (message: file:line:column) */
#define CB_ERR_GEOMETRY 3        /* well formed, but not a valid domain (crossing loops, ...) */
#define CB_ERR_NOMEM 4           /* the arena could not grow; see cb_context_memory() */
#define CB_ERR_LIMIT 5           /* a documented limit (CB_MAX_*) or a budget was exceeded */
#define CB_ERR_IO 6              /* a file could not be read */
#define CB_ERR_NOT_IMPLEMENTED 7 /* the stage or format asked for does not exist yet */
#define CB_ERR_STAGE 8           /* a pipeline stage failed on valid input */
#define CB_ERR_CANCELLED 9       /* the progress callback asked to stop */
#define CB_ERR_INTERNAL 10       /* a bug in crossblock: please report it with the input */

/* A short static description of a status code, e.g. "out of memory". Never NULL. */
const char* cb_status_string(cb_status code);

/* ----------------------------------------------------------------- limits -- */

/* Input beyond these is refused with CB_ERR_LIMIT, never truncated. */
#define CB_MAX_LINE_LENGTH 4096         /* bytes in one line of text input, newline excluded */
#define CB_MAX_INPUT_VERTICES 4000000   /* loop and feature points together, circles included */
#define CB_MAX_METRIC_SAMPLES 1000000
/* Coordinates and metric sizes must be finite with magnitude at most 1e150, so that the
   exact geometric predicates cannot overflow. */

/* ----------------------------------------------------------------- stages -- */

/* The pipeline, in order; cb_options.until names the last stage to run. */
#define CB_STAGE_GEOMETRY 0    /* parse and validate the domain */
#define CB_STAGE_TRIANGULATE 1 /* constrained Delaunay triangulation, refined to the metric */
#define CB_STAGE_FIELD 2       /* cross-field and its singularities */
#define CB_STAGE_LAYOUT 3      /* separatrices and four-sided blocks */
#define CB_STAGE_DIVISIONS 4   /* integer division numbers */
#define CB_STAGE_MESH 5        /* block-structured quad mesh */

/* ---------------------------------------------------------------- context -- */

typedef struct cb_context cb_context;

/* Caller allocator: return size bytes aligned to align (a power of two), or NULL. */
typedef void* (*cb_alloc_fn)(void* user, size_t size, size_t align);
/* Give back a block from cb_alloc_fn; size is the size it was asked for. */
typedef void (*cb_free_fn)(void* user, void* ptr, size_t size);

/*
 * Creates a context whose arena grows in chunks from alloc/free_fn (both NULL: the C
 * library's aligned_alloc and free). The context itself is allocated there too.
 * *out is the context, or NULL on failure (CB_ERR_USAGE if out is NULL or only one of
 * alloc/free_fn is given, CB_ERR_NOMEM if alloc failed).
 */
cb_status cb_context_create(cb_alloc_fn alloc, cb_free_fn free_fn, void* user, cb_context** out);

/*
 * Creates a context that lives entirely inside buffer[0, size): the caller owns the
 * buffer and keeps it alive and untouched until cb_context_destroy(). No heap is used.
 * The context takes CB_CONTEXT_OVERHEAD bytes or fewer of the buffer; the rest is arena.
 * Errors: CB_ERR_USAGE (NULL buffer or out), CB_ERR_NOMEM (size below the overhead).
 */
#define CB_CONTEXT_OVERHEAD 2048
cb_status cb_context_create_fixed(void* buffer, size_t size, cb_context** out);

/* Destroys a context and every geometry and result in it. NULL is a no-op. */
void cb_context_destroy(cb_context* ctx);

/*
 * Forgets every geometry and result of the context (their handles and views become
 * invalid) and clears the last error. The arena keeps its largest chunk for reuse.
 * This is also how a context recovers after CB_ERR_NOMEM.
 */
cb_status cb_context_reset(cb_context* ctx);

/* Caps the bytes the arena may take from the allocator (0: no cap, the default). A fixed
   buffer is capped by its size anyway. */
cb_status cb_context_set_memory_limit(cb_context* ctx, size_t max_bytes);

/*
 * Memory figures of the arena, in bytes; any pointer may be NULL.
 *   used: handed out now; peak: the most handed out since creation or the last reset;
 *   reserved: taken from the allocator or buffer;
 *   failed_request: the size of the request that caused the last CB_ERR_NOMEM (0: none
 *   since the last reset).
 */
cb_status cb_context_memory(const cb_context* ctx, size_t* used, size_t* peak, size_t* reserved,
                            size_t* failed_request);

/*
 * The message of the last failed call on this context, "" if the last call succeeded.
 * Parse and geometry errors read "name:line:column: error: ..." (text input) or
 * "name: error: loop 2 vertex 5 ..." (geometry built by calls). Valid until the next
 * call on the context that can fail; cb_context_errmsg, cb_context_error_location and
 * cb_context_memory leave it as it is. NULL ctx gives "".
 */
const char* cb_context_errmsg(const cb_context* ctx);

/*
 * Where the last error was found in an input text: line and column are 1-based
 * (column counts bytes), offset is the 0-based byte offset. All three are 0 / 0 / -1
 * when the error had no text location. Any pointer may be NULL.
 */
cb_status cb_context_error_location(const cb_context* ctx, int32_t* line, int32_t* column,
                                    int64_t* offset);

/* ---------------------------------------------------------------- options -- */

/*
 * Progress: called between and inside long stages with fraction in [0, 1] of that
 * stage. Return 0 to go on, anything else to stop (the call then fails with
 * CB_ERR_CANCELLED).
 */
typedef int32_t (*cb_progress_fn)(void* user, int32_t stage, double fraction);

typedef struct cb_options {
    size_t struct_size;          /* sizeof(cb_options) as the caller compiled it */
    int32_t until;               /* last stage to run, CB_STAGE_*; default CB_STAGE_MESH */
    int32_t smooth_iterations;   /* cross-field smoothing sweeps (paper Alg. 3); default 3 */
    double size;                 /* > 0 overrides the geometry's target size; default 0 */
    double w1;                   /* >= 0 overrides the size weight of Eq. 14; default -1 */
    double w2;                   /* >= 0 overrides the anisotropy weight of Eq. 14; default -1 */
    double min_angle_deg;        /* triangulation quality bound, in (0, 60); default 28; above
                                    about 33 refinement may not end before max_vertices */
    int64_t max_vertices;        /* triangulation vertex budget (CB_ERR_LIMIT past it); default 50000000 */
    cb_progress_fn progress;     /* NULL: no progress reports; default NULL */
    void* progress_user;         /* passed to progress */
    int64_t max_division_nodes;  /* branch-and-bound node limit of the division search, >= 1;
                                    default 200000; the search also ends once its best
                                    divisions have stood for a fortieth of this many nodes.
                                    A limit that ends the search gives the best
                                    divisions found (CB_DIVISIONS_FEASIBLE), or CB_ERR_STAGE if
                                    it came before any */
    double max_division_seconds; /* > 0: wall-clock limit of that search, likewise; default 0, none */
    int32_t mesh_smoothing_sweeps; /* >= 0: at most this many smoothing sweeps of the quad mesh;
                                      0 keeps the transfinite grids as they are; default 20 */
} cb_options;

/*
 * Fills options with the defaults above. Pass sizeof(cb_options): a caller built against
 * an older, shorter struct gets only the fields it knows filled, and cb_decompose uses
 * defaults for the rest. A struct_size larger than this library's cb_options (a newer
 * caller) fills the fields this library knows and sets struct_size to its own size. Errors: CB_ERR_USAGE (NULL, or struct_size too small to hold
 * struct_size itself).
 */
cb_status cb_options_init(cb_options* options, size_t struct_size);

/* --------------------------------------------------------------- geometry -- */

typedef struct cb_geometry cb_geometry;

/* Input formats. */
#define CB_FORMAT_AUTO 0 /* by the name's extension: ".poly" is POLY, ".obj", ".off", ".ply", ".stl"
                            and ".msh" (any case) their surface format, anything else CBG */
#define CB_FORMAT_CBG 1  /* crossblock format v1: docs/geometry-format.md */
#define CB_FORMAT_POLY 2 /* Triangle's .poly: boundary segments make loops, the others features */
/* Triangulated surfaces (see "surfaces" below): the text may be binary (PLY, STL). */
#define CB_FORMAT_OBJ 3  /* Wavefront OBJ: v, f (polygons split), l lines as features */
#define CB_FORMAT_OFF 4  /* Object File Format */
#define CB_FORMAT_PLY 5  /* PLY, ASCII or binary */
#define CB_FORMAT_STL 6  /* STL, ASCII or binary */
#define CB_FORMAT_MSH 7  /* Gmsh MSH 2.2 or 4.1: triangles, lines as features */

/*
 * Parses and validates a geometry from text[0, length) (need not be NUL-terminated).
 * name is used in messages ("disk.cbg:7:5: error: ..."); NULL means "input".
 * On success *out is a valid geometry. Errors: CB_ERR_PARSE (syntax), CB_ERR_GEOMETRY
 * (invalid domain), CB_ERR_LIMIT, CB_ERR_NOMEM, CB_ERR_USAGE; the location is in
 * cb_context_error_location(). A surface format (CB_FORMAT_OBJ ... CB_FORMAT_MSH) gives a
 * surface geometry, cleaned as "surfaces" below says; binary input is located by byte
 * ("wing.stl: byte 284: error: ...", line and column 0, the offset set).
 */
cb_status cb_geometry_parse(cb_context* ctx, const char* text, size_t length, const char* name,
                            int32_t format, cb_geometry** out);

/*
 * Reads a file and parses it by its extension (any case): .cbg (format v1), .poly, and the
 * triangulated surfaces .obj, .off, .ply, .stl, .msh (a surface geometry, see "surfaces"
 * below); other extensions CB_ERR_USAGE; an unreadable file CB_ERR_IO. Messages name the
 * path as given.
 */
cb_status cb_geometry_load(cb_context* ctx, const char* path, cb_geometry** out);

/*
 * Starts an empty geometry to build by calls. Add loops, features and metric samples,
 * then cb_geometry_validate() (cb_decompose() validates too). Messages name the
 * geometry "geometry" and point at loops, features and vertices by 0-based index.
 */
cb_status cb_geometry_create(cb_context* ctx, cb_geometry** out);

/*
 * Adds a closed loop of n >= 3 points, xy being n x 2 doubles; do not repeat the first
 * point at the end. corners, if not NULL, holds n int32_t: nonzero marks a vertex that is
 * always a corner (like 'c' in the text format). Either orientation. The data is copied.
 * Errors: CB_ERR_USAGE (NULL geometry or xy, n < 0), CB_ERR_LIMIT, CB_ERR_NOMEM.
 * Shape errors (n < 3, crossings) are found by cb_geometry_validate.
 */
cb_status cb_geometry_add_loop(cb_geometry* g, const double* xy, int32_t n, const int32_t* corners);

/* Adds a feature (an open polyline the blocks must align with) of n points, n x 2 doubles. */
cb_status cb_geometry_add_feature(cb_geometry* g, const double* xy, int32_t n);

/* Adds a metric sample at (x, y): target size h1 along angle_deg (degrees from the x axis)
   and h2 across it. */
cb_status cb_geometry_add_metric(cb_geometry* g, double x, double y, double h1, double h2,
                                 double angle_deg);

/*
 * Adds a grade (issue 16; format v1 `grade NAME H G`): target size h on the loop or feature
 * called `name` (its own name, or "loop_<i>" / "feature_<j>" by its index once validated),
 * growing with the distance d from it as h + (rate - 1) * d. The isotropic size anywhere is
 * the least of the size and every grade; metric samples or a metric callback are bounded by
 * it in both directions (h1, h2 <= the grade's size). The name is looked up at validation,
 * since the default names follow the validated order: a name that is no part's is refused
 * there (CB_ERR_GEOMETRY naming the grade by its index and name). Renaming a graded part of
 * a validated geometry renames its grades too. The text is copied.
 * Errors: CB_ERR_USAGE (NULL geometry or name, h not > 0, rate not >= 1, a value not finite;
 * a parsed geometry; a triangulated surface), CB_ERR_NOMEM.
 */
cb_status cb_geometry_add_grade(cb_geometry* g, const char* name, double h, double rate);

/*
 * Adds a boundary layer (issue 16; format v1 `layer NAME H1 G T`) on the loop called `name`
 * (its own name or "loop_<i>"): at distance d < thickness from the loop the size across it is
 * h1 + (rate - 1) * d, along it the isotropic size (the least of the size and the grades),
 * aligned with the nearest wall tangent; beyond, a handover to the isotropic size (the manual
 * of the format, docs/geometry-format.md, says how). Looked up at validation as a grade's name;
 * a feature's name is refused there (CB_ERR_GEOMETRY), since a layer grows from a loop.
 * Renaming the loop of a validated geometry renames its layers too. The text is copied.
 * Errors: CB_ERR_USAGE (NULL geometry or name, h1 or thickness not > 0, rate not >= 1, a value
 * not finite; a parsed geometry; a triangulated surface), CB_ERR_NOMEM.
 */
cb_status cb_geometry_add_layer(cb_geometry* g, const char* name, double h1, double rate, double thickness);

/* Sets the global isotropic target size (> 0; default: bounding-box diagonal / 20). */
cb_status cb_geometry_set_size(cb_geometry* g, double size);

/* Sets w1 (size gradient) and w2 (anisotropy) of Eq. 14, both >= 0; default 50 and 50. */
cb_status cb_geometry_set_weights(cb_geometry* g, double w1, double w2);

/*
 * A caller's metric: at (x, y, z) write the target sizes h1, h2 (> 0) and the direction
 * of h1 in degrees; return 0, or nonzero to fail the stage that asked (CB_ERR_STAGE).
 * It replaces the metric samples. Called from the thread running cb_decompose.
 */
typedef int32_t (*cb_metric_fn)(void* user, double x, double y, double z, double* h1,
                                double* h2, double* angle_deg);
cb_status cb_geometry_set_metric_fn(cb_geometry* g, cb_metric_fn fn, void* user);

/*
 * Names loop `loop` or feature `feature` (0-based, in the geometry's current order: the
 * order of the cb_geometry_add_* calls, or once validated the order of cb_geometry_loop, the
 * outer loop being loop 0). Every output calls the part by that name: MSH physical groups,
 * SU2 markers, the connectivity file, VTK field data, the report, cb_geometry_write; a part
 * without one is "loop_<i>" or "feature_<j>" by its index once validated. Format v1 gives
 * names in the text (docs/geometry-format.md); these calls name the parts of any geometry,
 * parsed (a .poly file has no names) or built, validated or not: a name changes no shape, so
 * a validated geometry stays validated. Renaming a part is allowed.
 * A name matches [A-Za-z_][A-Za-z0-9_.-]*, is not a number (inf, infinity, nan in any case),
 * not of the forms loop_<digits> and feature_<digits>, and belongs to no other loop or
 * feature of the geometry. The text is copied.
 * Errors: CB_ERR_USAGE (NULL geometry or name, index out of range, a name that is none or is
 * another part's; a triangulated surface, whose parts are not named in this version),
 * CB_ERR_NOMEM.
 */
cb_status cb_geometry_set_loop_name(cb_geometry* g, int32_t loop, const char* name);
cb_status cb_geometry_set_feature_name(cb_geometry* g, int32_t feature, const char* name);

/*
 * Checks a built geometry: at least one loop; loops with 3 or more distinct vertices,
 * no repeated consecutive vertex, nonzero area; no loop crossing or touching itself or
 * another; one outer loop containing all others, no hole inside another; features
 * inside the domain, touching the boundary only at their ends, not crossing each other;
 * finite values, sizes > 0. Then it orients the loops (outer first, counter-clockwise;
 * holes clockwise) and finds the corners. Parsed geometries are already validated;
 * adding to a geometry makes it unvalidated again.
 * Errors: CB_ERR_GEOMETRY, CB_ERR_LIMIT, CB_ERR_NOMEM, CB_ERR_USAGE.
 */
cb_status cb_geometry_validate(cb_geometry* g);

/*
 * Views of a validated geometry (CB_ERR_USAGE before validation). Any out pointer may
 * be NULL. Loop 0 is the outer loop.
 *   counts: loops (outer included), features, corners, metric samples.
 *   loop i: n points, xy being n x 2 doubles, outer loop counter-clockwise, holes clockwise.
 *   feature i: n points, n x 2 doubles.
 *   corner i: on loop `loop` at vertex `vertex`, interior angle in degrees, and
 *     n_c = round(angle / 90) (paper Eq. 10), but at least 1 (no block has a cusp). A
 *     vertex is a corner where n_c != 2 or the input marked it; a hole without corners
 *     gets one at its sharpest vertex (n_c = 2), so no separatrix can spiral round it.
 *   measures: the domain's area and the target size in effect.
 */
cb_status cb_geometry_counts(const cb_geometry* g, int32_t* loops, int32_t* features,
                             int32_t* corners, int32_t* metric_samples);
cb_status cb_geometry_loop(const cb_geometry* g, int32_t loop, const double** xy, int32_t* n);
cb_status cb_geometry_feature(const cb_geometry* g, int32_t feature, const double** xy, int32_t* n);
cb_status cb_geometry_corner(const cb_geometry* g, int32_t corner, int32_t* loop, int32_t* vertex,
                             double* angle_deg, int32_t* n_c);
cb_status cb_geometry_measures(const cb_geometry* g, double* area, double* target_size);

/*
 * Writes a validated geometry as format v1 text into the arena: *text (NUL-terminated)
 * and *length. Parsing that text gives the same geometry, bit for bit.
 */
cb_status cb_geometry_write(const cb_geometry* g, const char** text, size_t* length);

/*
 * The name loop `loop` or feature `feature` of a validated geometry goes by (0-based, as
 * cb_geometry_loop numbers them): its own, or "loop_<i>" / "feature_<j>". *name is
 * NUL-terminated text held by the geometry (nothing is allocated), valid until the part is
 * named again, the geometry is changed, or the context is reset.
 * Errors: CB_ERR_USAGE (not validated, index out of range, name NULL, a triangulated surface).
 */
cb_status cb_geometry_loop_name(const cb_geometry* g, int32_t loop, const char** name);
cb_status cb_geometry_feature_name(const cb_geometry* g, int32_t feature, const char** name);

/* --------------------------------------------------------------- surfaces -- */

/*
 * A triangulated surface (a surface file, or cb_geometry_from_triangles) is cleaned when it
 * is loaded or parsed, so that every refusal comes from that call with CB_ERR_GEOMETRY (or
 * CB_ERR_LIMIT) and a message naming the face, point or line and where the file has it:
 *   - points that are equal weld into one vertex (an STL gives each facet three points);
 *     with a weld tolerance > 0, a point within it of an earlier point that kept its place
 *     joins that one (the first of a cluster stays, no chains); points no face uses are
 *     dropped. Vertices keep the order of their first input point.
 *   - refused: no face; a coordinate not finite or beyond 1e150; a degenerate face (a point
 *     twice, two corners welded into one, corners on one line); an edge with three or more
 *     faces; the same face twice; a vertex whose faces make more than one fan (surfaces
 *     touching at a point); a non-orientable surface; more than one connected component (the
 *     message counts them and gives a point on each); zero area.
 *   - the faces are turned to agree with face 0 (breadth first), which keeps its own
 *     orientation; "counter-clockwise" below is seen from the side its normal points to.
 *   - boundary loops: the free edges, each loop with the surface on its left, loops in the
 *     order of their lowest vertex, each starting there. A closed surface has none.
 *   - features: edges whose faces' normals differ by more than the feature angle, and the
 *     file's lines (OBJ "l", MSH line elements: every point a vertex of a face, every step an
 *     edge of the faces, else refused naming the line), chained into polylines that end at a
 *     free end, a branch point, a loop, or where one line meets another (or closed).
 *   - corners: the surface cut open along its loops and features has round each vertex on a
 *     cut a fan of faces between two cut edges (one at a loop vertex, two at a point inside a
 *     feature, one of the whole turn at a feature's free end). Its angle is intrinsic, the sum
 *     of its triangles' angles at the vertex, and n_c = round(angle / 90 degrees) (paper Eq.
 *     10), at least 1; a fan with n_c != 2 is a corner. A cube has 24 (three at each vertex).
 *   - curvature: per vertex the angle defect, 2 pi - the sum of its angles inside, and on a
 *     loop the boundary's turning, pi - that sum. Gauss-Bonnet, the sum of both over the
 *     vertices = 2 pi chi (chi = V - E + F), holds to rounding.
 * The weld tolerance and the feature angle are settings of the context, not of cb_options,
 * because cleaning (and refusing) happens when the surface is loaded, before any options.
 * A surface runs to the divisions stage in this version: its triangulation is its own cleaned
 * triangles (remeshing is not implemented yet), the field's singularities have x, y, z, the
 * separatrices are traced on the surface and its blocks are the faces they cut, and the
 * divisions' targets are lengths along the arcs in space over the target size.
 * cb_decompose with options->until after CB_STAGE_DIVISIONS gives CB_ERR_NOT_IMPLEMENTED (the
 * message names the mesh stage), and so do cb_result_svg, cb_result_msh and cb_geometry_write. The
 * planar views cb_geometry_loop, cb_geometry_feature and cb_geometry_corner are CB_ERR_USAGE
 * on a surface; cb_geometry_counts gives its loops, features and corners (0 metric samples),
 * cb_geometry_measures its area and target size (by default the bounding box's diagonal / 20,
 * cb_geometry_set_size changes it on a surface made by cb_geometry_from_triangles);
 * cb_geometry_add_loop, _add_feature and _add_metric are CB_ERR_USAGE on any surface.
 */

/*
 * How this context cleans the surfaces it loads, parses or is given from now on (kept across
 * cb_context_reset): points closer than weld_tolerance (>= 0, finite; default 0: equal
 * points only) weld, and an edge whose faces' normals differ by more than feature_angle_deg
 * (in [0, 180]; default 60; 0: no sharp edges) is a feature.
 * Errors: CB_ERR_USAGE (NULL ctx, a value out of range).
 */
cb_status cb_context_set_surface_options(cb_context* ctx, double weld_tolerance, double feature_angle_deg);

/*
 * A surface geometry from n_vertices points, xyz being n_vertices x 3 doubles, and
 * n_triangles >= 1 triangles, n_triangles x 3 int32_t 0-based indices into them. The data is
 * copied and cleaned as above; messages name the geometry "geometry" and point at
 * "triangle 7" and at points by index and coordinates.
 * Errors: CB_ERR_USAGE (NULL ctx, out, or xyz / triangles with a count > 0, a count < 0),
 * CB_ERR_LIMIT (more than CB_MAX_INPUT_VERTICES points or twice as many triangles),
 * CB_ERR_GEOMETRY (an index out of range, and every refusal above), CB_ERR_NOMEM.
 */
cb_status cb_geometry_from_triangles(cb_context* ctx, const double* xyz, int32_t n_vertices,
                                     const int32_t* triangles, int32_t n_triangles, cb_geometry** out);

/* *is_surface = 1 for a surface geometry, 0 for a planar one. */
cb_status cb_geometry_is_surface(const cb_geometry* g, int32_t* is_surface);

/*
 * Views of a surface geometry (CB_ERR_USAGE on a planar one). Any out pointer may be NULL.
 * Indices are 0-based; an index out of range is CB_ERR_USAGE.
 *   summary: the cleaned vertices and triangles, the Euler characteristic chi, the faces of
 *     the input as its file counts them (a polygon split into triangles is one), the input
 *     points merged into another by welding, and the sums of the angle defects over the
 *     interior vertices (total Gaussian curvature) and over the loops' vertices (turning).
 *   mesh: xyz, n_vertices x 3 doubles; triangles, n_triangles x 3 vertex indices, oriented
 *     alike; neighbours and edge_tags, n_triangles x 3 int32_t each, entry 3t+i for the edge
 *     opposite vertex i of triangle t (from vertex i+1 to i+2, mod 3): the triangle across it
 *     (-1 on a loop), and what it lies on: -1 nothing, L >= 0 loop L, -2 - F feature F
 *     (both triangles of a feature edge carry its tag), as cb_result_triangle_adjacency.
 *   loop i: n vertex indices, the surface on its left (the last vertex joins the first).
 *   feature i: n vertex indices, and closed = 1 when the last vertex joins the first.
 *   corner i: the fan round vertex `vertex` from its edge to vertex `from` counter-clockwise
 *     to its edge to vertex `to` (from == to at a feature's free end), its intrinsic angle in
 *     degrees and n_c; corners are ordered by vertex.
 *   curvature: n_vertices doubles, each vertex's angle defect (inside) or turning (on a loop).
 *   origin: n_vertices int32_t, the (first) input point each vertex came from, and
 *     n_triangles int32_t, the input triangle each triangle came from (a file's polygon split
 *     in k triangles counts k here).
 */
cb_status cb_geometry_surface_summary(const cb_geometry* g, int32_t* n_vertices, int32_t* n_triangles,
                                      int32_t* euler_characteristic, int32_t* input_faces,
                                      int32_t* welded_vertices, double* total_gaussian_curvature,
                                      double* total_boundary_turning);
cb_status cb_geometry_surface_mesh(const cb_geometry* g, const double** xyz, const int32_t** triangles,
                                   const int32_t** neighbours, const int32_t** edge_tags);
cb_status cb_geometry_surface_loop(const cb_geometry* g, int32_t loop, const int32_t** vertices, int32_t* n);
cb_status cb_geometry_surface_feature(const cb_geometry* g, int32_t feature, const int32_t** vertices,
                                      int32_t* n, int32_t* closed);
cb_status cb_geometry_surface_corner(const cb_geometry* g, int32_t corner, int32_t* vertex, int32_t* from,
                                     int32_t* to, double* angle_deg, int32_t* n_c);
cb_status cb_geometry_surface_curvature(const cb_geometry* g, const double** angle_defect);
cb_status cb_geometry_surface_origin(const cb_geometry* g, const int32_t** input_point,
                                     const int32_t** input_triangle);

/* ---------------------------------------------------------------- results -- */

typedef struct cb_result cb_result;

/*
 * Runs the pipeline on g (validating it first if needed) up to options->until, and
 * gives the result in *out. options may be NULL (defaults). g must belong to ctx.
 * Options out of range (max_division_nodes < 1, max_division_seconds < 0 or NaN,
 * mesh_smoothing_sweeps < 0, ...) are CB_ERR_USAGE, before any work.
 * Errors: as cb_geometry_validate, plus CB_ERR_STAGE (e.g. the layout stage found a block
 * that is not a topological quad, or no division numbers satisfy a chain of blocks even
 * with transition blocks, or none was found before the division search's limit, or the
 * mesh kept an inverted quad, which is never output: the message names a point inside a
 * block), CB_ERR_CANCELLED,
 * CB_ERR_LIMIT, and CB_ERR_INTERNAL for a bug (a cross-field that fails its Poincare-Hopf
 * check is one).
 */
cb_status cb_decompose(cb_context* ctx, cb_geometry* g, const cb_options* options, cb_result** out);

/* The last stage the result completed (CB_STAGE_*). */
cb_status cb_result_stage(const cb_result* r, int32_t* stage);

/* The geometry the result was computed from. */
cb_status cb_result_geometry(const cb_result* r, const cb_geometry** g);

/*
 * The JSON report of the run (see the README: keys are added, never renamed) as
 * NUL-terminated text in the arena. It includes "memory.arena_peak_bytes" as of
 * this call.
 */
cb_status cb_result_report(cb_result* r, const char** json, size_t* length);

/*
 * An SVG picture of the last stage completed, as NUL-terminated text in the arena: the
 * loops, features and corners; after CB_STAGE_TRIANGULATE the triangles; after
 * CB_STAGE_FIELD a cross at the vertices (at most about 6000 of them, a regular subset of
 * a larger mesh), the singularities as dots (k = -1 blue, k = +1 red) and the field's
 * corners as squares coloured by n_c; after CB_STAGE_LAYOUT the blocks instead, each a
 * <polygon> filled in a light colour of its own, the interior arcs as thin dark lines, the
 * loops and features black and thicker, the singular points as dots (coloured as before),
 * the field's corners as small squares and the T-junctions and landing points as small
 * white circles. After CB_STAGE_DIVISIONS the same, and at the middle of each arc a
 * <text> label "(target, n)" (the target with one decimal, as in the paper's Fig. 22);
 * arcs with n = 0 dashed; each transition block outlined thick and hatched, the group of
 * them titled with their indices. After CB_STAGE_MESH the quad mesh instead: each quad a
 * polygon filled in its block's colour, the block boundaries darker than the quad edges,
 * loops and features black, irregular vertices as dots (3-valent blue, 5-valent red).
 */
cb_status cb_result_svg(cb_result* r, const char** svg, size_t* length);

/*
 * The mesh of the last stage as a file's text in the arena (NUL-terminated): Gmsh MSH 4.1
 * ASCII or legacy VTK. From CB_STAGE_TRIANGULATE on (CB_ERR_USAGE before): the triangles,
 * with MSH physical groups "domain" (the triangles) and one per loop and feature (their
 * edges) named as the part (cb_geometry_loop_name: "loop_<i>", "feature_<j>" for a part
 * without a name of its own), and VTK cell data min_angle_deg. From CB_STAGE_FIELD on the
 * VTK file also has point data "cross" (a vector: the cross's first direction, unit length)
 * and "distance" (to the nearest loop or feature), and cell data "singularity_index" (k of
 * each triangle, 0 in a regular one). From CB_STAGE_LAYOUT on the VTK file is the block layout instead:
 * an UNSTRUCTURED_GRID whose points are the arcs' polylines (cb_result_layout_arc, arc by
 * arc, z = 0), with one VTK_POLY_LINE cell (type 4) per arc in arc order, then one
 * VTK_VERTEX cell (type 1) per node in node order, on an end point of an arc at it (a node
 * on no arc, which a valid layout has not, gets a point of its own after the arcs'); cell
 * data "arc_kind" (CB_ARC_*) and "arc_ref", both -1 on node cells, and "node_kind"
 * (CB_NODE_*), -1 on arc cells. From CB_STAGE_DIVISIONS on it also has the cell data
 * "divisions" (int: the arc's n) and "target" (double: its target), both -1 on node cells.
 * Where a loop or feature has a name of its own, the layout VTK file also has field data
 * (FIELD FieldData, after CELL_TYPES): for every loop, then every feature, an int array named
 * as the part, of one tuple (arc_kind, arc_ref), the part's CB_ARC_* kind and index.
 * The MSH file stays the triangles until CB_STAGE_MESH.
 * From CB_STAGE_MESH on both are the quad mesh (cb_result_quad_mesh), z = 0: the MSH file
 * has every vertex once (node tag v + 1 for vertex v), a surface entity per block with quads
 * (physical group "block_<b>") holding them as type 3 elements, and a curve entity per loop
 * and feature (physical group: the part's name, as above) holding the mesh edges along it
 * as type 1 elements; the VTK file has the quads as VTK_QUAD cells (type 9) in quad order,
 * cell data "block", "grid" (cb_result_grid index) and "scaled_jacobian", and point data
 * "vertex_kind" (0 interior, 1 on a loop or feature, 2 fixed).
 */
cb_status cb_result_msh(cb_result* r, const char** msh, size_t* length);
cb_status cb_result_vtk(cb_result* r, const char** vtk, size_t* length);

/*
 * The triangulation (from CB_STAGE_TRIANGULATE on; CB_ERR_USAGE before). Any out pointer
 * may be NULL.
 *   xy: n_vertices x 2 doubles. The input's points come first, in input order (loops, then
 *     features) with repeated feature points merged, then the points refinement added.
 *   triangles: n_triangles x 3 vertex indices (0-based), counter-clockwise.
 */
cb_status cb_result_triangles(const cb_result* r, const double** xy, int32_t* n_vertices,
                              const int32_t** triangles, int32_t* n_triangles);

/*
 * Adjacency of the triangulation, both n_triangles x 3 int32_t, entry 3t+i for the edge of
 * triangle t opposite its vertex i (from vertex i+1 to i+2, mod 3):
 *   neighbours: the triangle across that edge, -1 on a boundary loop;
 *   edge_tags: what the edge lies on: -1 nothing, L >= 0 loop L (0 the outer loop),
 *     -2 - F feature F (so -2 is feature 0). Both triangles of a feature edge carry its tag.
 */
cb_status cb_result_triangle_adjacency(const cb_result* r, const int32_t** neighbours,
                                       const int32_t** edge_tags);

/*
 * The cross-field (from CB_STAGE_FIELD on; CB_ERR_USAGE before). Any out pointer may be
 * NULL; on failure the outs are left unchanged. Indices (i, triangle, vertex) are 0-based;
 * an index out of range is CB_ERR_USAGE. Triangles and vertices are those of
 * cb_result_triangles.
 *   field_counts: the number of singularities and of field corners, and the Euler
 *     characteristic chi of the surface cut open along its features (1 for a disk, 0 for
 *     an annulus). Poincare-Hopf holds on every result (n_c as in paper Eq. 10):
 *       -sum of k over the singularities + sum over the corners of (2 - n_c) = 4 chi.
 *   singularity i: its index k, the paper's valence - 4 (k = -1 is a 3-valent node, +1 a
 *     5-valent one); (x, y, z), the centroid of the singular triangle, where the layout
 *     puts the singular point (z = 0 in the plane) unless it pinches a 3-valent one in a
 *     sharp corner's wedge (its layout node then says where it went); and that triangle.
 *     In triangle order.
 *   field_corner i: a boundary vertex where separatrices leave the boundary, n_c - 1 of
 *     them: every corner of the geometry (cb_geometry_corner), and every other vertex of a
 *     loop or a feature where the cross turns by other than a half turn (n_c != 2). A
 *     point inside a feature has a fan on each side and may appear twice; a feature's
 *     free end has one fan of 360 degrees (n_c = 4). vertex is a triangulation vertex,
 *     angle_deg the fan's angle inside the domain in degrees, n_c the number of quarter
 *     turns the cross makes across it (Eq. 10: round(angle / 90) wherever one cross can
 *     honour it).
 *   crosses: per vertex, n_vertices doubles theta (radians, in [0, pi/2)) and
 *     n_vertices x 9 doubles frames: the vertex's tangent frame u, v, n (three 3-vectors;
 *     n = u x v is the normal). The cross's directions are cos(theta + j pi/2) u +
 *     sin(theta + j pi/2) v, j = 0..3. In the plane every frame is u = (1, 0, 0),
 *     v = (0, 1, 0), n = (0, 0, 1), so theta is the angle from the x axis.
 */
cb_status cb_result_field_counts(const cb_result* r, int32_t* singularities, int32_t* corners,
                                 int32_t* euler_characteristic);
cb_status cb_result_singularity(const cb_result* r, int32_t i, int32_t* k, double* x, double* y,
                                double* z, int32_t* triangle);
cb_status cb_result_field_corner(const cb_result* r, int32_t i, int32_t* vertex, double* angle_deg,
                                 int32_t* n_c);
cb_status cb_result_crosses(const cb_result* r, const double** theta, const double** frames,
                            int32_t* n_vertices);

/* What a layout node is (cb_result_layout_node). */
#define CB_NODE_SINGULARITY 0  /* a singular point; ref: cb_result_singularity index */
#define CB_NODE_CORNER 1       /* a field corner; ref: cb_result_field_corner index */
#define CB_NODE_LANDING 2      /* where a separatrix ends on a loop or feature; ref: separatrix */
#define CB_NODE_T_JUNCTION 3   /* where a separatrix ends on another; ref: the one that stopped */

/* What a layout arc lies on (cb_result_layout_arc). */
#define CB_ARC_BOUNDARY 0      /* a piece of loop ref, the domain on its left */
#define CB_ARC_FEATURE 1       /* a piece of feature ref */
#define CB_ARC_INTERIOR 2      /* a piece of separatrix ref */

/*
 * The block layout (from CB_STAGE_LAYOUT on; CB_ERR_USAGE before): the separatrices cut
 * the domain into blocks, each a topological quad. Any out pointer may be NULL; on failure
 * the outs are left unchanged. Indices are 0-based; an index out of range is CB_ERR_USAGE.
 *   layout_counts: the nodes, arcs and blocks; the separatrices traced (separatrix
 *     indices run below this; a few are no arc: withdrawn where they ran along a boundary
 *     or another trace, or gave way to a narrow-block snap; the report's
 *     layout.separatrices leaves those out), and how many stop on another (T-junctions:
 *     partial contiguity, paper Fig. 20).
 *   layout_node i: its kind (CB_NODE_*), where it is (z = 0 in the plane; on a triangulated
 *     surface the point on it in space), and ref as the kind says.
 *   layout_arc i: its kind (CB_ARC_*), ref (loop, feature or separatrix index), its end
 *     nodes, and its polyline: n_points x 2 doubles from node `from` to node `to`. No node
 *     lies inside an arc. On a triangulated surface the polyline is in space and xy must be
 *     NULL (CB_ERR_NOT_IMPLEMENTED otherwise: a 3-D accessor is not written yet).
 *   block i: its four corner nodes, counter-clockwise, and its area. Side s (0..3) runs
 *     from corners[s] to corners[(s + 1) % 4]. On a surface the area is that of the block's
 *     boundary seen along its mean normal, not of the curved surface inside.
 *   block_side: the arcs along side s of a block, in order: n_arcs >= 1 entries, each
 *     2 * arc, or 2 * arc + 1 when the side runs the arc from `to` to `from`. The side's
 *     nodes are the first entry's start and every entry's end. Those strictly inside the
 *     side are where the field goes straight on for this block: T-junctions and landing
 *     points of a neighbour, and, where blocks merged or a star lost an arm, singular
 *     points and field corners too. None is a corner of this block.
 */
cb_status cb_result_layout_counts(const cb_result* r, int32_t* nodes, int32_t* arcs, int32_t* blocks,
                                  int32_t* separatrices, int32_t* t_junctions);
cb_status cb_result_layout_node(const cb_result* r, int32_t i, int32_t* kind, double* x, double* y,
                                double* z, int32_t* ref);
cb_status cb_result_layout_arc(const cb_result* r, int32_t i, int32_t* kind, int32_t* ref, int32_t* from,
                               int32_t* to, const double** xy, int32_t* n_points);
cb_status cb_result_block(const cb_result* r, int32_t i, int32_t corners[4], double* area);
cb_status cb_result_block_side(const cb_result* r, int32_t block, int32_t side, const int32_t** arcs,
                               int32_t* n_arcs);

/* How the division search ended (cb_result_divisions_summary). */
#define CB_DIVISIONS_OPTIMAL 0   /* proved optimal: objective == bound (within 1e-9) */
#define CB_DIVISIONS_FEASIBLE 1  /* max_division_nodes or max_division_seconds ended the
                                    search: the best found, objective - bound its gap */

/*
 * The division numbers (from CB_STAGE_DIVISIONS on; CB_ERR_USAGE before): an integer n per
 * segment, the number of mesh intervals along it (paper §7, Fig. 21, 22). A segment is a
 * piece of a block side between two layout nodes, that is a layout arc: segment i is
 * arc i of cb_result_layout_arc. Every block gets an m x n grid (opposite sides' n sum
 * alike) or, where the grid templates of a chain of blocks conflict, the transition
 * template (a 3-5 singularity pair inside: each pair of opposite sides differs by exactly
 * one). An arc below half a division may get n = 0, which collapses a very thin block to a
 * line: an interior arc (but not one between two points of the input a tenth of a division
 * apart or more), or a loop or feature arc from a landing (never one between two corners,
 * never all of a feature's, never on a loop under three divisions round). Any out pointer
 * may be NULL; on failure the outs are left unchanged. Indices are 0-based; an index out of
 * range is CB_ERR_USAGE.
 *   divisions_summary: status (CB_DIVISIONS_*), the objective, sum over segments of
 *     c(target, n): r + 1/r - 2 at r = n / target at the corners n = 1, floor(target),
 *     ceil(target) and target * 2^k rounded (k = -6 .. 6, those above 1), straight between
 *     them and past the last, and 2 target at n = 0 (so twice and half the target cost
 *     alike); a proved lower bound on it (== objective when optimal),
 *     the branch-and-bound nodes explored, how many blocks are transition blocks, and how
 *     many segments have n = 0.
 *   segment_divisions arc: its target (the metric length of the arc, the integral of 1/h
 *     along it: the ideal number of intervals), that target rounded to the nearest integer
 *     (what each segment alone would get), and n, the number solved for.
 *   block_divisions block: n_sides[s], the sum of n over the arcs of side s (0..3,
 *     cb_result_block_side), and transition: 1 for a transition block, else 0. For a grid
 *     block n_sides[0] == n_sides[2] and n_sides[1] == n_sides[3].
 */
cb_status cb_result_divisions_summary(const cb_result* r, int32_t* status, double* objective, double* bound,
                                      int64_t* nodes, int32_t* transition_blocks, int32_t* zero_segments);
cb_status cb_result_segment_divisions(const cb_result* r, int32_t arc, double* target, int32_t* rounded,
                                      int32_t* n);
cb_status cb_result_block_divisions(const cb_result* r, int32_t block, int32_t n_sides[4], int32_t* transition);

/*
 * The block-structured quad mesh (from CB_STAGE_MESH on; CB_ERR_USAGE before): each segment
 * cut into its n intervals at equal metric length, shared by the blocks on both sides (so
 * the mesh conforms across block interfaces and T-junctions); a structured grid per block by
 * transfinite interpolation, six per transition block (patches round its 3-5 pair), none
 * for a block collapsed to a line; then smoothed across the interfaces, loop and feature
 * vertices sliding along them, layout nodes on them fixed. No quad is inverted. Any out
 * pointer may be NULL; on failure the outs are left unchanged. Indices are 0-based; an
 * index out of range is CB_ERR_USAGE.
 *   mesh_summary: the vertices, quads and structured grids; the irregular vertices
 *     (interior vertices of valence other than 4); the least and the mean scaled Jacobian
 *     of the quads (a quad's is its least corner's: the cross product of the corner's two
 *     edges over the product of their lengths; 1 for a rectangle, > 0 for every quad).
 *   quad_mesh: xy, n_vertices x 2 doubles; quads, n_quads x 4 vertex indices,
 *     counter-clockwise; quad_block, n_quads block indices (cb_result_block).
 *   grid i: the block it meshes; patch, 0 for a grid block and 0..5 for the patches of a
 *     transition block; ni x nj quads, so (ni + 1) x (nj + 1) points, point (i, j) at
 *     index j * (ni + 1) + i of vertices (mesh vertex indices) and of xy (their
 *     coordinates, 2 doubles each). In a grid block (patch 0, cb_result_block_divisions
 *     transition 0) ni is n_sides[0] and nj n_sides[1]: (i, 0) runs along side 0 from
 *     corners[0], (0, j) along side 3 backwards, from corners[0] to corners[3].
 */
cb_status cb_result_mesh_summary(const cb_result* r, int32_t* n_vertices, int32_t* n_quads, int32_t* n_grids,
                                 int32_t* irregular_vertices, double* min_scaled_jacobian,
                                 double* mean_scaled_jacobian);
cb_status cb_result_quad_mesh(const cb_result* r, const double** xy, int32_t* n_vertices, const int32_t** quads,
                              const int32_t** quad_block, int32_t* n_quads);
cb_status cb_result_grid(const cb_result* r, int32_t i, int32_t* block, int32_t* patch, int32_t* ni, int32_t* nj,
                         const int32_t** vertices, const double** xy);

/*
 * The quad mesh's figures, those of the mesh contract (from CB_STAGE_MESH on; CB_ERR_USAGE
 * before, like cb_result_mesh_summary): the numbers a solver's user judges the mesh by, the
 * same as the report's mesh keys of these names. Lengths are metric lengths, measured in
 * target sizes like the divisions' targets: a straight piece's length over the target size
 * in its direction at its middle (its length / h where the size is uniform), so 1 is one
 * target size. Every edge counts once.
 * Any out pointer may be NULL; on failure the outs are left unchanged.
 *   min_edge_metric_length: the shortest edge, leaving out what the input itself makes that
 *     short: an edge below 1/20 with both ends on the input, on pieces of it that do not
 *     touch (the two points of a blunt trailing edge, the sides of a narrower gap). At least
 *     0.05 in every mesh returned.
 *   min_vertex_metric_distance: the metric distance of the closest two vertices joined by no
 *     edge, among those within reach of each other (closer in the plane than 1/20 of the
 *     largest target size), leaving out two the input puts that close, likewise. HUGE_VAL
 *     when no two come within reach, the usual case (the report writes null); at least 0.05
 *     otherwise.
 *   max_neighbour_area_ratio: the largest ratio (>= 1) between the areas of two quads that
 *     share an edge, each area divided by the target cell area h1 * h2 at its centre (its
 *     vertices' mean), so a uniform size compares plain areas. At most 10.
 *   max_edge_ratio: the largest over the quads of a quad's longest edge over its shortest,
 *     in metric lengths (>= 1).
 *   edge_metric_length_p05, _p50, _p95: the 5th, 50th and 95th percentiles of the edges'
 *     metric lengths, by nearest rank: of the n lengths sorted ascending, the one at 0-based
 *     index round(p * (n - 1)) (the median of an even count is the upper middle one).
 *   edge_share_near_target: the share of edges, in [0, 1], whose metric length lies in
 *     [1/sqrt(2), sqrt(2)].
 */
cb_status cb_result_mesh_figures(const cb_result* r, double* min_edge_metric_length,
                                 double* min_vertex_metric_distance, double* max_neighbour_area_ratio,
                                 double* max_edge_ratio, double* edge_metric_length_p05,
                                 double* edge_metric_length_p50, double* edge_metric_length_p95,
                                 double* edge_share_near_target);

/*
 * The structured grids as files a structured CFD code reads, NUL-terminated text in the
 * arena (from CB_STAGE_MESH on; CB_ERR_USAGE before):
 *   plot3d: PLOT3D multiblock grid, whole (no iblank), formatted, 2D: the number of grids,
 *     then "ni+1 nj+1" per grid, then per grid all its x then all its y, i fastest. PLOT3D
 *     block g (1-based) is cb_result_grid g - 1.
 *   connectivity: for every side of every grid, its runs of edges, each shared with a run
 *     of another grid's side (grid, side, 1-based index ranges, orientation) or on a
 *     boundary loop (and whether on a feature), a part with a name of its own named after
 *     its number; the format is in docs/connectivity.md.
 */
cb_status cb_result_plot3d(cb_result* r, const char** text, size_t* length);
cb_status cb_result_connectivity(cb_result* r, const char** text, size_t* length);

/*
 * The quad mesh as an SU2 native mesh file (.su2), NUL-terminated text in the arena (from
 * CB_STAGE_MESH on; CB_ERR_USAGE before): "NDIME= 2"; "NELEM= " the quads, in
 * cb_result_quad_mesh order, each a line "9 a b c d q" (VTK_QUAD, its vertices
 * counter-clockwise, its index q); "NPOIN= " the vertices, each a line "x y v" (v its index);
 * "NMARK= " one marker per loop, then per feature: "MARKER_TAG= " its name
 * (cb_geometry_loop_name), "MARKER_ELEMS= " the number of mesh edges along it, then each a
 * line "3 a b" (a line element; a loop's run with the domain on their left). Every index is
 * 0-based. A feature lies inside the domain, quads on both sides: declare its marker
 * internal (or give it no condition) in the solver's configuration.
 */
cb_status cb_result_su2(cb_result* r, const char** text, size_t* length);

#ifdef __cplusplus
}
#endif

#endif /* CROSSBLOCK_H */
