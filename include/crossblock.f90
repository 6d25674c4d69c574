! crossblock.f90 - the Fortran module over the crossblock C API (include/crossblock.h), with
! iso_c_binding only: standard Fortran 2008, no preprocessor, no compiler extension.
!
! Compile it once with the compiler of your code (a .mod file is compiler-specific):
!     gfortran -c crossblock.f90            ! gives crossblock.mod and crossblock.o
! and link your program with crossblock.o, -lcrossblock and the C++ runtime:
!     gfortran app.f90 crossblock.o -lcrossblock -lstdc++ -lm
! (`pkg-config --libs crossblock` after `make install` gives the libraries.)
!
! Two layers, both public:
!
!  1. Raw interfaces, `cb_*`: one bind(C) interface for every function of crossblock.h,
!     same name, same arguments, same 0-based indices, handles as type(c_ptr). The manual
!     is the C header. Two differ in their Fortran name only, because Fortran names ignore
!     case and the C names would clash with the constants CB_VERSION_NUMBER and
!     CB_VERSION_STRING: cb_version_number_c and cb_version_string_c. In the raw layer an
!     out pointer that C allows to be NULL must be given a variable; `const char*` inputs
!     take a NUL-terminated string (trim(s)//c_null_char); cb_decompose's options and
!     cb_geometry_add_loop's corners are type(c_ptr) so that c_null_ptr can be passed.
!     The constants are parameters with the header's names and values (CB_OK, CB_STAGE_*,
!     ...), and type(cb_options) is the C struct, field for field.
!
!  2. Friendly wrappers, `cbf_*`, one per C function, the same name with cbf_ for cb_:
!       - handles are derived types: type(cbf_context), type(cbf_geometry), type(cbf_result);
!         a geometry or result handle remembers its context, so its messages can be found;
!       - strings are ordinary Fortran strings; trailing blanks are removed (trim), so a
!         fixed-length character variable holding a file name or geometry text just works;
!       - arrays are assumed-shape on input and copied into allocatable arrays on output:
!         nothing points into the library's arena once a wrapper returns;
!       - messages, the report, SVG, MSH, VTK, PLOT3D, connectivity, SU2 and geometry text, and
!         the names of loops and features, come back as deferred-length allocatable strings of
!         any length: character(len=:), allocatable;
!       - every wrapper that can fail has a last optional argument `ierr` (default integer):
!         present, it receives the status (CB_OK = 0 on success; the message is then in
!         cbf_context_errmsg(ctx)); absent, a failure writes "crossblock: <call>: <message>"
!         to error_unit and ends the program with `error stop`. (Fortran 2008 allows only a
!         constant stop code, hence the message is written just before it.)
!
! Conventions of the friendly layer
!   - Indices are 1-BASED: loop 1 is the outer loop, feature 1, corner 1 are the first;
!     cbf_geometry_corner gives the corner's loop and vertex 1-based too, and index arrays
!     handed back hold 1-based numbers, 0 where C has -1 for "none" (triangles(3, nt),
!     neighbours(3, nt); edge tags: loop L > 0, feature F as -F, 0 nothing; singularity and
!     field corner numbers, and the triangle and vertex numbers they give). The raw cb_*
!     interfaces keep C's 0-based indices. Text positions are as in C: line and column are
!     1-based, the byte offset is 0-based (-1 when there is none).
!   - The layout is 1-BASED throughout: node, arc and block numbers, the node, arc and
!     block numbers handed back (an arc's from and to, a block's corners(4)), the refs of
!     nodes and arcs (singularity, field corner, separatrix, loop or feature number), and a
!     block's sides 1 to 4: side s runs from corners(s) to corners(mod(s, 4) + 1).
!     cbf_result_block_side hands back the side's arcs(:) as arc numbers and a logical
!     reversed(:) beside it (true where the side runs the arc from `to` to `from`), where C
!     packs both into 2 * arc + reversed. The kinds stay the CB_NODE_* and CB_ARC_* values.
!   - The divisions are 1-based the same way: cbf_result_segment_divisions takes an arc
!     number, cbf_result_block_divisions a block number and gives n_sides(4) for its sides 1
!     to 4 and a logical transition; the status stays a CB_DIVISIONS_* value.
!   - The quad mesh too: cbf_result_quad_mesh gives quads(4, nq) as 1-based vertex numbers
!     (columns of its xy(2, nv)) and quad_block(nq) as block numbers; cbf_result_grid takes
!     a grid number (1 to n_grids, PLOT3D's block number) and gives its block number, its
!     patch number (1 for a grid block, 1 to 6 in a transition block: C's patch + 1), and
!     its points as vertices(ni + 1, nj + 1) and xy(2, ni + 1, nj + 1), where (i, j) is C's
!     point (i - 1, j - 1).
!   - Messages are the C library's: an index out of range is named as C's 0-based index.
!   - Coordinates are real(c_double) arrays of shape (2, n) in Fortran order: xy(1, i) and
!     xy(2, i) are x and y of point i; C's "n x 2 doubles, row-major" is exactly that
!     memory, and an "n x 3" C array of indices is a (3, n) Fortran array. Arrays of points
!     on surfaces with z will be (3, n).
!   - Counts, indices, line and column are default integers; byte sizes are
!     integer(c_size_t); the byte offset is integer(c_int64_t); reals are real(c_double).
!   - Handles are plain values: copying one copies the reference, never the object.
!     cbf_context_reset and cbf_context_destroy invalidate every geometry and result of
!     the context (their handles must not be used again), exactly as in C.
!   - A fixed buffer (cbf_context_create_fixed) is owned by the caller: it needs the TARGET
!     attribute (for c_loc), and must stay alive (SAVE, or a module or main-program
!     variable) and untouched until cbf_context_destroy.
!   - The module exports its own names only: `use, intrinsic :: iso_c_binding` for c_loc,
!     c_sizeof, c_double, c_int64_t, c_size_t and the like.
!   - Callbacks (allocator, progress, metric) are bind(C) procedures with the abstract
!     interfaces cb_alloc_fn, cb_free_fn, cb_progress_fn, cb_metric_fn below; pass them to
!     the friendly wrappers by name, or with c_funloc in type(cb_options).
!
! Example (examples/fortran/decompose.f90 is the complete one):
!     use, intrinsic :: iso_c_binding, only: c_int64_t, c_loc, c_sizeof
!     use crossblock
!     integer(c_int64_t), target, save :: buffer(131072)   ! 1 MiB: every byte the library uses
!     type(cbf_context) :: ctx;  type(cbf_geometry) :: g;  type(cbf_result) :: r
!     integer :: ierr, nloops
!     call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer))
!     call cbf_geometry_load(ctx, "examples/geometries/disk.cbg", g, ierr)
!     if (ierr /= CB_OK) stop 2                              ! cbf_context_errmsg(ctx) says why
!     call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY)
!     call cbf_geometry_counts(g, loops=nloops)
!     print '(a)', cbf_result_report(r)
!     call cbf_context_destroy(ctx)
!
! tests/fortran/check_bindings.sh (run by `make test`) fails when a function or constant of
! crossblock.h has no counterpart here (by bind(C) name, with as many arguments), or when
! type(cb_options) differs from the C struct: keep this file in step with the header.
module crossblock
  use, intrinsic :: iso_c_binding, only: c_associated, c_char, c_double, c_f_pointer, c_funloc, &
                                         c_funptr, c_int32_t, c_int64_t, c_loc, c_null_char, &
                                         c_null_funptr, c_null_ptr, c_ptr, c_size_t, c_sizeof
  use, intrinsic :: iso_fortran_env, only: error_unit
  implicit none
  private

  ! ------------------------------------------------------------------------- constants --

  public :: CB_VERSION_MAJOR, CB_VERSION_MINOR, CB_VERSION_PATCH, CB_VERSION_NUMBER, &
            CB_VERSION_STRING
  public :: CB_OK, CB_ERR_USAGE, CB_ERR_PARSE, CB_ERR_GEOMETRY, CB_ERR_NOMEM, CB_ERR_LIMIT, &
            CB_ERR_IO, CB_ERR_NOT_IMPLEMENTED, CB_ERR_STAGE, CB_ERR_CANCELLED, CB_ERR_INTERNAL
  public :: CB_MAX_LINE_LENGTH, CB_MAX_INPUT_VERTICES, CB_MAX_METRIC_SAMPLES
  public :: CB_STAGE_GEOMETRY, CB_STAGE_TRIANGULATE, CB_STAGE_FIELD, CB_STAGE_LAYOUT, &
            CB_STAGE_DIVISIONS, CB_STAGE_MESH
  public :: CB_CONTEXT_OVERHEAD
  public :: CB_FORMAT_AUTO, CB_FORMAT_CBG, CB_FORMAT_POLY, CB_FORMAT_OBJ, CB_FORMAT_OFF, CB_FORMAT_PLY, &
            CB_FORMAT_STL, CB_FORMAT_MSH
  public :: CB_NODE_SINGULARITY, CB_NODE_CORNER, CB_NODE_LANDING, CB_NODE_T_JUNCTION
  public :: CB_ARC_BOUNDARY, CB_ARC_FEATURE, CB_ARC_INTERIOR
  public :: CB_DIVISIONS_OPTIMAL, CB_DIVISIONS_FEASIBLE

  ! The version of this module's header (cb_version_number_c() is the library's).
  integer(c_int32_t), parameter :: CB_VERSION_MAJOR = 0
  integer(c_int32_t), parameter :: CB_VERSION_MINOR = 1
  integer(c_int32_t), parameter :: CB_VERSION_PATCH = 0
  ! major * 10000 + minor * 100 + patch
  integer(c_int32_t), parameter :: CB_VERSION_NUMBER = &
      CB_VERSION_MAJOR * 10000 + CB_VERSION_MINOR * 100 + CB_VERSION_PATCH
  character(len=*), parameter :: CB_VERSION_STRING = "0.1.0"

  ! Status codes (appended, never renumbered); cb_status is integer(c_int32_t).
  integer(c_int32_t), parameter :: CB_OK = 0
  integer(c_int32_t), parameter :: CB_ERR_USAGE = 1           ! NULL handle, index out of range, bad option
  integer(c_int32_t), parameter :: CB_ERR_PARSE = 2           ! input text not well formed
  integer(c_int32_t), parameter :: CB_ERR_GEOMETRY = 3        ! well formed, but not a valid domain
  integer(c_int32_t), parameter :: CB_ERR_NOMEM = 4           ! the arena could not grow
  integer(c_int32_t), parameter :: CB_ERR_LIMIT = 5           ! a CB_MAX_* limit or a budget exceeded
  integer(c_int32_t), parameter :: CB_ERR_IO = 6              ! a file could not be read
  integer(c_int32_t), parameter :: CB_ERR_NOT_IMPLEMENTED = 7 ! stage or format does not exist yet
  integer(c_int32_t), parameter :: CB_ERR_STAGE = 8           ! a pipeline stage failed on valid input
  integer(c_int32_t), parameter :: CB_ERR_CANCELLED = 9       ! the progress callback asked to stop
  integer(c_int32_t), parameter :: CB_ERR_INTERNAL = 10       ! a bug in crossblock

  ! Limits: input beyond these is refused with CB_ERR_LIMIT.
  integer(c_int32_t), parameter :: CB_MAX_LINE_LENGTH = 4096
  integer(c_int32_t), parameter :: CB_MAX_INPUT_VERTICES = 4000000
  integer(c_int32_t), parameter :: CB_MAX_METRIC_SAMPLES = 1000000

  ! Pipeline stages, in order; cb_options%until names the last one to run.
  integer(c_int32_t), parameter :: CB_STAGE_GEOMETRY = 0
  integer(c_int32_t), parameter :: CB_STAGE_TRIANGULATE = 1
  integer(c_int32_t), parameter :: CB_STAGE_FIELD = 2
  integer(c_int32_t), parameter :: CB_STAGE_LAYOUT = 3
  integer(c_int32_t), parameter :: CB_STAGE_DIVISIONS = 4
  integer(c_int32_t), parameter :: CB_STAGE_MESH = 5

  ! Bytes of a fixed buffer the context itself may take (the rest is arena).
  integer(c_size_t), parameter :: CB_CONTEXT_OVERHEAD = 2048

  ! Input formats.
  integer(c_int32_t), parameter :: CB_FORMAT_AUTO = 0 ! by the name's extension
  integer(c_int32_t), parameter :: CB_FORMAT_CBG = 1  ! crossblock format v1
  integer(c_int32_t), parameter :: CB_FORMAT_POLY = 2 ! Triangle's .poly
  integer(c_int32_t), parameter :: CB_FORMAT_OBJ = 3  ! triangulated surfaces: Wavefront OBJ
  integer(c_int32_t), parameter :: CB_FORMAT_OFF = 4  ! Object File Format
  integer(c_int32_t), parameter :: CB_FORMAT_PLY = 5  ! PLY, ASCII or binary
  integer(c_int32_t), parameter :: CB_FORMAT_STL = 6  ! STL, ASCII or binary
  integer(c_int32_t), parameter :: CB_FORMAT_MSH = 7  ! Gmsh MSH 2.2 or 4.1

  ! What a layout node is (cbf_result_layout_node); its ref is, 1-based:
  integer(c_int32_t), parameter :: CB_NODE_SINGULARITY = 0 ! a singular point: its singularity number
  integer(c_int32_t), parameter :: CB_NODE_CORNER = 1      ! a field corner: its field corner number
  integer(c_int32_t), parameter :: CB_NODE_LANDING = 2     ! a separatrix's end on a loop or feature: that separatrix
  integer(c_int32_t), parameter :: CB_NODE_T_JUNCTION = 3  ! a separatrix's end on another: the one that stopped

  ! What a layout arc lies on (cbf_result_layout_arc); its ref is, 1-based:
  integer(c_int32_t), parameter :: CB_ARC_BOUNDARY = 0     ! a piece of loop ref, the domain on its left
  integer(c_int32_t), parameter :: CB_ARC_FEATURE = 1      ! a piece of feature ref
  integer(c_int32_t), parameter :: CB_ARC_INTERIOR = 2     ! a piece of separatrix ref

  ! How the division search ended (cbf_result_divisions_summary).
  integer(c_int32_t), parameter :: CB_DIVISIONS_OPTIMAL = 0   ! proved optimal: objective == bound
  integer(c_int32_t), parameter :: CB_DIVISIONS_FEASIBLE = 1  ! a limit ended the search: the best found

  ! ------------------------------------------------------------------------- cb_options --

  ! struct cb_options, field for field. Fill it with cbf_options_init (or the raw
  ! cb_options_init(o, c_sizeof(o))) before changing fields: the default struct_size = 0
  ! makes cb_decompose refuse an uninitialised struct with CB_ERR_USAGE.
  public :: cb_options
  type, bind(C) :: cb_options
    integer(c_size_t) :: struct_size = 0          ! c_sizeof(options), set by cb_options_init
    integer(c_int32_t) :: until = 0               ! last stage to run; default CB_STAGE_MESH
    integer(c_int32_t) :: smooth_iterations = 0   ! cross-field smoothing sweeps; default 3
    real(c_double) :: size = 0                    ! > 0 overrides the geometry's target size
    real(c_double) :: w1 = 0                      ! >= 0 overrides w1 of Eq. 14; default -1
    real(c_double) :: w2 = 0                      ! >= 0 overrides w2 of Eq. 14; default -1
    real(c_double) :: min_angle_deg = 0           ! triangulation quality bound; default 28
    integer(c_int64_t) :: max_vertices = 0        ! triangulation vertex budget
    type(c_funptr) :: progress = c_null_funptr    ! c_funloc of a cb_progress_fn, or null
    type(c_ptr) :: progress_user = c_null_ptr     ! passed to progress
    integer(c_int64_t) :: max_division_nodes = 0  ! branch-and-bound node limit of the division search; default 200000
    real(c_double) :: max_division_seconds = 0    ! > 0: wall-clock limit of that search; default 0, none
    integer(c_int32_t) :: mesh_smoothing_sweeps = 0 ! >= 0: at most this many quad mesh smoothing sweeps; default 20
  end type cb_options

  ! ------------------------------------------------------------------------- callbacks --

  public :: cb_alloc_fn, cb_free_fn, cb_progress_fn, cb_metric_fn
  abstract interface
    ! Return size bytes aligned to align (a power of two), or c_null_ptr.
    function cb_alloc_fn(user, size, align) bind(C) result(ptr)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: user
      integer(c_size_t), value :: size, align
      type(c_ptr) :: ptr
    end function cb_alloc_fn
    ! Give back a block from cb_alloc_fn; size is the size it was asked for.
    subroutine cb_free_fn(user, ptr, size) bind(C)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: user, ptr
      integer(c_size_t), value :: size
    end subroutine cb_free_fn
    ! fraction in [0, 1] of stage (CB_STAGE_*); return 0 to go on, nonzero to cancel.
    function cb_progress_fn(user, stage, fraction) bind(C) result(stop_now)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: user
      integer(c_int32_t), value :: stage
      real(c_double), value :: fraction
      integer(c_int32_t) :: stop_now
    end function cb_progress_fn
    ! At (x, y, z) give the target sizes h1, h2 (> 0) and h1's direction in degrees;
    ! return 0, or nonzero to fail the stage that asked.
    function cb_metric_fn(user, x, y, z, h1, h2, angle_deg) bind(C) result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: user
      real(c_double), value :: x, y, z
      real(c_double), intent(out) :: h1, h2, angle_deg
      integer(c_int32_t) :: status
    end function cb_metric_fn
  end interface

  ! ------------------------------------------------------------------ raw C interfaces --
  ! One per function of crossblock.h, in its order. Handles are type(c_ptr), passed by
  ! value; out pointers (cb_context** out, const double** xy, size_t* length, ...) are
  ! by-reference arguments; results are cb_status = integer(c_int32_t). Out arguments are
  ! intent(inout), not intent(out): the library writes them on success and may leave them
  ! as they were on failure, and intent(out) would let the compiler forget what they held.

  public :: cb_version_number_c, cb_version_string_c, cb_status_string
  public :: cb_context_create, cb_context_create_fixed, cb_context_destroy, cb_context_reset, &
            cb_context_set_memory_limit, cb_context_memory, cb_context_errmsg, &
            cb_context_error_location
  public :: cb_options_init
  public :: cb_geometry_parse, cb_geometry_load, cb_geometry_create, cb_geometry_add_loop, &
            cb_geometry_add_feature, cb_geometry_add_metric, cb_geometry_set_size, &
            cb_geometry_set_weights, cb_geometry_set_metric_fn, cb_geometry_validate, &
            cb_geometry_counts, cb_geometry_loop, cb_geometry_feature, cb_geometry_corner, &
            cb_geometry_measures, cb_geometry_write
  public :: cb_geometry_set_loop_name, cb_geometry_set_feature_name, cb_geometry_loop_name, &
            cb_geometry_feature_name, cb_geometry_add_grade, cb_geometry_add_layer
  public :: cb_context_set_surface_options, cb_geometry_from_triangles, cb_geometry_is_surface, &
            cb_geometry_surface_summary, cb_geometry_surface_mesh, cb_geometry_surface_loop, &
            cb_geometry_surface_feature, cb_geometry_surface_corner, cb_geometry_surface_curvature, &
            cb_geometry_surface_origin
  public :: cb_decompose, cb_result_stage, cb_result_geometry, cb_result_report, cb_result_svg, &
            cb_result_msh, cb_result_vtk, cb_result_triangles, cb_result_triangle_adjacency
  public :: cb_result_field_counts, cb_result_singularity, cb_result_field_corner, cb_result_crosses
  public :: cb_result_layout_counts, cb_result_layout_node, cb_result_layout_arc, cb_result_block, &
            cb_result_block_side
  public :: cb_result_divisions_summary, cb_result_segment_divisions, cb_result_block_divisions
  public :: cb_result_mesh_summary, cb_result_quad_mesh, cb_result_grid, cb_result_plot3d, &
            cb_result_connectivity, cb_result_mesh_figures, cb_result_su2

  interface
    ! --- version, status
    function cb_version_number_c() bind(C, name="cb_version_number") result(version)
      import :: c_int32_t
      integer(c_int32_t) :: version
    end function cb_version_number_c
    ! Static NUL-terminated text.
    function cb_version_string_c() bind(C, name="cb_version_string") result(text)
      import :: c_ptr
      type(c_ptr) :: text
    end function cb_version_string_c
    ! Static NUL-terminated text, never NULL.
    function cb_status_string(code) bind(C, name="cb_status_string") result(text)
      import :: c_ptr, c_int32_t
      integer(c_int32_t), value :: code
      type(c_ptr) :: text
    end function cb_status_string

    ! --- context
    function cb_context_create(alloc, free_fn, user, out) bind(C, name="cb_context_create") &
        result(status)
      import :: c_funptr, c_ptr, c_int32_t
      type(c_funptr), value :: alloc, free_fn
      type(c_ptr), value :: user
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_context_create
    function cb_context_create_fixed(buffer, size, out) bind(C, name="cb_context_create_fixed") &
        result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: buffer
      integer(c_size_t), value :: size
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_context_create_fixed
    subroutine cb_context_destroy(ctx) bind(C, name="cb_context_destroy")
      import :: c_ptr
      type(c_ptr), value :: ctx
    end subroutine cb_context_destroy
    function cb_context_reset(ctx) bind(C, name="cb_context_reset") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: ctx
      integer(c_int32_t) :: status
    end function cb_context_reset
    function cb_context_set_memory_limit(ctx, max_bytes) bind(C, name="cb_context_set_memory_limit") &
        result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: ctx
      integer(c_size_t), value :: max_bytes
      integer(c_int32_t) :: status
    end function cb_context_set_memory_limit
    function cb_context_memory(ctx, used, peak, reserved, failed_request) &
        bind(C, name="cb_context_memory") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: ctx
      integer(c_size_t), intent(inout) :: used, peak, reserved, failed_request
      integer(c_int32_t) :: status
    end function cb_context_memory
    ! NUL-terminated text in the context, valid until its next call that can fail.
    function cb_context_errmsg(ctx) bind(C, name="cb_context_errmsg") result(text)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: text
    end function cb_context_errmsg
    function cb_context_error_location(ctx, line, column, offset) &
        bind(C, name="cb_context_error_location") result(status)
      import :: c_ptr, c_int32_t, c_int64_t
      type(c_ptr), value :: ctx
      integer(c_int32_t), intent(inout) :: line, column
      integer(c_int64_t), intent(inout) :: offset
      integer(c_int32_t) :: status
    end function cb_context_error_location

    ! --- options
    function cb_options_init(options, struct_size) bind(C, name="cb_options_init") result(status)
      import :: cb_options, c_size_t, c_int32_t
      type(cb_options), intent(inout) :: options
      integer(c_size_t), value :: struct_size
      integer(c_int32_t) :: status
    end function cb_options_init

    ! --- geometry
    ! text: length characters (no NUL needed); name: NUL-terminated.
    function cb_geometry_parse(ctx, text, length, name, format, out) bind(C, name="cb_geometry_parse") &
        result(status)
      import :: c_ptr, c_char, c_size_t, c_int32_t
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: text(*)
      integer(c_size_t), value :: length
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t), value :: format
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_geometry_parse
    ! path: NUL-terminated.
    function cb_geometry_load(ctx, path, out) bind(C, name="cb_geometry_load") result(status)
      import :: c_ptr, c_char, c_int32_t
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_geometry_load
    function cb_geometry_create(ctx, out) bind(C, name="cb_geometry_create") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: ctx
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_geometry_create
    ! xy: 2 * n doubles (a (2, n) array); corners: c_null_ptr or c_loc of n integer(c_int32_t).
    function cb_geometry_add_loop(g, xy, n, corners) bind(C, name="cb_geometry_add_loop") &
        result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), intent(in) :: xy(*)
      integer(c_int32_t), value :: n
      type(c_ptr), value :: corners
      integer(c_int32_t) :: status
    end function cb_geometry_add_loop
    function cb_geometry_add_feature(g, xy, n) bind(C, name="cb_geometry_add_feature") &
        result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), intent(in) :: xy(*)
      integer(c_int32_t), value :: n
      integer(c_int32_t) :: status
    end function cb_geometry_add_feature
    function cb_geometry_add_metric(g, x, y, h1, h2, angle_deg) bind(C, name="cb_geometry_add_metric") &
        result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), value :: x, y, h1, h2, angle_deg
      integer(c_int32_t) :: status
    end function cb_geometry_add_metric
    ! name NUL-terminated.
    function cb_geometry_add_grade(g, name, h, rate) bind(C, name="cb_geometry_add_grade") &
        result(status)
      import :: c_ptr, c_char, c_double, c_int32_t
      type(c_ptr), value :: g
      character(kind=c_char), intent(in) :: name(*)
      real(c_double), value :: h, rate
      integer(c_int32_t) :: status
    end function cb_geometry_add_grade
    ! name NUL-terminated.
    function cb_geometry_add_layer(g, name, h1, rate, thickness) bind(C, name="cb_geometry_add_layer") &
        result(status)
      import :: c_ptr, c_char, c_double, c_int32_t
      type(c_ptr), value :: g
      character(kind=c_char), intent(in) :: name(*)
      real(c_double), value :: h1, rate, thickness
      integer(c_int32_t) :: status
    end function cb_geometry_add_layer
    function cb_geometry_set_size(g, size) bind(C, name="cb_geometry_set_size") result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), value :: size
      integer(c_int32_t) :: status
    end function cb_geometry_set_size
    function cb_geometry_set_weights(g, w1, w2) bind(C, name="cb_geometry_set_weights") result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), value :: w1, w2
      integer(c_int32_t) :: status
    end function cb_geometry_set_weights
    ! fn: c_funloc of a cb_metric_fn, or c_null_funptr.
    function cb_geometry_set_metric_fn(g, fn, user) bind(C, name="cb_geometry_set_metric_fn") &
        result(status)
      import :: c_ptr, c_funptr, c_int32_t
      type(c_ptr), value :: g
      type(c_funptr), value :: fn
      type(c_ptr), value :: user
      integer(c_int32_t) :: status
    end function cb_geometry_set_metric_fn
    ! loop and feature are 0-based; name NUL-terminated.
    function cb_geometry_set_loop_name(g, loop, name) bind(C, name="cb_geometry_set_loop_name") &
        result(status)
      import :: c_ptr, c_char, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: loop
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: status
    end function cb_geometry_set_loop_name
    function cb_geometry_set_feature_name(g, feature, name) bind(C, name="cb_geometry_set_feature_name") &
        result(status)
      import :: c_ptr, c_char, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: feature
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: status
    end function cb_geometry_set_feature_name
    function cb_geometry_validate(g) bind(C, name="cb_geometry_validate") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t) :: status
    end function cb_geometry_validate
    function cb_geometry_counts(g, loops, features, corners, metric_samples) &
        bind(C, name="cb_geometry_counts") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), intent(inout) :: loops, features, corners, metric_samples
      integer(c_int32_t) :: status
    end function cb_geometry_counts
    ! loop is 0-based; xy points to n x 2 doubles in the arena (c_f_pointer it to (2, n)).
    function cb_geometry_loop(g, loop, xy, n) bind(C, name="cb_geometry_loop") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: loop
      type(c_ptr), intent(inout) :: xy
      integer(c_int32_t), intent(inout) :: n
      integer(c_int32_t) :: status
    end function cb_geometry_loop
    function cb_geometry_feature(g, feature, xy, n) bind(C, name="cb_geometry_feature") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: feature
      type(c_ptr), intent(inout) :: xy
      integer(c_int32_t), intent(inout) :: n
      integer(c_int32_t) :: status
    end function cb_geometry_feature
    ! corner, loop and vertex are 0-based.
    function cb_geometry_corner(g, corner, loop, vertex, angle_deg, n_c) &
        bind(C, name="cb_geometry_corner") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: g
      integer(c_int32_t), value :: corner
      integer(c_int32_t), intent(inout) :: loop, vertex
      real(c_double), intent(inout) :: angle_deg
      integer(c_int32_t), intent(inout) :: n_c
      integer(c_int32_t) :: status
    end function cb_geometry_corner
    function cb_geometry_measures(g, area, target_size) bind(C, name="cb_geometry_measures") &
        result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: g
      real(c_double), intent(inout) :: area, target_size
      integer(c_int32_t) :: status
    end function cb_geometry_measures
    function cb_geometry_write(g, text, length) bind(C, name="cb_geometry_write") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: g
      type(c_ptr), intent(inout) :: text
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_geometry_write
    ! loop and feature are 0-based; name points to NUL-terminated text in the arena.
    function cb_geometry_loop_name(g, loop, name) bind(C, name="cb_geometry_loop_name") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: loop
      type(c_ptr), intent(inout) :: name
      integer(c_int32_t) :: status
    end function cb_geometry_loop_name
    function cb_geometry_feature_name(g, feature, name) bind(C, name="cb_geometry_feature_name") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: feature
      type(c_ptr), intent(inout) :: name
      integer(c_int32_t) :: status
    end function cb_geometry_feature_name

    ! --- surfaces
    function cb_context_set_surface_options(ctx, weld_tolerance, feature_angle_deg) &
        bind(C, name="cb_context_set_surface_options") result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: ctx
      real(c_double), value :: weld_tolerance, feature_angle_deg
      integer(c_int32_t) :: status
    end function cb_context_set_surface_options
    ! xyz: 3 * n_vertices doubles (a (3, n) array); triangles: 3 * n_triangles 0-based indices.
    function cb_geometry_from_triangles(ctx, xyz, n_vertices, triangles, n_triangles, out) &
        bind(C, name="cb_geometry_from_triangles") result(status)
      import :: c_ptr, c_double, c_int32_t
      type(c_ptr), value :: ctx
      real(c_double), intent(in) :: xyz(*)
      integer(c_int32_t), value :: n_vertices
      integer(c_int32_t), intent(in) :: triangles(*)
      integer(c_int32_t), value :: n_triangles
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_geometry_from_triangles
    function cb_geometry_is_surface(g, is_surface) bind(C, name="cb_geometry_is_surface") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), intent(inout) :: is_surface
      integer(c_int32_t) :: status
    end function cb_geometry_is_surface
    function cb_geometry_surface_summary(g, n_vertices, n_triangles, euler_characteristic, input_faces, &
        welded_vertices, total_gaussian_curvature, total_boundary_turning) &
        bind(C, name="cb_geometry_surface_summary") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: g
      integer(c_int32_t), intent(inout) :: n_vertices, n_triangles, euler_characteristic, input_faces, &
                                           welded_vertices
      real(c_double), intent(inout) :: total_gaussian_curvature, total_boundary_turning
      integer(c_int32_t) :: status
    end function cb_geometry_surface_summary
    ! Views into the arena: xyz 3 x n_vertices doubles; the others 3 x n_triangles int32_t.
    function cb_geometry_surface_mesh(g, xyz, triangles, neighbours, edge_tags) &
        bind(C, name="cb_geometry_surface_mesh") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      type(c_ptr), intent(inout) :: xyz, triangles, neighbours, edge_tags
      integer(c_int32_t) :: status
    end function cb_geometry_surface_mesh
    function cb_geometry_surface_loop(g, loop, vertices, n) bind(C, name="cb_geometry_surface_loop") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: loop
      type(c_ptr), intent(inout) :: vertices
      integer(c_int32_t), intent(inout) :: n
      integer(c_int32_t) :: status
    end function cb_geometry_surface_loop
    function cb_geometry_surface_feature(g, feature, vertices, n, closed) &
        bind(C, name="cb_geometry_surface_feature") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      integer(c_int32_t), value :: feature
      type(c_ptr), intent(inout) :: vertices
      integer(c_int32_t), intent(inout) :: n, closed
      integer(c_int32_t) :: status
    end function cb_geometry_surface_feature
    function cb_geometry_surface_corner(g, corner, vertex, from, to, angle_deg, n_c) &
        bind(C, name="cb_geometry_surface_corner") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: g
      integer(c_int32_t), value :: corner
      integer(c_int32_t), intent(inout) :: vertex, from, to
      real(c_double), intent(inout) :: angle_deg
      integer(c_int32_t), intent(inout) :: n_c
      integer(c_int32_t) :: status
    end function cb_geometry_surface_corner
    function cb_geometry_surface_curvature(g, angle_defect) bind(C, name="cb_geometry_surface_curvature") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      type(c_ptr), intent(inout) :: angle_defect
      integer(c_int32_t) :: status
    end function cb_geometry_surface_curvature
    function cb_geometry_surface_origin(g, input_point, input_triangle) &
        bind(C, name="cb_geometry_surface_origin") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: g
      type(c_ptr), intent(inout) :: input_point, input_triangle
      integer(c_int32_t) :: status
    end function cb_geometry_surface_origin

    ! --- results
    ! options: c_loc of a type(cb_options) filled by cb_options_init, or c_null_ptr.
    function cb_decompose(ctx, g, options, out) bind(C, name="cb_decompose") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: ctx, g, options
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: status
    end function cb_decompose
    function cb_result_stage(r, stage) bind(C, name="cb_result_stage") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), intent(inout) :: stage
      integer(c_int32_t) :: status
    end function cb_result_stage
    function cb_result_geometry(r, g) bind(C, name="cb_result_geometry") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: g
      integer(c_int32_t) :: status
    end function cb_result_geometry
    function cb_result_report(r, json, length) bind(C, name="cb_result_report") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: json
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_report
    function cb_result_svg(r, svg, length) bind(C, name="cb_result_svg") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: svg
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_svg
    function cb_result_msh(r, msh, length) bind(C, name="cb_result_msh") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: msh
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_msh
    function cb_result_vtk(r, vtk, length) bind(C, name="cb_result_vtk") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: vtk
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_vtk
    ! xy: n_vertices x 2 doubles; triangles: n_triangles x 3 0-based vertex indices
    ! (c_f_pointer them to (2, n_vertices) and (3, n_triangles)).
    function cb_result_triangles(r, xy, n_vertices, triangles, n_triangles) &
        bind(C, name="cb_result_triangles") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: xy
      integer(c_int32_t), intent(inout) :: n_vertices
      type(c_ptr), intent(inout) :: triangles
      integer(c_int32_t), intent(inout) :: n_triangles
      integer(c_int32_t) :: status
    end function cb_result_triangles
    ! Both n_triangles x 3 int32_t (n_triangles from cb_result_triangles); 0-based, -1 none.
    function cb_result_triangle_adjacency(r, neighbours, edge_tags) &
        bind(C, name="cb_result_triangle_adjacency") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: neighbours, edge_tags
      integer(c_int32_t) :: status
    end function cb_result_triangle_adjacency
    ! The cross-field (from CB_STAGE_FIELD on).
    function cb_result_field_counts(r, singularities, corners, euler_characteristic) &
        bind(C, name="cb_result_field_counts") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), intent(inout) :: singularities, corners, euler_characteristic
      integer(c_int32_t) :: status
    end function cb_result_field_counts
    ! i and triangle are 0-based.
    function cb_result_singularity(r, i, k, x, y, z, triangle) bind(C, name="cb_result_singularity") &
        result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: k
      real(c_double), intent(inout) :: x, y, z
      integer(c_int32_t), intent(inout) :: triangle
      integer(c_int32_t) :: status
    end function cb_result_singularity
    ! i and vertex are 0-based.
    function cb_result_field_corner(r, i, vertex, angle_deg, n_c) bind(C, name="cb_result_field_corner") &
        result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: vertex
      real(c_double), intent(inout) :: angle_deg
      integer(c_int32_t), intent(inout) :: n_c
      integer(c_int32_t) :: status
    end function cb_result_field_corner
    ! theta: n_vertices doubles; frames: n_vertices x 9 doubles (c_f_pointer to (3, 3, n_vertices)).
    function cb_result_crosses(r, theta, frames, n_vertices) bind(C, name="cb_result_crosses") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: theta, frames
      integer(c_int32_t), intent(inout) :: n_vertices
      integer(c_int32_t) :: status
    end function cb_result_crosses
    ! The block layout (from CB_STAGE_LAYOUT on).
    function cb_result_layout_counts(r, nodes, arcs, blocks, separatrices, t_junctions) &
        bind(C, name="cb_result_layout_counts") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), intent(inout) :: nodes, arcs, blocks, separatrices, t_junctions
      integer(c_int32_t) :: status
    end function cb_result_layout_counts
    ! i and ref are 0-based.
    function cb_result_layout_node(r, i, kind, x, y, z, ref) bind(C, name="cb_result_layout_node") &
        result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: kind
      real(c_double), intent(inout) :: x, y, z
      integer(c_int32_t), intent(inout) :: ref
      integer(c_int32_t) :: status
    end function cb_result_layout_node
    ! i, ref, from and to are 0-based; xy points to n_points x 2 doubles (c_f_pointer to (2, n_points)).
    function cb_result_layout_arc(r, i, kind, ref, from, to, xy, n_points) bind(C, name="cb_result_layout_arc") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: kind, ref, from, to
      type(c_ptr), intent(inout) :: xy
      integer(c_int32_t), intent(inout) :: n_points
      integer(c_int32_t) :: status
    end function cb_result_layout_arc
    ! i and the corners (node indices) are 0-based.
    function cb_result_block(r, i, corners, area) bind(C, name="cb_result_block") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: corners(4)
      real(c_double), intent(inout) :: area
      integer(c_int32_t) :: status
    end function cb_result_block
    ! block and side (0..3) are 0-based; arcs points to n_arcs int32_t, each 2 * arc + reversed.
    function cb_result_block_side(r, block, side, arcs, n_arcs) bind(C, name="cb_result_block_side") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), value :: block, side
      type(c_ptr), intent(inout) :: arcs
      integer(c_int32_t), intent(inout) :: n_arcs
      integer(c_int32_t) :: status
    end function cb_result_block_side
    ! The division numbers (from CB_STAGE_DIVISIONS on); status is a CB_DIVISIONS_* value.
    function cb_result_divisions_summary(r, status, objective, bound, nodes, transition_blocks, zero_segments) &
        bind(C, name="cb_result_divisions_summary") result(result_status)
      import :: c_ptr, c_int32_t, c_int64_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), intent(inout) :: status
      real(c_double), intent(inout) :: objective, bound
      integer(c_int64_t), intent(inout) :: nodes
      integer(c_int32_t), intent(inout) :: transition_blocks, zero_segments
      integer(c_int32_t) :: result_status
    end function cb_result_divisions_summary
    ! arc is 0-based (segment i is arc i).
    function cb_result_segment_divisions(r, arc, target, rounded, n) bind(C, name="cb_result_segment_divisions") &
        result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), value :: arc
      real(c_double), intent(inout) :: target
      integer(c_int32_t), intent(inout) :: rounded, n
      integer(c_int32_t) :: status
    end function cb_result_segment_divisions
    ! block is 0-based; n_sides(s + 1) is C's n_sides[s], side s of cb_result_block_side.
    function cb_result_block_divisions(r, block, n_sides, transition) bind(C, name="cb_result_block_divisions") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), value :: block
      integer(c_int32_t), intent(inout) :: n_sides(4)
      integer(c_int32_t), intent(inout) :: transition
      integer(c_int32_t) :: status
    end function cb_result_block_divisions
    ! The quad mesh (from CB_STAGE_MESH on).
    function cb_result_mesh_summary(r, n_vertices, n_quads, n_grids, irregular_vertices, min_scaled_jacobian, &
                                    mean_scaled_jacobian) bind(C, name="cb_result_mesh_summary") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      integer(c_int32_t), intent(inout) :: n_vertices, n_quads, n_grids, irregular_vertices
      real(c_double), intent(inout) :: min_scaled_jacobian, mean_scaled_jacobian
      integer(c_int32_t) :: status
    end function cb_result_mesh_summary
    ! The mesh contract's figures, metric lengths (1 = one target size); min_vertex_metric_distance
    ! is C's HUGE_VAL (+Infinity) when no two vertices joined by no edge come within reach.
    function cb_result_mesh_figures(r, min_edge_metric_length, min_vertex_metric_distance, max_neighbour_area_ratio, &
                                    max_edge_ratio, edge_metric_length_p05, edge_metric_length_p50, &
                                    edge_metric_length_p95, edge_share_near_target) &
        bind(C, name="cb_result_mesh_figures") result(status)
      import :: c_ptr, c_int32_t, c_double
      type(c_ptr), value :: r
      real(c_double), intent(inout) :: min_edge_metric_length, min_vertex_metric_distance, max_neighbour_area_ratio, &
                                       max_edge_ratio, edge_metric_length_p05, edge_metric_length_p50, &
                                       edge_metric_length_p95, edge_share_near_target
      integer(c_int32_t) :: status
    end function cb_result_mesh_figures
    ! xy: n_vertices x 2 doubles; quads: n_quads x 4 0-based vertex indices; quad_block: n_quads
    ! 0-based block indices (c_f_pointer them to (2, n_vertices), (4, n_quads) and (n_quads)).
    function cb_result_quad_mesh(r, xy, n_vertices, quads, quad_block, n_quads) bind(C, name="cb_result_quad_mesh") &
        result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: xy
      integer(c_int32_t), intent(inout) :: n_vertices
      type(c_ptr), intent(inout) :: quads, quad_block
      integer(c_int32_t), intent(inout) :: n_quads
      integer(c_int32_t) :: status
    end function cb_result_quad_mesh
    ! i, block and patch are 0-based; vertices: (ni + 1) * (nj + 1) 0-based vertex indices and
    ! xy twice as many doubles, point (i, j) at j * (ni + 1) + i (c_f_pointer them to
    ! (ni + 1, nj + 1) and (2, ni + 1, nj + 1)).
    function cb_result_grid(r, i, block, patch, ni, nj, vertices, xy) bind(C, name="cb_result_grid") result(status)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: r
      integer(c_int32_t), value :: i
      integer(c_int32_t), intent(inout) :: block, patch, ni, nj
      type(c_ptr), intent(inout) :: vertices, xy
      integer(c_int32_t) :: status
    end function cb_result_grid
    function cb_result_plot3d(r, text, length) bind(C, name="cb_result_plot3d") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: text
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_plot3d
    function cb_result_connectivity(r, text, length) bind(C, name="cb_result_connectivity") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: text
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_connectivity
    function cb_result_su2(r, text, length) bind(C, name="cb_result_su2") result(status)
      import :: c_ptr, c_size_t, c_int32_t
      type(c_ptr), value :: r
      type(c_ptr), intent(inout) :: text
      integer(c_size_t), intent(inout) :: length
      integer(c_int32_t) :: status
    end function cb_result_su2
  end interface

  ! The C library's strlen, to read NUL-terminated messages of any length.
  interface
    function c_strlen(text) bind(C, name="strlen") result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: text
      integer(c_size_t) :: n
    end function c_strlen
  end interface

  ! How copy_indices turns C indices into Fortran numbers.
  integer, parameter :: index_plain = 1, index_or_none = 2, index_edge_tag = 3

  ! ------------------------------------------------------------------ friendly layer --

  ! Handles. ctx is kept in geometry and result handles so that their errors can be read.
  public :: cbf_context, cbf_geometry, cbf_result
  type :: cbf_context
    type(c_ptr) :: ptr = c_null_ptr
  end type cbf_context
  type :: cbf_geometry
    type(c_ptr) :: ptr = c_null_ptr
    type(c_ptr) :: ctx = c_null_ptr
  end type cbf_geometry
  type :: cbf_result
    type(c_ptr) :: ptr = c_null_ptr
    type(c_ptr) :: ctx = c_null_ptr
  end type cbf_result

  public :: cbf_version_number, cbf_version_string, cbf_status_string
  public :: cbf_context_create, cbf_context_create_fixed, cbf_context_destroy, cbf_context_reset, &
            cbf_context_set_memory_limit, cbf_context_memory, cbf_context_errmsg, &
            cbf_context_error_location
  public :: cbf_options_init
  public :: cbf_geometry_parse, cbf_geometry_load, cbf_geometry_create, cbf_geometry_add_loop, &
            cbf_geometry_add_feature, cbf_geometry_add_metric, cbf_geometry_set_size, &
            cbf_geometry_set_weights, cbf_geometry_set_metric_fn, cbf_geometry_validate, &
            cbf_geometry_counts, cbf_geometry_loop, cbf_geometry_feature, cbf_geometry_corner, &
            cbf_geometry_measures, cbf_geometry_write
  public :: cbf_geometry_set_loop_name, cbf_geometry_set_feature_name, cbf_geometry_loop_name, &
            cbf_geometry_feature_name, cbf_geometry_add_grade, cbf_geometry_add_layer
  public :: cbf_context_set_surface_options, cbf_geometry_from_triangles, cbf_geometry_is_surface, &
            cbf_geometry_surface_summary, cbf_geometry_surface_mesh, cbf_geometry_surface_loop, &
            cbf_geometry_surface_feature, cbf_geometry_surface_corner, cbf_geometry_surface_curvature, &
            cbf_geometry_surface_origin
  public :: cbf_decompose, cbf_result_stage, cbf_result_geometry, cbf_result_report, cbf_result_svg, &
            cbf_result_msh, cbf_result_vtk, cbf_result_triangles, cbf_result_triangle_adjacency
  public :: cbf_result_field_counts, cbf_result_singularity, cbf_result_field_corner, cbf_result_crosses
  public :: cbf_result_layout_counts, cbf_result_layout_node, cbf_result_layout_arc, cbf_result_block, &
            cbf_result_block_side
  public :: cbf_result_divisions_summary, cbf_result_segment_divisions, cbf_result_block_divisions
  public :: cbf_result_mesh_summary, cbf_result_quad_mesh, cbf_result_grid, cbf_result_plot3d, &
            cbf_result_connectivity, cbf_result_mesh_figures, cbf_result_su2

  ! Geometry text as one string (lines separated by new_line('a')) or as an array of lines
  ! (each trimmed; a fixed-length character array read from a namelist or a file works).
  interface cbf_geometry_parse
    module procedure cbf_geometry_parse_text, cbf_geometry_parse_lines
  end interface cbf_geometry_parse

contains

  ! ------------------------------------------------------------------ private helpers --

  ! Copies n characters from C memory (n < 0: up to the NUL) into a Fortran string.
  function from_c(text, n) result(s)
    type(c_ptr), intent(in) :: text
    integer(c_size_t), intent(in) :: n
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer(c_size_t) :: length, i
    if (.not. c_associated(text)) then
      s = ""
      return
    end if
    length = n
    if (length < 0) length = c_strlen(text)
    allocate(character(len=length) :: s)
    if (length == 0) return
    call c_f_pointer(text, chars, [length])
    do i = 1, length
      s(i:i) = chars(i)
    end do
  end function from_c

  ! The NUL-terminated form of a Fortran string, trailing blanks removed.
  pure function to_c(s) result(c)
    character(len=*), intent(in) :: s
    character(len=len_trim(s) + 1, kind=c_char) :: c
    c = trim(s) // c_null_char
  end function to_c

  ! Hands status to ierr, or (ierr absent) stops the program on a failure with its message.
  ! handle, if given, is the geometry or result the call was about: when it is null the
  ! library has no context to put a message on, so the message says so.
  subroutine finish(status, ctx, what, ierr, handle)
    integer(c_int32_t), intent(in) :: status
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: what
    integer, intent(out), optional :: ierr
    type(c_ptr), intent(in), optional :: handle
    character(len=:), allocatable :: message
    if (present(ierr)) then
      ierr = int(status)
      return
    end if
    if (status == CB_OK) return
    message = ""
    if (present(handle)) then
      if (.not. c_associated(handle)) message = "a null handle (from a failed or missing create, parse or load)"
    end if
    if (len(message) == 0 .and. c_associated(ctx)) message = from_c(cb_context_errmsg(ctx), -1_c_size_t)
    if (len(message) == 0) message = from_c(cb_status_string(status), -1_c_size_t)
    write (error_unit, '(a)') "crossblock: " // what // ": " // message
    flush (error_unit)
    error stop "crossblock: stopped on the error above (pass ierr= to handle errors)"
  end subroutine finish

  ! A (2, n) view of n x 2 doubles in the arena, copied into xy.
  subroutine copy_points(p, n, xy)
    type(c_ptr), intent(in) :: p
    integer(c_int32_t), intent(in) :: n
    real(c_double), allocatable, intent(out) :: xy(:, :)
    real(c_double), pointer :: view(:, :)
    if (n <= 0 .or. .not. c_associated(p)) then
      allocate(xy(2, 0))
      return
    end if
    call c_f_pointer(p, view, [2, int(n)])
    allocate(xy(2, n))
    xy(:, :) = view(:, :)
  end subroutine copy_points

  ! A (rows, n) view of n x rows int32_t in the arena, copied into values as default
  ! integers, with the C indices turned into Fortran numbers as kind_of_index says.
  subroutine copy_indices(p, rows, n, values, kind_of_index)
    type(c_ptr), intent(in) :: p
    integer, intent(in) :: rows
    integer(c_int32_t), intent(in) :: n
    integer, allocatable, intent(out) :: values(:, :)
    integer, intent(in) :: kind_of_index
    integer(c_int32_t), pointer :: view(:, :)
    if (n <= 0 .or. .not. c_associated(p)) then
      allocate(values(rows, 0))
      return
    end if
    call c_f_pointer(p, view, [rows, int(n)])
    allocate(values(rows, n))
    select case (kind_of_index)
    case (index_plain)   ! 0-based index -> 1-based number
      values(:, :) = int(view(:, :)) + 1
    case (index_or_none) ! 0-based index or -1 -> 1-based number or 0
      values(:, :) = merge(int(view(:, :)) + 1, 0, view(:, :) >= 0)
    case default         ! edge tag: -1 none, L loop L, -2 - F feature F -> 0, L + 1, -(F + 1)
      values(:, :) = merge(int(view(:, :)) + 1, 0, view(:, :) >= 0) &
                     + merge(int(view(:, :)) + 1, 0, view(:, :) <= -2)
    end select
  end subroutine copy_indices

  ! -------------------------------------------------------------------- version, status --

  ! The version number of the library linked (CB_VERSION_NUMBER is the module's).
  function cbf_version_number() result(version)
    integer :: version
    version = int(cb_version_number_c())
  end function cbf_version_number

  ! "major.minor.patch" of the library linked.
  function cbf_version_string() result(s)
    character(len=:), allocatable :: s
    s = from_c(cb_version_string_c(), -1_c_size_t)
  end function cbf_version_string

  ! A short description of a status code, e.g. "out of memory".
  function cbf_status_string(code) result(s)
    integer, intent(in) :: code
    character(len=:), allocatable :: s
    s = from_c(cb_status_string(int(code, c_int32_t)), -1_c_size_t)
  end function cbf_status_string

  ! -------------------------------------------------------------------------- context --

  ! A context on the heap (malloc), or on a caller's allocator: alloc and free_fn, both or
  ! neither, bind(C) procedures with the interfaces cb_alloc_fn and cb_free_fn; user is
  ! passed to them.
  subroutine cbf_context_create(ctx, alloc, free_fn, user, ierr)
    type(cbf_context), intent(out) :: ctx
    procedure(cb_alloc_fn), optional :: alloc
    procedure(cb_free_fn), optional :: free_fn
    type(c_ptr), intent(in), optional :: user
    integer, intent(out), optional :: ierr
    type(c_funptr) :: a, f
    type(c_ptr) :: u
    a = c_null_funptr
    f = c_null_funptr
    u = c_null_ptr
    if (present(alloc)) a = c_funloc(alloc)
    if (present(free_fn)) f = c_funloc(free_fn)
    if (present(user)) u = user
    call finish(cb_context_create(a, f, u, ctx%ptr), c_null_ptr, "cbf_context_create", ierr)
  end subroutine cbf_context_create

  ! A context inside buffer, nbytes long, that the caller owns, e.g.
  !     integer(c_int64_t), target, save :: buffer(131072)
  !     call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer))
  ! No heap is used. CB_ERR_NOMEM if nbytes is below the context's overhead.
  subroutine cbf_context_create_fixed(ctx, buffer, nbytes, ierr)
    type(cbf_context), intent(out) :: ctx
    type(c_ptr), intent(in) :: buffer
    integer(c_size_t), intent(in) :: nbytes
    integer, intent(out), optional :: ierr
    call finish(cb_context_create_fixed(buffer, nbytes, ctx%ptr), c_null_ptr, &
                "cbf_context_create_fixed", ierr)
  end subroutine cbf_context_create_fixed

  ! Destroys the context with its geometries and results; ctx becomes null. Null is a no-op.
  subroutine cbf_context_destroy(ctx)
    type(cbf_context), intent(inout) :: ctx
    call cb_context_destroy(ctx%ptr)
    ctx%ptr = c_null_ptr
  end subroutine cbf_context_destroy

  ! Forgets every geometry and result (their handles become invalid) and the last error;
  ! also how a context recovers after CB_ERR_NOMEM.
  subroutine cbf_context_reset(ctx, ierr)
    type(cbf_context), intent(in) :: ctx
    integer, intent(out), optional :: ierr
    call finish(cb_context_reset(ctx%ptr), ctx%ptr, "cbf_context_reset", ierr, ctx%ptr)
  end subroutine cbf_context_reset

  ! Caps the bytes the arena may take from the allocator (0: no cap).
  subroutine cbf_context_set_memory_limit(ctx, max_bytes, ierr)
    type(cbf_context), intent(in) :: ctx
    integer(c_size_t), intent(in) :: max_bytes
    integer, intent(out), optional :: ierr
    call finish(cb_context_set_memory_limit(ctx%ptr, max_bytes), ctx%ptr, &
                "cbf_context_set_memory_limit", ierr, ctx%ptr)
  end subroutine cbf_context_set_memory_limit

  ! Memory figures of the arena in bytes (see crossblock.h); ask for any of them.
  subroutine cbf_context_memory(ctx, used, peak, reserved, failed_request, ierr)
    type(cbf_context), intent(in) :: ctx
    integer(c_size_t), intent(out), optional :: used, peak, reserved, failed_request
    integer, intent(out), optional :: ierr
    integer(c_size_t) :: u, p, r, f
    integer(c_int32_t) :: status
    u = 0
    p = 0
    r = 0
    f = 0
    status = cb_context_memory(ctx%ptr, u, p, r, f)
    if (present(used)) used = u
    if (present(peak)) peak = p
    if (present(reserved)) reserved = r
    if (present(failed_request)) failed_request = f
    call finish(status, ctx%ptr, "cbf_context_memory", ierr, ctx%ptr)
  end subroutine cbf_context_memory

  ! The message of the last failed call on ctx, "" if it succeeded; any length.
  function cbf_context_errmsg(ctx) result(message)
    type(cbf_context), intent(in) :: ctx
    character(len=:), allocatable :: message
    message = from_c(cb_context_errmsg(ctx%ptr), -1_c_size_t)
  end function cbf_context_errmsg

  ! Where the last error was found in an input text: line and column 1-based (column
  ! counts bytes), offset the 0-based byte offset; 0, 0, -1 when it had no text location.
  subroutine cbf_context_error_location(ctx, line, column, offset, ierr)
    type(cbf_context), intent(in) :: ctx
    integer, intent(out), optional :: line, column
    integer(c_int64_t), intent(out), optional :: offset
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: l, c
    integer(c_int64_t) :: o
    integer(c_int32_t) :: status
    l = 0
    c = 0
    o = -1
    status = cb_context_error_location(ctx%ptr, l, c, o)
    if (present(line)) line = int(l)
    if (present(column)) column = int(c)
    if (present(offset)) offset = o
    call finish(status, ctx%ptr, "cbf_context_error_location", ierr, ctx%ptr)
  end subroutine cbf_context_error_location

  ! -------------------------------------------------------------------------- options --

  ! Fills options with the library's defaults (until = CB_STAGE_MESH, ...).
  subroutine cbf_options_init(options, ierr)
    type(cb_options), intent(out) :: options
    integer, intent(out), optional :: ierr
    call finish(cb_options_init(options, c_sizeof(options)), c_null_ptr, "cbf_options_init", ierr)
  end subroutine cbf_options_init

  ! ------------------------------------------------------------------------- geometry --

  ! Parses and validates geometry text (trailing blanks removed). name (default "input")
  ! is used in messages, "name:line:column: error: ...", and picks the format when format
  ! is CB_FORMAT_AUTO (the default): ".poly" is POLY, ".obj" ".off" ".ply" ".stl" ".msh" their
  ! surface format, anything else format v1.
  subroutine cbf_geometry_parse_text(ctx, text, geom, name, format, ierr)
    type(cbf_context), intent(in) :: ctx
    character(len=*), intent(in) :: text
    type(cbf_geometry), intent(out) :: geom
    character(len=*), intent(in), optional :: name
    integer, intent(in), optional :: format
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: fmt
    integer(c_size_t) :: n
    fmt = CB_FORMAT_AUTO
    if (present(format)) fmt = int(format, c_int32_t)
    n = int(len_trim(text), c_size_t)
    geom%ctx = ctx%ptr
    if (present(name)) then
      call finish(cb_geometry_parse(ctx%ptr, text, n, to_c(name), fmt, geom%ptr), ctx%ptr, &
                  "cbf_geometry_parse", ierr, ctx%ptr)
    else
      call finish(cb_geometry_parse(ctx%ptr, text, n, to_c("input"), fmt, geom%ptr), ctx%ptr, &
                  "cbf_geometry_parse", ierr, ctx%ptr)
    end if
  end subroutine cbf_geometry_parse_text

  ! The same with the text as lines, e.g. [character(len=40) :: "crossblock 1", "rect 0 0 1 1"].
  subroutine cbf_geometry_parse_lines(ctx, lines, geom, name, format, ierr)
    type(cbf_context), intent(in) :: ctx
    character(len=*), intent(in) :: lines(:)
    type(cbf_geometry), intent(out) :: geom
    character(len=*), intent(in), optional :: name
    integer, intent(in), optional :: format
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    integer :: i, at, n
    allocate(character(len=sum(len_trim(lines)) + size(lines)) :: text)
    at = 0
    do i = 1, size(lines)
      n = len_trim(lines(i))
      text(at + 1:at + n + 1) = lines(i)(1:n) // new_line("a")
      at = at + n + 1
    end do
    call cbf_geometry_parse_text(ctx, text, geom, name, format, ierr)
  end subroutine cbf_geometry_parse_lines

  ! Reads and parses a file (trailing blanks of path removed) by its extension: .cbg, .poly,
  ! and the triangulated surfaces .obj, .off, .ply, .stl, .msh (see cbf_geometry_surface_*).
  subroutine cbf_geometry_load(ctx, path, geom, ierr)
    type(cbf_context), intent(in) :: ctx
    character(len=*), intent(in) :: path
    type(cbf_geometry), intent(out) :: geom
    integer, intent(out), optional :: ierr
    geom%ctx = ctx%ptr
    call finish(cb_geometry_load(ctx%ptr, to_c(path), geom%ptr), ctx%ptr, "cbf_geometry_load", ierr, ctx%ptr)
  end subroutine cbf_geometry_load

  ! An empty geometry to build with the cbf_geometry_add_* and set_* calls.
  subroutine cbf_geometry_create(ctx, geom, ierr)
    type(cbf_context), intent(in) :: ctx
    type(cbf_geometry), intent(out) :: geom
    integer, intent(out), optional :: ierr
    geom%ctx = ctx%ptr
    call finish(cb_geometry_create(ctx%ptr, geom%ptr), ctx%ptr, "cbf_geometry_create", ierr, ctx%ptr)
  end subroutine cbf_geometry_create

  ! Adds a closed loop: xy(2, n), point i at xy(:, i), the first point not repeated.
  ! corners(i) true marks point i as always a corner. Shape errors (n < 3, crossings)
  ! are found by cbf_geometry_validate. CB_ERR_USAGE if size(xy, 1) /= 2 or corners has
  ! not n elements.
  subroutine cbf_geometry_add_loop(geom, xy, corners, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(in) :: xy(:, :)
    logical, intent(in), optional :: corners(:)
    integer, intent(out), optional :: ierr
    integer(c_int32_t), allocatable, target :: marks(:)
    integer(c_int32_t) :: n
    type(c_ptr) :: cmarks
    n = int(size(xy, 2), c_int32_t)
    if (size(xy, 1) /= 2) n = -1
    cmarks = c_null_ptr
    if (present(corners)) then
      if (size(corners) /= size(xy, 2)) n = -1
      if (n > 0) then
        allocate(marks(n))
        marks(:) = merge(1_c_int32_t, 0_c_int32_t, corners(1:n))
        cmarks = c_loc(marks)
      end if
    end if
    ! A bad shape is passed on as n = -1, which the library refuses with CB_ERR_USAGE and a
    ! message on the context, like any other error.
    if (n < 0) then
      call finish(cb_geometry_add_loop(geom%ptr, xy, n, cmarks), geom%ctx, &
                  "cbf_geometry_add_loop (xy must be (2, n) and corners n long)", ierr, geom%ptr)
    else
      call finish(cb_geometry_add_loop(geom%ptr, xy, n, cmarks), geom%ctx, "cbf_geometry_add_loop", ierr, geom%ptr)
    end if
  end subroutine cbf_geometry_add_loop

  ! Adds a feature (an open polyline the blocks align with): xy(2, n).
  subroutine cbf_geometry_add_feature(geom, xy, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(in) :: xy(:, :)
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: n
    n = int(size(xy, 2), c_int32_t)
    if (size(xy, 1) /= 2) then
      call finish(cb_geometry_add_feature(geom%ptr, xy, -1_c_int32_t), geom%ctx, &
                  "cbf_geometry_add_feature (xy must be (2, n))", ierr, geom%ptr)
    else
      call finish(cb_geometry_add_feature(geom%ptr, xy, n), geom%ctx, "cbf_geometry_add_feature", ierr, geom%ptr)
    end if
  end subroutine cbf_geometry_add_feature

  ! Adds a metric sample at (x, y): size h1 along angle_deg (from the x axis), h2 across.
  subroutine cbf_geometry_add_metric(geom, x, y, h1, h2, angle_deg, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(in) :: x, y, h1, h2, angle_deg
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_add_metric(geom%ptr, x, y, h1, h2, angle_deg), geom%ctx, &
                "cbf_geometry_add_metric", ierr, geom%ptr)
  end subroutine cbf_geometry_add_metric

  ! Adds a grade: size h on the loop or feature called `name` (its own, or loop_<i> /
  ! feature_<j> with 0-based i, j once validated), growing as h + (rate - 1) * distance.
  ! The name is looked up at validation; trailing blanks are not part of it.
  subroutine cbf_geometry_add_grade(geom, name, h, rate, ierr)
    type(cbf_geometry), intent(in) :: geom
    character(len=*), intent(in) :: name
    real(c_double), intent(in) :: h, rate
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_add_grade(geom%ptr, to_c(name), h, rate), geom%ctx, &
                "cbf_geometry_add_grade", ierr, geom%ptr)
  end subroutine cbf_geometry_add_grade

  ! Adds a boundary layer on the loop called `name` (its own, or loop_<i> once validated):
  ! across the wall h1 + (rate - 1) * distance within `thickness`, along it the isotropic size.
  ! The name is looked up at validation; trailing blanks are not part of it.
  subroutine cbf_geometry_add_layer(geom, name, h1, rate, thickness, ierr)
    type(cbf_geometry), intent(in) :: geom
    character(len=*), intent(in) :: name
    real(c_double), intent(in) :: h1, rate, thickness
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_add_layer(geom%ptr, to_c(name), h1, rate, thickness), geom%ctx, &
                "cbf_geometry_add_layer", ierr, geom%ptr)
  end subroutine cbf_geometry_add_layer

  ! Sets the global isotropic target size (> 0).
  subroutine cbf_geometry_set_size(geom, size, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(in) :: size
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_set_size(geom%ptr, size), geom%ctx, "cbf_geometry_set_size", ierr, geom%ptr)
  end subroutine cbf_geometry_set_size

  ! Sets w1 (size gradient) and w2 (anisotropy) of Eq. 14, both >= 0.
  subroutine cbf_geometry_set_weights(geom, w1, w2, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(in) :: w1, w2
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_set_weights(geom%ptr, w1, w2), geom%ctx, "cbf_geometry_set_weights", ierr, geom%ptr)
  end subroutine cbf_geometry_set_weights

  ! Sets a caller's metric, a bind(C) function with the interface cb_metric_fn (absent:
  ! back to the metric samples); user is passed to it.
  subroutine cbf_geometry_set_metric_fn(geom, fn, user, ierr)
    type(cbf_geometry), intent(in) :: geom
    procedure(cb_metric_fn), optional :: fn
    type(c_ptr), intent(in), optional :: user
    integer, intent(out), optional :: ierr
    type(c_funptr) :: f
    type(c_ptr) :: u
    f = c_null_funptr
    u = c_null_ptr
    if (present(fn)) f = c_funloc(fn)
    if (present(user)) u = user
    call finish(cb_geometry_set_metric_fn(geom%ptr, f, u), geom%ctx, "cbf_geometry_set_metric_fn", ierr, geom%ptr)
  end subroutine cbf_geometry_set_metric_fn

  ! Checks a built geometry, orients its loops and finds its corners (see crossblock.h).
  subroutine cbf_geometry_validate(geom, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_validate(geom%ptr), geom%ctx, "cbf_geometry_validate", ierr, geom%ptr)
  end subroutine cbf_geometry_validate

  ! Counts of a validated geometry: loops (outer included), features, corners, metric samples.
  subroutine cbf_geometry_counts(geom, loops, features, corners, metric_samples, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(out), optional :: loops, features, corners, metric_samples
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: l, f, c, m, status
    l = 0
    f = 0
    c = 0
    m = 0
    status = cb_geometry_counts(geom%ptr, l, f, c, m)
    if (present(loops)) loops = int(l)
    if (present(features)) features = int(f)
    if (present(corners)) corners = int(c)
    if (present(metric_samples)) metric_samples = int(m)
    call finish(status, geom%ctx, "cbf_geometry_counts", ierr, geom%ptr)
  end subroutine cbf_geometry_counts

  ! Loop number `loop` (1-BASED: 1 is the outer loop, counter-clockwise; holes clockwise),
  ! copied into xy(2, n). On failure xy is allocated with 0 points.
  subroutine cbf_geometry_loop(geom, loop, xy, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: loop
    real(c_double), allocatable, intent(out) :: xy(:, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: p
    integer(c_int32_t) :: n, status
    p = c_null_ptr
    n = 0
    status = cb_geometry_loop(geom%ptr, int(loop - 1, c_int32_t), p, n)
    if (status /= CB_OK) n = 0
    call copy_points(p, n, xy)
    call finish(status, geom%ctx, "cbf_geometry_loop", ierr, geom%ptr)
  end subroutine cbf_geometry_loop

  ! Feature number `feature` (1-BASED), copied into xy(2, n).
  subroutine cbf_geometry_feature(geom, feature, xy, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: feature
    real(c_double), allocatable, intent(out) :: xy(:, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: p
    integer(c_int32_t) :: n, status
    p = c_null_ptr
    n = 0
    status = cb_geometry_feature(geom%ptr, int(feature - 1, c_int32_t), p, n)
    if (status /= CB_OK) n = 0
    call copy_points(p, n, xy)
    call finish(status, geom%ctx, "cbf_geometry_feature", ierr, geom%ptr)
  end subroutine cbf_geometry_feature

  ! Corner number `corner` (1-BASED): it is point `vertex` (1-BASED) of loop `loop`
  ! (1-BASED), with its interior angle in degrees and n_c = nint(angle / 90) (Eq. 10).
  subroutine cbf_geometry_corner(geom, corner, loop, vertex, angle_deg, n_c, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: corner
    integer, intent(out), optional :: loop, vertex, n_c
    real(c_double), intent(out), optional :: angle_deg
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: l, v, nc, status
    real(c_double) :: a
    l = -1
    v = -1
    nc = 0
    a = 0
    status = cb_geometry_corner(geom%ptr, int(corner - 1, c_int32_t), l, v, a, nc)
    if (present(loop)) loop = int(l) + 1
    if (present(vertex)) vertex = int(v) + 1
    if (present(angle_deg)) angle_deg = a
    if (present(n_c)) n_c = int(nc)
    call finish(status, geom%ctx, "cbf_geometry_corner", ierr, geom%ptr)
  end subroutine cbf_geometry_corner

  ! The domain's area and the target size in effect.
  subroutine cbf_geometry_measures(geom, area, target_size, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), intent(out), optional :: area, target_size
    integer, intent(out), optional :: ierr
    real(c_double) :: a, t
    integer(c_int32_t) :: status
    a = 0
    t = 0
    status = cb_geometry_measures(geom%ptr, a, t)
    if (present(area)) area = a
    if (present(target_size)) target_size = t
    call finish(status, geom%ctx, "cbf_geometry_measures", ierr, geom%ptr)
  end subroutine cbf_geometry_measures

  ! The geometry as format v1 text (lines end with new_line("a")); parsing it gives the
  ! same geometry, bit for bit. "" on failure.
  function cbf_geometry_write(geom, ierr) result(text)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_geometry_write(geom%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, geom%ctx, "cbf_geometry_write", ierr, geom%ptr)
  end function cbf_geometry_write

  ! Names loop number `loop` or feature number `feature` (1-BASED, in the geometry's current
  ! order: as added, or once validated loop 1 the outer loop): every file calls the part so.
  ! A name matches [A-Za-z_][A-Za-z0-9_.-]*, is not a number (inf, nan), not loop_<digits> or
  ! feature_<digits>, and no other part's; trailing blanks are not part of it. Any geometry,
  ! parsed or built, validated or not (it stays validated).
  subroutine cbf_geometry_set_loop_name(geom, loop, name, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: loop
    character(len=*), intent(in) :: name
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_set_loop_name(geom%ptr, int(loop - 1, c_int32_t), to_c(name)), geom%ctx, &
                "cbf_geometry_set_loop_name", ierr, geom%ptr)
  end subroutine cbf_geometry_set_loop_name

  subroutine cbf_geometry_set_feature_name(geom, feature, name, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: feature
    character(len=*), intent(in) :: name
    integer, intent(out), optional :: ierr
    call finish(cb_geometry_set_feature_name(geom%ptr, int(feature - 1, c_int32_t), to_c(name)), geom%ctx, &
                "cbf_geometry_set_feature_name", ierr, geom%ptr)
  end subroutine cbf_geometry_set_feature_name

  ! The name loop number `loop` (1-BASED) of a validated geometry goes by: its own, or
  ! "loop_<i>" with C's 0-based i, so loop 1 is "loop_0" (the files' names). "" on failure.
  function cbf_geometry_loop_name(geom, loop, ierr) result(name)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: loop
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: name
    type(c_ptr) :: p
    integer(c_int32_t) :: status
    p = c_null_ptr
    status = cb_geometry_loop_name(geom%ptr, int(loop - 1, c_int32_t), p)
    if (status /= CB_OK) p = c_null_ptr
    name = from_c(p, -1_c_size_t)
    call finish(status, geom%ctx, "cbf_geometry_loop_name", ierr, geom%ptr)
  end function cbf_geometry_loop_name

  ! The same for feature number `feature` (1-BASED): its own name, or "feature_<j>", j 0-based.
  function cbf_geometry_feature_name(geom, feature, ierr) result(name)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: feature
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: name
    type(c_ptr) :: p
    integer(c_int32_t) :: status
    p = c_null_ptr
    status = cb_geometry_feature_name(geom%ptr, int(feature - 1, c_int32_t), p)
    if (status /= CB_OK) p = c_null_ptr
    name = from_c(p, -1_c_size_t)
    call finish(status, geom%ctx, "cbf_geometry_feature_name", ierr, geom%ptr)
  end function cbf_geometry_feature_name

  ! ------------------------------------------------------------------------ surfaces --

  ! n 0-based int32_t indices in the arena, copied into values as 1-based numbers.
  subroutine copy_numbers(p, n, values)
    type(c_ptr), intent(in) :: p
    integer(c_int32_t), intent(in) :: n
    integer, allocatable, intent(out) :: values(:)
    integer(c_int32_t), pointer :: view(:)
    if (n <= 0 .or. .not. c_associated(p)) then
      allocate(values(0))
      return
    end if
    call c_f_pointer(p, view, [int(n)])
    allocate(values(n))
    values(:) = int(view(:)) + 1
  end subroutine copy_numbers

  ! A (rows, n) view of n x rows doubles in the arena, copied into values.
  subroutine copy_doubles(p, rows, n, values)
    type(c_ptr), intent(in) :: p
    integer, intent(in) :: rows
    integer(c_int32_t), intent(in) :: n
    real(c_double), allocatable, intent(out) :: values(:, :)
    real(c_double), pointer :: view(:, :)
    if (n <= 0 .or. .not. c_associated(p)) then
      allocate(values(rows, 0))
      return
    end if
    call c_f_pointer(p, view, [rows, int(n)])
    allocate(values(rows, n))
    values(:, :) = view(:, :)
  end subroutine copy_doubles

  ! How the context cleans the surfaces it loads from now on: points closer than
  ! weld_tolerance weld (default 0), edges sharper than feature_angle_deg are features
  ! (default 60; 0: none). Kept across cbf_context_reset.
  subroutine cbf_context_set_surface_options(ctx, weld_tolerance, feature_angle_deg, ierr)
    type(cbf_context), intent(in) :: ctx
    real(c_double), intent(in) :: weld_tolerance, feature_angle_deg
    integer, intent(out), optional :: ierr
    call finish(cb_context_set_surface_options(ctx%ptr, weld_tolerance, feature_angle_deg), ctx%ptr, &
                "cbf_context_set_surface_options", ierr, ctx%ptr)
  end subroutine cbf_context_set_surface_options

  ! A surface geometry from points xyz(3, nv) and triangles(3, nt) of 1-BASED point numbers,
  ! cleaned as crossblock.h says (every refusal here). CB_ERR_USAGE if size(xyz, 1) /= 3 or
  ! size(triangles, 1) /= 3.
  subroutine cbf_geometry_from_triangles(ctx, xyz, triangles, geom, ierr)
    type(cbf_context), intent(in) :: ctx
    real(c_double), intent(in) :: xyz(:, :)
    integer, intent(in) :: triangles(:, :)
    type(cbf_geometry), intent(out) :: geom
    integer, intent(out), optional :: ierr
    integer(c_int32_t), allocatable :: indices(:, :)
    integer(c_int32_t) :: nv, nt
    nv = int(size(xyz, 2), c_int32_t)
    nt = int(size(triangles, 2), c_int32_t)
    if (size(xyz, 1) /= 3 .or. size(triangles, 1) /= 3) nv = -1
    allocate(indices(3, max(nt, 1_c_int32_t)))
    if (nt > 0 .and. nv >= 0) indices(:, 1:nt) = int(triangles(:, :) - 1, c_int32_t)
    geom%ctx = ctx%ptr
    if (nv < 0) then
      call finish(cb_geometry_from_triangles(ctx%ptr, xyz, nv, indices, nt, geom%ptr), ctx%ptr, &
                  "cbf_geometry_from_triangles (xyz must be (3, nv) and triangles (3, nt))", ierr, ctx%ptr)
    else
      call finish(cb_geometry_from_triangles(ctx%ptr, xyz, nv, indices, nt, geom%ptr), ctx%ptr, &
                  "cbf_geometry_from_triangles", ierr, ctx%ptr)
    end if
  end subroutine cbf_geometry_from_triangles

  ! True for a surface geometry, false for a planar one (and on failure).
  function cbf_geometry_is_surface(geom, ierr) result(surface)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(out), optional :: ierr
    logical :: surface
    integer(c_int32_t) :: flag, status
    flag = 0
    status = cb_geometry_is_surface(geom%ptr, flag)
    surface = status == CB_OK .and. flag /= 0
    call finish(status, geom%ctx, "cbf_geometry_is_surface", ierr, geom%ptr)
  end function cbf_geometry_is_surface

  ! The surface's counts and sums (see crossblock.h); ask for any of them.
  subroutine cbf_geometry_surface_summary(geom, n_vertices, n_triangles, euler_characteristic, input_faces, &
                                          welded_vertices, total_gaussian_curvature, total_boundary_turning, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(out), optional :: n_vertices, n_triangles, euler_characteristic, input_faces, welded_vertices
    real(c_double), intent(out), optional :: total_gaussian_curvature, total_boundary_turning
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: nv, nt, chi, faces, welded, status
    real(c_double) :: k, turning
    nv = 0
    nt = 0
    chi = 0
    faces = 0
    welded = 0
    k = 0
    turning = 0
    status = cb_geometry_surface_summary(geom%ptr, nv, nt, chi, faces, welded, k, turning)
    if (present(n_vertices)) n_vertices = int(nv)
    if (present(n_triangles)) n_triangles = int(nt)
    if (present(euler_characteristic)) euler_characteristic = int(chi)
    if (present(input_faces)) input_faces = int(faces)
    if (present(welded_vertices)) welded_vertices = int(welded)
    if (present(total_gaussian_curvature)) total_gaussian_curvature = k
    if (present(total_boundary_turning)) total_boundary_turning = turning
    call finish(status, geom%ctx, "cbf_geometry_surface_summary", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_summary

  ! The cleaned mesh: xyz(3, nv); triangles(3, nt) 1-based vertex numbers; neighbours(3, nt),
  ! the triangle across the edge opposite each vertex (0 on a loop); edge_tags(3, nt), loop
  ! L > 0, feature F as -F, 0 nothing (as cbf_result_triangle_adjacency).
  subroutine cbf_geometry_surface_mesh(geom, xyz, triangles, neighbours, edge_tags, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), allocatable, intent(out), optional :: xyz(:, :)
    integer, allocatable, intent(out), optional :: triangles(:, :), neighbours(:, :), edge_tags(:, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pxyz, ptri, pn, pt
    integer(c_int32_t) :: nv, nt, chi, faces, welded, status
    real(c_double) :: k, turning
    pxyz = c_null_ptr
    ptri = c_null_ptr
    pn = c_null_ptr
    pt = c_null_ptr
    nv = 0
    nt = 0
    status = cb_geometry_surface_summary(geom%ptr, nv, nt, chi, faces, welded, k, turning)
    if (status == CB_OK) status = cb_geometry_surface_mesh(geom%ptr, pxyz, ptri, pn, pt)
    if (status /= CB_OK) then
      nv = 0
      nt = 0
    end if
    if (present(xyz)) call copy_doubles(pxyz, 3, nv, xyz)
    if (present(triangles)) call copy_indices(ptri, 3, nt, triangles, index_plain)
    if (present(neighbours)) call copy_indices(pn, 3, nt, neighbours, index_or_none)
    if (present(edge_tags)) call copy_indices(pt, 3, nt, edge_tags, index_edge_tag)
    call finish(status, geom%ctx, "cbf_geometry_surface_mesh", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_mesh

  ! Loop number `loop` (1-BASED) as 1-based vertex numbers, the surface on its left.
  subroutine cbf_geometry_surface_loop(geom, loop, vertices, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: loop
    integer, allocatable, intent(out) :: vertices(:)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: p
    integer(c_int32_t) :: n, status
    p = c_null_ptr
    n = 0
    status = cb_geometry_surface_loop(geom%ptr, int(loop - 1, c_int32_t), p, n)
    if (status /= CB_OK) n = 0
    call copy_numbers(p, n, vertices)
    call finish(status, geom%ctx, "cbf_geometry_surface_loop", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_loop

  ! Feature number `feature` (1-BASED) as 1-based vertex numbers; closed when its last
  ! vertex joins its first.
  subroutine cbf_geometry_surface_feature(geom, feature, vertices, closed, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: feature
    integer, allocatable, intent(out) :: vertices(:)
    logical, intent(out), optional :: closed
    integer, intent(out), optional :: ierr
    type(c_ptr) :: p
    integer(c_int32_t) :: n, c, status
    p = c_null_ptr
    n = 0
    c = 0
    status = cb_geometry_surface_feature(geom%ptr, int(feature - 1, c_int32_t), p, n, c)
    if (status /= CB_OK) n = 0
    call copy_numbers(p, n, vertices)
    if (present(closed)) closed = c /= 0
    call finish(status, geom%ctx, "cbf_geometry_surface_feature", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_feature

  ! Corner number `corner` (1-BASED): the fan round vertex `vertex` from its edge to `from`
  ! counter-clockwise to its edge to `to` (1-based vertex numbers), its angle in degrees, n_c.
  subroutine cbf_geometry_surface_corner(geom, corner, vertex, from, to, angle_deg, n_c, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, intent(in) :: corner
    integer, intent(out), optional :: vertex, from, to, n_c
    real(c_double), intent(out), optional :: angle_deg
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: v, f, t, nc, status
    real(c_double) :: a
    v = -1
    f = -1
    t = -1
    nc = 0
    a = 0
    status = cb_geometry_surface_corner(geom%ptr, int(corner - 1, c_int32_t), v, f, t, a, nc)
    if (present(vertex)) vertex = int(v) + 1
    if (present(from)) from = int(f) + 1
    if (present(to)) to = int(t) + 1
    if (present(angle_deg)) angle_deg = a
    if (present(n_c)) n_c = int(nc)
    call finish(status, geom%ctx, "cbf_geometry_surface_corner", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_corner

  ! Per vertex the angle defect (inside) or the boundary's turning (on a loop).
  subroutine cbf_geometry_surface_curvature(geom, angle_defect, ierr)
    type(cbf_geometry), intent(in) :: geom
    real(c_double), allocatable, intent(out) :: angle_defect(:)
    integer, intent(out), optional :: ierr
    real(c_double), allocatable :: column(:, :)
    type(c_ptr) :: p
    integer(c_int32_t) :: nv, nt, chi, faces, welded, status
    real(c_double) :: k, turning
    p = c_null_ptr
    nv = 0
    status = cb_geometry_surface_summary(geom%ptr, nv, nt, chi, faces, welded, k, turning)
    if (status == CB_OK) status = cb_geometry_surface_curvature(geom%ptr, p)
    if (status /= CB_OK) nv = 0
    call copy_doubles(p, 1, nv, column)
    allocate(angle_defect(size(column, 2)))
    angle_defect(:) = column(1, :)
    call finish(status, geom%ctx, "cbf_geometry_surface_curvature", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_curvature

  ! Per vertex the input point it came from, per triangle the input triangle, both 1-based.
  subroutine cbf_geometry_surface_origin(geom, input_point, input_triangle, ierr)
    type(cbf_geometry), intent(in) :: geom
    integer, allocatable, intent(out), optional :: input_point(:), input_triangle(:)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pp, pt
    integer(c_int32_t) :: nv, nt, chi, faces, welded, status
    real(c_double) :: k, turning
    pp = c_null_ptr
    pt = c_null_ptr
    nv = 0
    nt = 0
    status = cb_geometry_surface_summary(geom%ptr, nv, nt, chi, faces, welded, k, turning)
    if (status == CB_OK) status = cb_geometry_surface_origin(geom%ptr, pp, pt)
    if (status /= CB_OK) then
      nv = 0
      nt = 0
    end if
    if (present(input_point)) call copy_numbers(pp, nv, input_point)
    if (present(input_triangle)) call copy_numbers(pt, nt, input_triangle)
    call finish(status, geom%ctx, "cbf_geometry_surface_origin", ierr, geom%ptr)
  end subroutine cbf_geometry_surface_origin

  ! -------------------------------------------------------------------------- results --

  ! Runs the pipeline on geom up to options%until (options from cbf_options_init; absent:
  ! the defaults, until = CB_STAGE_MESH: every stage, the quad mesh last). until, if given,
  ! overrides options%until. A stage that fails (CB_ERR_STAGE, ...) gives no result.
  subroutine cbf_decompose(ctx, geom, res, options, until, ierr)
    type(cbf_context), intent(in) :: ctx
    type(cbf_geometry), intent(in) :: geom
    type(cbf_result), intent(out) :: res
    type(cb_options), intent(in), optional :: options
    integer, intent(in), optional :: until
    integer, intent(out), optional :: ierr
    type(cb_options), target :: o
    res%ctx = ctx%ptr
    if (present(options)) then
      o = options
    else if (cb_options_init(o, c_sizeof(o)) /= CB_OK) then
      o%struct_size = 0 ! cannot happen; cb_decompose would then say why
    end if
    if (present(until)) o%until = int(until, c_int32_t)
    call finish(cb_decompose(ctx%ptr, geom%ptr, c_loc(o), res%ptr), ctx%ptr, "cbf_decompose", ierr, geom%ptr)
  end subroutine cbf_decompose

  ! The last stage the result completed (CB_STAGE_*); -1 on failure.
  function cbf_result_stage(res, ierr) result(stage)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    integer :: stage
    integer(c_int32_t) :: s, status
    s = -1
    status = cb_result_stage(res%ptr, s)
    stage = int(s)
    call finish(status, res%ctx, "cbf_result_stage", ierr, res%ptr)
  end function cbf_result_stage

  ! The geometry the result was computed from (read it; it cannot be changed).
  subroutine cbf_result_geometry(res, geom, ierr)
    type(cbf_result), intent(in) :: res
    type(cbf_geometry), intent(out) :: geom
    integer, intent(out), optional :: ierr
    geom%ctx = res%ctx
    call finish(cb_result_geometry(res%ptr, geom%ptr), res%ctx, "cbf_result_geometry", ierr, res%ptr)
  end subroutine cbf_result_geometry

  ! The JSON report of the run (keys are added, never renamed); "" on failure.
  function cbf_result_report(res, ierr) result(json)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: json
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_report(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    json = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_report", ierr, res%ptr)
  end function cbf_result_report

  ! An SVG picture of the last stage completed (from CB_STAGE_MESH on the quad mesh); "" on
  ! failure.
  function cbf_result_svg(res, ierr) result(svg)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: svg
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_svg(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    svg = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_svg", ierr, res%ptr)
  end function cbf_result_svg

  ! The mesh of the last stage as a Gmsh MSH 4.1 file's text (from CB_STAGE_TRIANGULATE on;
  ! CB_ERR_USAGE before): the triangles, and from CB_STAGE_MESH on the quad mesh (node tag
  ! v for vertex number v of cbf_result_quad_mesh); "" on failure.
  function cbf_result_msh(res, ierr) result(text)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_msh(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_msh", ierr, res%ptr)
  end function cbf_result_msh

  ! The same as a legacy VTK file's text (the layout's arcs and nodes from CB_STAGE_LAYOUT on,
  ! the quads from CB_STAGE_MESH on; see crossblock.h).
  function cbf_result_vtk(res, ierr) result(text)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_vtk(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_vtk", ierr, res%ptr)
  end function cbf_result_vtk

  ! The triangulation (from CB_STAGE_TRIANGULATE on; CB_ERR_USAGE before), copied:
  !   xy(2, n_vertices): the input's points first, in input order (loops, then features),
  !     then the points refinement added;
  !   triangles(3, n_triangles): 1-BASED vertex numbers (columns of xy), counter-clockwise.
  ! On failure both are allocated empty.
  subroutine cbf_result_triangles(res, xy, triangles, ierr)
    type(cbf_result), intent(in) :: res
    real(c_double), allocatable, intent(out), optional :: xy(:, :)
    integer, allocatable, intent(out), optional :: triangles(:, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pxy, ptri
    integer(c_int32_t) :: nv, nt, status
    pxy = c_null_ptr
    ptri = c_null_ptr
    nv = 0
    nt = 0
    status = cb_result_triangles(res%ptr, pxy, nv, ptri, nt)
    if (status /= CB_OK) then
      nv = 0
      nt = 0
    end if
    if (present(xy)) call copy_points(pxy, nv, xy)
    if (present(triangles)) call copy_indices(ptri, 3, nt, triangles, index_plain)
    call finish(status, res%ctx, "cbf_result_triangles", ierr, res%ptr)
  end subroutine cbf_result_triangles

  ! Adjacency of the triangulation, both (3, n_triangles); column t, row i is the edge of
  ! triangle t opposite its vertex triangles(i, t):
  !   neighbours(i, t): the 1-BASED number of the triangle across it, 0 on a boundary loop;
  !   edge_tags(i, t): what it lies on: 0 nothing, L > 0 loop L (1 the outer loop),
  !     -F < 0 feature F (so -1 is feature 1). Both triangles of a feature edge carry it.
  ! (The C API's -1 / loop L >= 0 / -2 - F, shifted to the Fortran numbers.)
  subroutine cbf_result_triangle_adjacency(res, neighbours, edge_tags, ierr)
    type(cbf_result), intent(in) :: res
    integer, allocatable, intent(out), optional :: neighbours(:, :), edge_tags(:, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pxy, ptri, pn, pt
    integer(c_int32_t) :: nv, nt, status
    pxy = c_null_ptr
    ptri = c_null_ptr
    pn = c_null_ptr
    pt = c_null_ptr
    nv = 0
    nt = 0
    ! The C call gives no count: it is the triangles' count.
    status = cb_result_triangles(res%ptr, pxy, nv, ptri, nt)
    if (status == CB_OK) status = cb_result_triangle_adjacency(res%ptr, pn, pt)
    if (status /= CB_OK) nt = 0
    if (present(neighbours)) call copy_indices(pn, 3, nt, neighbours, index_or_none)
    if (present(edge_tags)) call copy_indices(pt, 3, nt, edge_tags, index_edge_tag)
    call finish(status, res%ctx, "cbf_result_triangle_adjacency", ierr, res%ptr)
  end subroutine cbf_result_triangle_adjacency

  ! ------------------------------------------------------------------------ the field --
  ! From CB_STAGE_FIELD on (CB_ERR_USAGE before). The C API's indices are 0-based; these
  ! wrappers take and give 1-BASED numbers: singularity 1 and corner 1 are the first, and a
  ! triangle or vertex is a column of cbf_result_triangles' triangles or xy.

  ! How many singularities and field corners there are, and the Euler characteristic chi of
  ! the surface cut open along its features (1 for a disk, 0 for an annulus). Poincare-Hopf
  ! holds on every result: -sum(k) + sum over the corners of (2 - n_c) = 4 chi.
  ! 0, 0, 0 on failure.
  subroutine cbf_result_field_counts(res, singularities, corners, euler_characteristic, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: singularities, corners, euler_characteristic
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: s, c, e, status
    s = 0
    c = 0
    e = 0
    status = cb_result_field_counts(res%ptr, s, c, e)
    if (present(singularities)) singularities = int(s)
    if (present(corners)) corners = int(c)
    if (present(euler_characteristic)) euler_characteristic = int(e)
    call finish(status, res%ctx, "cbf_result_field_counts", ierr, res%ptr)
  end subroutine cbf_result_field_counts

  ! Singularity number i (1-BASED, in triangle order): its index k (valence - 4, so -1 is a
  ! 3-valent node, +1 a 5-valent one), the point (x, y, z) the layout starts from (the
  ! centroid of its triangle, z = 0 in the plane), and that triangle (1-BASED; C's 0-based
  ! index + 1). On failure k = 0, x = y = z = 0, triangle = 0.
  subroutine cbf_result_singularity(res, i, k, x, y, z, triangle, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: k, triangle
    real(c_double), intent(out), optional :: x, y, z
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: ck, t, status
    real(c_double) :: cx, cy, cz
    ck = 0
    t = -1
    cx = 0
    cy = 0
    cz = 0
    status = cb_result_singularity(res%ptr, int(i - 1, c_int32_t), ck, cx, cy, cz, t)
    if (present(k)) k = int(ck)
    if (present(x)) x = cx
    if (present(y)) y = cy
    if (present(z)) z = cz
    if (present(triangle)) triangle = int(t) + 1
    call finish(status, res%ctx, "cbf_result_singularity", ierr, res%ptr)
  end subroutine cbf_result_singularity

  ! Field corner number i (1-BASED): a boundary vertex where n_c - 1 separatrices leave the
  ! boundary (every corner of the geometry, and wherever else n_c /= 2): the vertex (1-BASED,
  ! a column of xy; C's 0-based index + 1), the angle inside the domain in degrees, and n_c.
  ! On failure vertex = 0, angle_deg = 0, n_c = 0.
  subroutine cbf_result_field_corner(res, i, vertex, angle_deg, n_c, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: vertex, n_c
    real(c_double), intent(out), optional :: angle_deg
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: v, nc, status
    real(c_double) :: a
    v = -1
    nc = 0
    a = 0
    status = cb_result_field_corner(res%ptr, int(i - 1, c_int32_t), v, a, nc)
    if (present(vertex)) vertex = int(v) + 1
    if (present(angle_deg)) angle_deg = a
    if (present(n_c)) n_c = int(nc)
    call finish(status, res%ctx, "cbf_result_field_corner", ierr, res%ptr)
  end subroutine cbf_result_field_corner

  ! The crosses, copied, one per vertex (1-BASED, the columns of xy):
  !   theta(n_vertices): the cross's angle in radians, in [0, pi/2), from the frame's u;
  !   frames(3, 3, n_vertices): the vertex's tangent frame, frames(:, 1, v) = u,
  !     frames(:, 2, v) = v, frames(:, 3, v) = n (the normal). The cross's directions are
  !     cos(theta + j pi/2) u + sin(theta + j pi/2) v; in the plane u, v, n are the x, y, z
  !     axes, so theta is the angle from the x axis.
  ! On failure both are allocated empty.
  subroutine cbf_result_crosses(res, theta, frames, ierr)
    type(cbf_result), intent(in) :: res
    real(c_double), allocatable, intent(out), optional :: theta(:)
    real(c_double), allocatable, intent(out), optional :: frames(:, :, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pt, pf
    integer(c_int32_t) :: n, status
    real(c_double), pointer :: view_theta(:), view_frames(:, :, :)
    pt = c_null_ptr
    pf = c_null_ptr
    n = 0
    status = cb_result_crosses(res%ptr, pt, pf, n)
    if (status /= CB_OK .or. .not. c_associated(pt) .or. .not. c_associated(pf)) n = 0
    if (present(theta)) then
      allocate(theta(n))
      if (n > 0) then
        call c_f_pointer(pt, view_theta, [int(n)])
        theta(:) = view_theta(:)
      end if
    end if
    if (present(frames)) then
      allocate(frames(3, 3, n))
      if (n > 0) then
        call c_f_pointer(pf, view_frames, [3, 3, int(n)])
        frames(:, :, :) = view_frames(:, :, :)
      end if
    end if
    call finish(status, res%ctx, "cbf_result_crosses", ierr, res%ptr)
  end subroutine cbf_result_crosses

  ! ----------------------------------------------------------------------- the layout --
  ! From CB_STAGE_LAYOUT on (CB_ERR_USAGE before): the separatrices cut the domain into
  ! blocks, each a topological quad (paper §5, §7). Every number taken or given is 1-BASED
  ! (C's 0-based index + 1); see the conventions at the top of this module.

  ! How many nodes, arcs and blocks the layout has, how many separatrices were traced (the
  ! separatrix numbers of refs run up to it; a few are no arc: withdrawn along a boundary or
  ! another trace, or giving way to a narrow-block snap), and how many stop on another
  ! (T-junctions). 0 each on failure.
  subroutine cbf_result_layout_counts(res, nodes, arcs, blocks, separatrices, t_junctions, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: nodes, arcs, blocks, separatrices, t_junctions
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: n, a, b, s, t, status
    n = 0
    a = 0
    b = 0
    s = 0
    t = 0
    status = cb_result_layout_counts(res%ptr, n, a, b, s, t)
    if (present(nodes)) nodes = int(n)
    if (present(arcs)) arcs = int(a)
    if (present(blocks)) blocks = int(b)
    if (present(separatrices)) separatrices = int(s)
    if (present(t_junctions)) t_junctions = int(t)
    call finish(status, res%ctx, "cbf_result_layout_counts", ierr, res%ptr)
  end subroutine cbf_result_layout_counts

  ! Node number i: its kind (CB_NODE_*), where it is (z = 0 in the plane), and ref, the
  ! number of what it is (a singularity, a field corner, or the separatrix that lands or
  ! stops there). On failure kind = -1, x = y = z = 0, ref = 0.
  subroutine cbf_result_layout_node(res, i, kind, x, y, z, ref, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: kind, ref
    real(c_double), intent(out), optional :: x, y, z
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: k, rf, status
    real(c_double) :: cx, cy, cz
    k = -1
    rf = -1
    cx = 0
    cy = 0
    cz = 0
    status = cb_result_layout_node(res%ptr, int(i - 1, c_int32_t), k, cx, cy, cz, rf)
    if (present(kind)) kind = int(k)
    if (present(x)) x = cx
    if (present(y)) y = cy
    if (present(z)) z = cz
    if (present(ref)) ref = int(rf) + 1
    call finish(status, res%ctx, "cbf_result_layout_node", ierr, res%ptr)
  end subroutine cbf_result_layout_node

  ! Arc number i: its kind (CB_ARC_*), ref (the loop, feature or separatrix it is a piece
  ! of), its end nodes from and to, and its polyline copied into xy(2, n) from node `from`
  ! to node `to`. On failure kind = -1, ref = from = to = 0 and xy has 0 points.
  subroutine cbf_result_layout_arc(res, i, kind, ref, from, to, xy, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: kind, ref, from, to
    real(c_double), allocatable, intent(out), optional :: xy(:, :)
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: k, rf, f, t, n, status
    type(c_ptr) :: p
    k = -1
    rf = -1
    f = -1
    t = -1
    n = 0
    p = c_null_ptr
    status = cb_result_layout_arc(res%ptr, int(i - 1, c_int32_t), k, rf, f, t, p, n)
    if (status /= CB_OK) n = 0
    if (present(kind)) kind = int(k)
    if (present(ref)) ref = int(rf) + 1
    if (present(from)) from = int(f) + 1
    if (present(to)) to = int(t) + 1
    if (present(xy)) call copy_points(p, n, xy)
    call finish(status, res%ctx, "cbf_result_layout_arc", ierr, res%ptr)
  end subroutine cbf_result_layout_arc

  ! Block number i: its four corner nodes, counter-clockwise, and its area. Side s (1 to 4)
  ! runs from corners(s) to corners(mod(s, 4) + 1). On failure corners = 0, area = 0.
  subroutine cbf_result_block(res, i, corners, area, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: corners(4)
    real(c_double), intent(out), optional :: area
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: c(4), status
    real(c_double) :: a
    c = -1
    a = 0
    status = cb_result_block(res%ptr, int(i - 1, c_int32_t), c, a)
    if (present(corners)) corners = int(c) + 1
    if (present(area)) area = a
    call finish(status, res%ctx, "cbf_result_block", ierr, res%ptr)
  end subroutine cbf_result_block

  ! The arcs along side `side` (1 to 4) of block `block`, in order, copied: arcs(:) their
  ! numbers, reversed(:) true where the side runs the arc from its `to` to its `from`. The
  ! side's nodes are the first arc's start and every arc's end; those strictly inside the
  ! side are no corners of this block (T-junctions, landing points, and where blocks merged
  ! also singular points and field corners). On failure both are empty.
  subroutine cbf_result_block_side(res, block, side, arcs, reversed, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: block, side
    integer, allocatable, intent(out), optional :: arcs(:)
    logical, allocatable, intent(out), optional :: reversed(:)
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: n, status
    integer(c_int32_t), pointer :: view(:)
    type(c_ptr) :: p
    n = 0
    p = c_null_ptr
    status = cb_result_block_side(res%ptr, int(block - 1, c_int32_t), int(side - 1, c_int32_t), p, n)
    if (status /= CB_OK .or. .not. c_associated(p)) n = 0
    if (present(arcs)) then
      allocate(arcs(n))
      if (n > 0) then
        call c_f_pointer(p, view, [int(n)])
        arcs(:) = int(view(:) / 2) + 1
      end if
    end if
    if (present(reversed)) then
      allocate(reversed(n))
      if (n > 0) then
        call c_f_pointer(p, view, [int(n)])
        reversed(:) = mod(view(:), 2_c_int32_t) == 1
      end if
    end if
    call finish(status, res%ctx, "cbf_result_block_side", ierr, res%ptr)
  end subroutine cbf_result_block_side

  ! ---------------------------------------------------------------- the divisions --
  ! From CB_STAGE_DIVISIONS on (CB_ERR_USAGE before): an integer number of mesh intervals per
  ! segment (paper §7, Fig. 21, 22). A segment is a layout arc: segment i is arc i, 1-based
  ! like every number here. Each block is an m x n grid (opposite sides sum alike) or a
  ! transition block (each pair of opposite sides differs by one).

  ! How the search ended: status (CB_DIVISIONS_OPTIMAL, or CB_DIVISIONS_FEASIBLE when
  ! max_division_nodes or max_division_seconds stopped it), the objective (sum over segments
  ! of |n - target| / max(target, 1)) and its proved lower bound, the branch-and-bound nodes
  ! explored, and how many blocks are transition blocks and segments have n = 0. On failure
  ! status = -1 and the rest 0.
  subroutine cbf_result_divisions_summary(res, status, objective, bound, nodes, transition_blocks, &
                                          zero_segments, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: status, transition_blocks, zero_segments
    real(c_double), intent(out), optional :: objective, bound
    integer(c_int64_t), intent(out), optional :: nodes
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: st, t, z, call_status
    real(c_double) :: o, b
    integer(c_int64_t) :: n
    st = -1
    o = 0
    b = 0
    n = 0
    t = 0
    z = 0
    call_status = cb_result_divisions_summary(res%ptr, st, o, b, n, t, z)
    if (present(status)) status = int(st)
    if (present(objective)) objective = o
    if (present(bound)) bound = b
    if (present(nodes)) nodes = n
    if (present(transition_blocks)) transition_blocks = int(t)
    if (present(zero_segments)) zero_segments = int(z)
    call finish(call_status, res%ctx, "cbf_result_divisions_summary", ierr, res%ptr)
  end subroutine cbf_result_divisions_summary

  ! Arc number `arc`: its target (the metric length of the arc, the ideal number of
  ! intervals), that target rounded to the nearest integer, and n, the number solved for.
  ! On failure target = 0, rounded = n = -1.
  subroutine cbf_result_segment_divisions(res, arc, target, rounded, n, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: arc
    real(c_double), intent(out), optional :: target
    integer, intent(out), optional :: rounded, n
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: r, k, status
    real(c_double) :: t
    t = 0
    r = -1
    k = -1
    status = cb_result_segment_divisions(res%ptr, int(arc - 1, c_int32_t), t, r, k)
    if (present(target)) target = t
    if (present(rounded)) rounded = int(r)
    if (present(n)) n = int(k)
    call finish(status, res%ctx, "cbf_result_segment_divisions", ierr, res%ptr)
  end subroutine cbf_result_segment_divisions

  ! Block number `block`: n_sides(s), the sum of n over the arcs of its side s (1 to 4, as
  ! cbf_result_block_side), and whether it is a transition block. A grid block has
  ! n_sides(1) == n_sides(3) and n_sides(2) == n_sides(4). On failure n_sides = -1 and
  ! transition is false.
  subroutine cbf_result_block_divisions(res, block, n_sides, transition, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: block
    integer, intent(out), optional :: n_sides(4)
    logical, intent(out), optional :: transition
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: sides(4), t, status
    sides = -1
    t = 0
    status = cb_result_block_divisions(res%ptr, int(block - 1, c_int32_t), sides, t)
    if (present(n_sides)) n_sides = int(sides)
    if (present(transition)) transition = t /= 0
    call finish(status, res%ctx, "cbf_result_block_divisions", ierr, res%ptr)
  end subroutine cbf_result_block_divisions

  ! ---------------------------------------------------------------- the quad mesh --
  ! From CB_STAGE_MESH on (CB_ERR_USAGE before): a structured grid per grid block, six per
  ! transition block, none for a block collapsed to a line, conforming across the blocks and
  ! smoothed. Every number taken or given is 1-BASED (C's 0-based index + 1).

  ! How many vertices, quads and structured grids the mesh has, its irregular vertices
  ! (interior vertices of valence other than 4), and the least and mean scaled Jacobian of its
  ! quads (1 for a rectangle, > 0 for every quad). On failure the counts are 0 and the
  ! Jacobians 0.
  subroutine cbf_result_mesh_summary(res, n_vertices, n_quads, n_grids, irregular_vertices, &
                                     min_scaled_jacobian, mean_scaled_jacobian, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: n_vertices, n_quads, n_grids, irregular_vertices
    real(c_double), intent(out), optional :: min_scaled_jacobian, mean_scaled_jacobian
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: nv, nq, ng, ni, status
    real(c_double) :: least, mean
    nv = 0
    nq = 0
    ng = 0
    ni = 0
    least = 0
    mean = 0
    status = cb_result_mesh_summary(res%ptr, nv, nq, ng, ni, least, mean)
    if (present(n_vertices)) n_vertices = int(nv)
    if (present(n_quads)) n_quads = int(nq)
    if (present(n_grids)) n_grids = int(ng)
    if (present(irregular_vertices)) irregular_vertices = int(ni)
    if (present(min_scaled_jacobian)) min_scaled_jacobian = least
    if (present(mean_scaled_jacobian)) mean_scaled_jacobian = mean
    call finish(status, res%ctx, "cbf_result_mesh_summary", ierr, res%ptr)
  end subroutine cbf_result_mesh_summary

  ! The mesh contract's figures (the report's mesh keys of these names), in metric lengths: 1
  ! is one target size, every edge counted once.
  !   min_edge_metric_length: the shortest edge, leaving out those the input itself makes that
  !     short (both ends on pieces of the input that do not touch); >= 0.05.
  !   min_vertex_metric_distance: the closest two vertices joined by no edge, among those
  !     closer in the plane than 1/20 of the largest target size, the input's own left out
  !     likewise; +Infinity (C's HUGE_VAL, ieee_is_finite false; the report's null) when no
  !     two come that near, the usual case; >= 0.05 otherwise.
  !   max_neighbour_area_ratio: the largest ratio (>= 1, <= 10) of the areas of two quads
  !     sharing an edge, each over the target cell area h1 * h2 at its centre.
  !   max_edge_ratio: the largest over the quads of the longest edge over the shortest (>= 1).
  !   edge_metric_length_p05, _p50, _p95: percentiles of the edges' lengths by nearest rank
  !     (of the n sorted, the one at 0-based index nint(p * (n - 1))).
  !   edge_share_near_target: the share of edges (0 to 1) of length in [1/sqrt(2), sqrt(2)].
  ! On failure all are 0.
  subroutine cbf_result_mesh_figures(res, min_edge_metric_length, min_vertex_metric_distance, &
                                     max_neighbour_area_ratio, max_edge_ratio, edge_metric_length_p05, &
                                     edge_metric_length_p50, edge_metric_length_p95, edge_share_near_target, ierr)
    type(cbf_result), intent(in) :: res
    real(c_double), intent(out), optional :: min_edge_metric_length, min_vertex_metric_distance, &
                                             max_neighbour_area_ratio, max_edge_ratio, edge_metric_length_p05, &
                                             edge_metric_length_p50, edge_metric_length_p95, edge_share_near_target
    integer, intent(out), optional :: ierr
    integer(c_int32_t) :: status
    real(c_double) :: edge, vertices, area_ratio, edge_ratio, p05, p50, p95, share
    edge = 0
    vertices = 0
    area_ratio = 0
    edge_ratio = 0
    p05 = 0
    p50 = 0
    p95 = 0
    share = 0
    status = cb_result_mesh_figures(res%ptr, edge, vertices, area_ratio, edge_ratio, p05, p50, p95, share)
    if (present(min_edge_metric_length)) min_edge_metric_length = edge
    if (present(min_vertex_metric_distance)) min_vertex_metric_distance = vertices
    if (present(max_neighbour_area_ratio)) max_neighbour_area_ratio = area_ratio
    if (present(max_edge_ratio)) max_edge_ratio = edge_ratio
    if (present(edge_metric_length_p05)) edge_metric_length_p05 = p05
    if (present(edge_metric_length_p50)) edge_metric_length_p50 = p50
    if (present(edge_metric_length_p95)) edge_metric_length_p95 = p95
    if (present(edge_share_near_target)) edge_share_near_target = share
    call finish(status, res%ctx, "cbf_result_mesh_figures", ierr, res%ptr)
  end subroutine cbf_result_mesh_figures

  ! The quad mesh, copied:
  !   xy(2, n_vertices): vertex v at xy(:, v);
  !   quads(4, n_quads): the 1-BASED vertex numbers (columns of xy) of each quad,
  !     counter-clockwise;
  !   quad_block(n_quads): the 1-BASED block number (cbf_result_block) of each quad.
  ! On failure all are allocated empty.
  subroutine cbf_result_quad_mesh(res, xy, quads, quad_block, ierr)
    type(cbf_result), intent(in) :: res
    real(c_double), allocatable, intent(out), optional :: xy(:, :)
    integer, allocatable, intent(out), optional :: quads(:, :)
    integer, allocatable, intent(out), optional :: quad_block(:)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pxy, pq, pb
    integer(c_int32_t) :: nv, nq, status
    integer(c_int32_t), pointer :: view(:)
    pxy = c_null_ptr
    pq = c_null_ptr
    pb = c_null_ptr
    nv = 0
    nq = 0
    status = cb_result_quad_mesh(res%ptr, pxy, nv, pq, pb, nq)
    if (status /= CB_OK) then
      nv = 0
      nq = 0
    end if
    if (present(xy)) call copy_points(pxy, nv, xy)
    if (present(quads)) call copy_indices(pq, 4, nq, quads, index_plain)
    if (present(quad_block)) then
      if (.not. c_associated(pb)) nq = 0
      allocate(quad_block(nq))
      if (nq > 0) then
        call c_f_pointer(pb, view, [int(nq)])
        quad_block(:) = int(view(:)) + 1
      end if
    end if
    call finish(status, res%ctx, "cbf_result_quad_mesh", ierr, res%ptr)
  end subroutine cbf_result_quad_mesh

  ! Grid number i (1-BASED, 1 to n_grids; PLOT3D block i): the block it meshes (1-BASED), its
  ! patch (1 for a grid block, 1 to 6 for the patches of a transition block), ni x nj quads,
  ! and its (ni + 1) x (nj + 1) points, copied: vertices(i, j) the 1-BASED mesh vertex number
  ! (a column of cbf_result_quad_mesh's xy) and xy(:, i, j) its x and y, where (i, j), from
  ! (1, 1) to (ni + 1, nj + 1), is C's point (i - 1, j - 1). In a grid block ni is n_sides(1)
  ! and nj n_sides(2) (cbf_result_block_divisions): (i, 1) runs along side 1 from corners(1),
  ! (1, j) along side 4 backwards, from corners(1) to corners(4). On failure block = patch =
  ! 0, ni = nj = 0 and the arrays are allocated empty.
  subroutine cbf_result_grid(res, i, block, patch, ni, nj, vertices, xy, ierr)
    type(cbf_result), intent(in) :: res
    integer, intent(in) :: i
    integer, intent(out), optional :: block, patch, ni, nj
    integer, allocatable, intent(out), optional :: vertices(:, :)
    real(c_double), allocatable, intent(out), optional :: xy(:, :, :)
    integer, intent(out), optional :: ierr
    type(c_ptr) :: pv, pxy
    integer(c_int32_t) :: b, p, cni, cnj, status
    integer(c_int32_t), pointer :: view_v(:, :)
    real(c_double), pointer :: view_xy(:, :, :)
    integer :: rows, columns
    pv = c_null_ptr
    pxy = c_null_ptr
    b = -1
    p = -1
    cni = -1
    cnj = -1
    status = cb_result_grid(res%ptr, int(i - 1, c_int32_t), b, p, cni, cnj, pv, pxy)
    if (status /= CB_OK) then
      cni = -1
      cnj = -1
    end if
    if (present(block)) block = int(b) + 1
    if (present(patch)) patch = int(p) + 1
    if (present(ni)) ni = max(int(cni), 0)
    if (present(nj)) nj = max(int(cnj), 0)
    ! The points: (ni + 1, nj + 1), or none on failure.
    rows = int(cni) + 1
    columns = int(cnj) + 1
    if (present(vertices)) then
      if (c_associated(pv) .and. rows > 0 .and. columns > 0) then
        call c_f_pointer(pv, view_v, [rows, columns])
        allocate(vertices(rows, columns))
        vertices(:, :) = int(view_v(:, :)) + 1
      else
        allocate(vertices(0, 0))
      end if
    end if
    if (present(xy)) then
      if (c_associated(pxy) .and. rows > 0 .and. columns > 0) then
        call c_f_pointer(pxy, view_xy, [2, rows, columns])
        allocate(xy(2, rows, columns))
        xy(:, :, :) = view_xy(:, :, :)
      else
        allocate(xy(2, 0, 0))
      end if
    end if
    call finish(status, res%ctx, "cbf_result_grid", ierr, res%ptr)
  end subroutine cbf_result_grid

  ! The structured grids as a formatted 2-D PLOT3D multiblock file's text (whole, no iblank):
  ! the number of grids, "ni+1 nj+1" per grid, then per grid all its x then all its y, i
  ! fastest; PLOT3D block g is grid g of cbf_result_grid. "" on failure.
  function cbf_result_plot3d(res, ierr) result(text)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_plot3d(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_plot3d", ierr, res%ptr)
  end function cbf_result_plot3d

  ! The block connectivity beside the PLOT3D file, as text (format in the README): for every
  ! side of every grid its runs of edges, each shared with a run of another grid's side or
  ! on a boundary loop; grid, side and point numbers 1-based as PLOT3D's. "" on failure.
  function cbf_result_connectivity(res, ierr) result(text)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_connectivity(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_connectivity", ierr, res%ptr)
  end function cbf_result_connectivity

  ! The quad mesh as an SU2 native mesh file's text: NDIME= 2, NELEM= the quads (type 9, C's
  ! 0-based vertex numbers), NPOIN= the points, NMARK= a marker per loop, then per feature,
  ! MARKER_TAG= its name (cbf_geometry_loop_name), its edges as lines (type 3). "" on failure.
  function cbf_result_su2(res, ierr) result(text)
    type(cbf_result), intent(in) :: res
    integer, intent(out), optional :: ierr
    character(len=:), allocatable :: text
    type(c_ptr) :: p
    integer(c_size_t) :: n
    integer(c_int32_t) :: status
    p = c_null_ptr
    n = 0
    status = cb_result_su2(res%ptr, p, n)
    if (status /= CB_OK) p = c_null_ptr
    text = from_c(p, n)
    call finish(status, res%ctx, "cbf_result_su2", ierr, res%ptr)
  end function cbf_result_su2

end module crossblock
