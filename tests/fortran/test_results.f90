! Results from Fortran (design §3, §7): cb_options and its defaults, cbf_decompose until the
! geometry stage, every result accessor of this version (stage, geometry, report, SVG; the
! triangulation, its adjacency, MSH and VTK once that stage runs; the cross-field's counts,
! singularities, corners and crosses, 1-based, with Poincare-Hopf; the layout's counts, nodes,
! arcs, blocks and block sides, 1-based, chained corner to corner; the divisions' summary, per
! arc and per block, 1-based, every block a grid or a transition; the quad mesh's summary, quads,
! grids and files, 1-based, the grids agreeing with the quads), a progress callback that
! goes on or cancels, a metric callback, the version, and the raw cb_* interfaces with their
! 0-based indices. Run: fortran_results examples/geometries
module callbacks
  use, intrinsic :: iso_c_binding, only: c_double, c_f_pointer, c_int32_t, c_ptr
  implicit none
  private
  public :: progress_log, log_progress, cancel_progress, metric

  type, bind(C) :: progress_log
    integer(c_int32_t) :: calls = 0
    integer(c_int32_t) :: last_stage = -1
    real(c_double) :: last_fraction = -1
  end type progress_log

contains

  function log_progress(user, stage, fraction) bind(C) result(stop_now)
    type(c_ptr), value :: user
    integer(c_int32_t), value :: stage
    real(c_double), value :: fraction
    integer(c_int32_t) :: stop_now
    type(progress_log), pointer :: log
    call c_f_pointer(user, log)
    log%calls = log%calls + 1
    log%last_stage = stage
    log%last_fraction = fraction
    stop_now = 0
  end function log_progress

  function cancel_progress(user, stage, fraction) bind(C) result(stop_now)
    type(c_ptr), value :: user
    integer(c_int32_t), value :: stage
    real(c_double), value :: fraction
    integer(c_int32_t) :: stop_now
    stop_now = log_progress(user, stage, fraction) + 1
  end function cancel_progress

  ! Finer near the axes, h1 along x.
  function metric(user, x, y, z, h1, h2, angle_deg) bind(C) result(status)
    type(c_ptr), value :: user
    real(c_double), value :: x, y, z
    real(c_double), intent(out) :: h1, h2, angle_deg
    integer(c_int32_t) :: status
    type(progress_log), pointer :: log
    call c_f_pointer(user, log)
    log%calls = log%calls + 1
    h1 = 0.05_c_double * (1 + abs(x))
    h2 = 0.05_c_double * (1 + abs(y))
    angle_deg = z ! a planar domain has z = 0: h1 runs along x
    status = 0
  end function metric

end module callbacks

program test_results
  use, intrinsic :: iso_c_binding, only: c_associated, c_char, c_double, c_f_pointer, c_funloc, &
                                         c_int32_t, c_int64_t, c_loc, c_null_char, c_null_funptr, &
                                         c_null_ptr, c_ptr, c_size_t, c_sizeof
  use crossblock
  use checks
  use callbacks
  implicit none

  integer(c_int64_t), target, save :: buffer(262144) ! 2 MiB: every test here shares it, none resets it
  type(cbf_context) :: ctx
  character(len=:), allocatable :: dir
  integer :: ierr

  dir = geometry_dir()
  call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer), ierr)
  call check_status(ierr, CB_OK, "create a fixed context")
  if (ierr /= CB_OK) call finish("fortran_results")

  call test_version()
  call test_options()
  call test_decompose_and_accessors()
  call test_options_override()
  call test_progress()
  call test_metric_fn()
  call test_triangulation()
  call test_field_before_the_stage()
  call test_field("square.cbg", 1, 0, 0, 4)
  call test_field("disk.cbg", 1, 4, 0, 0)
  call test_field("square_hole.cbg", 0, 0, 4, -1)
  call test_layout_before_the_stage()
  call test_layout("square.cbg", 1)
  call test_layout("lshape.cbg", 2)
  call test_layout("disk.cbg", 5)
  call test_layout("naca0012.cbg", -1)
  call test_layout("feature.cbg", -1)
  call test_divisions_before_the_stage()
  call test_divisions("square.cbg")
  call test_divisions("lshape.cbg")
  call test_divisions("disk.cbg")
  call test_divisions("naca0012.cbg")
  call test_divisions("feature.cbg")
  call test_mesh_before_the_stage()
  call test_mesh("square.cbg")
  call test_mesh("lshape.cbg")
  call test_mesh("disk.cbg")
  call test_mesh("square_hole.cbg")
  call test_mesh("naca0012.cbg")
  call test_mesh("feature.cbg")
  call test_mesh_figures("square.cbg")
  call test_mesh_figures("lshape.cbg")
  call test_mesh_figures("disk.cbg")
  call test_mesh_figures("square_hole.cbg")
  call test_mesh_figures("naca0012.cbg")
  call test_mesh_figures("feature.cbg")
  call test_mesh_smoothing_option()
  call test_raw_interfaces()

  call cbf_context_destroy(ctx)
  deallocate(dir) ! a main program's allocatables outlive it: leak checkers would complain
  call finish("fortran_results")

contains

  subroutine test_version()
    call check(cbf_version_number() == CB_VERSION_NUMBER, "the library's version is the module's")
    call check(cbf_version_string() == CB_VERSION_STRING, "the version string too")
    call check(CB_VERSION_NUMBER == CB_VERSION_MAJOR * 10000 + CB_VERSION_MINOR * 100 + CB_VERSION_PATCH, &
               "CB_VERSION_NUMBER from its parts")
  end subroutine test_version

  subroutine test_options()
    type(cb_options) :: o
    call check(o%struct_size == 0, "an uninitialised cb_options has struct_size 0")
    call cbf_options_init(o, ierr)
    call check_status(ierr, CB_OK, "options init")
    call check(o%struct_size == c_sizeof(o), "struct_size is c_sizeof(options)")
    call check(o%until == CB_STAGE_MESH, "default until: mesh")
    call check(o%smooth_iterations == 3, "default smoothing: 3")
    call check(o%size == 0 .and. o%w1 == -1 .and. o%w2 == -1, "default size 0, w1 -1, w2 -1")
    call check(o%min_angle_deg == 28, "default min angle 28")
    call check(o%max_vertices == 50000000_c_int64_t, "default max vertices 50000000")
    call check(o%max_division_nodes == 200000_c_int64_t, "default max division nodes 200000")
    call check(o%max_division_seconds == 0, "default max division seconds 0 (none)")
    call check(o%mesh_smoothing_sweeps == 20, "default mesh smoothing sweeps 20")
    call check(.not. c_associated(o%progress_user), "no progress user")
  end subroutine test_options

  subroutine test_decompose_and_accessors()
    type(cbf_geometry) :: g, from_result
    type(cbf_result) :: r
    character(len=:), allocatable :: json, svg
    real(c_double), allocatable :: a(:, :), b(:, :)
    integer :: loops, corners, loops_r, corners_r
    call cbf_geometry_load(ctx, dir // "/naca0012.cbg", g, ierr)
    call check_status(ierr, CB_OK, "load naca0012")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_OK, "decompose until geometry")
    call check(c_associated(r%ptr), "a result")
    call check(cbf_result_stage(r) == CB_STAGE_GEOMETRY, "the stage completed is geometry")

    call cbf_result_geometry(r, from_result, ierr)
    call check_status(ierr, CB_OK, "the result's geometry")
    call cbf_geometry_counts(g, loops=loops, corners=corners)
    call cbf_geometry_counts(from_result, loops=loops_r, corners=corners_r)
    call check(loops == loops_r .and. corners == corners_r, "the same counts")
    call cbf_geometry_loop(g, 2, a)
    call cbf_geometry_loop(from_result, 2, b)
    call check(size(a, 2) == size(b, 2), "the aerofoil has the same points")
    if (size(a, 2) == size(b, 2)) call check(all(a == b), "bit for bit")

    json = cbf_result_report(r, ierr)
    call check_status(ierr, CB_OK, "report")
    call check(json(1:1) == "{" .and. json(len(json) - 1:) == "}" // new_line("a"), &
               "the report is one JSON object and a new line")
    call check(index(json, '"status": "ok"') > 0, "status ok")
    call check(index(json, '"crossblock_version": "' // CB_VERSION_STRING // '"') > 0, "the version")
    call check(index(json, '"input": "' // dir // '/naca0012.cbg"') > 0, "the input")
    call check(index(json, '"loops": 2') > 0 .and. index(json, '"corners": 5') > 0, "loops and corners")
    call check(index(json, '"target_size": 0.1') > 0, "the target size")
    call check(index(json, '"triangulation"') == 0, "no key for a stage that did not run")

    svg = cbf_result_svg(r, ierr)
    call check_status(ierr, CB_OK, "svg")
    call check(index(svg, "<svg") == 1, "the picture starts with <svg")
    call check(index(svg, "</svg>") > len(svg) - 10, "and ends with </svg>")
    call check(len(svg) > 1000, "a picture of an aerofoil is more than 1000 characters")
  end subroutine test_decompose_and_accessors

  subroutine test_options_override()
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    type(cb_options) :: o
    character(len=:), allocatable :: json
    call cbf_geometry_load(ctx, dir // "/square.cbg", g)
    call cbf_options_init(o)
    o%until = CB_STAGE_GEOMETRY
    o%size = 0.5_c_double
    o%w1 = 10
    call cbf_decompose(ctx, g, r, o, ierr=ierr)
    call check_status(ierr, CB_OK, "decompose with options")
    json = cbf_result_report(r)
    call check(index(json, '"target_size": 0.5') > 0, "the size option is in the report")
    call check(index(json, '"w1": 10') > 0, "w1 too")
    ! until= overrides options%until.
    o%until = CB_STAGE_MESH
    call cbf_decompose(ctx, g, r, o, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_OK, "until= overrides options%until")
  end subroutine test_options_override

  subroutine test_progress()
    type(progress_log), target, save :: log
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    type(cb_options) :: o
    call cbf_geometry_load(ctx, dir // "/disk.cbg", g)
    call cbf_options_init(o)
    o%until = CB_STAGE_GEOMETRY
    o%progress = c_funloc(log_progress)
    o%progress_user = c_loc(log)
    call cbf_decompose(ctx, g, r, o, ierr=ierr)
    call check_status(ierr, CB_OK, "decompose with a progress callback")
    call check(log%calls >= 1, "the callback was called")
    call check(log%last_stage == CB_STAGE_GEOMETRY .and. log%last_fraction == 1, "geometry, done")
    log = progress_log()
    o%progress = c_funloc(cancel_progress)
    call cbf_decompose(ctx, g, r, o, ierr=ierr)
    call check_status(ierr, CB_ERR_CANCELLED, "a callback that cancels")
    call check(log%calls == 1, "called once, then stopped")
    call check(.not. c_associated(r%ptr), "no result")
    call check(index(cbf_context_errmsg(ctx), "cancel") > 0, "the message says cancelled")
    o%progress = c_null_funptr
  end subroutine test_progress

  subroutine test_metric_fn()
    type(progress_log), target, save :: log
    type(cbf_geometry) :: g, parsed
    type(cbf_result) :: r
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 2d0, 0d0, 2d0, 1d0, 0d0, 1d0], [2, 4]))
    call cbf_geometry_set_metric_fn(g, metric, c_loc(log), ierr)
    call check_status(ierr, CB_OK, "set a Fortran metric function")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_OK, "decompose with it (validates the built geometry)")
    call cbf_geometry_set_metric_fn(g, ierr=ierr)
    call check_status(ierr, CB_OK, "clear it")
    call cbf_geometry_parse(ctx, "crossblock 1" // new_line("a") // "rect 0 0 1 1", parsed)
    call cbf_geometry_set_metric_fn(parsed, metric, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "not on a parsed geometry")
  end subroutine test_metric_fn

  ! The triangulation with 1-based numbers: before the stage CB_ERR_USAGE; after it, if this
  ! version implements it, a valid mesh of the domain seen from Fortran.
  subroutine test_triangulation()
    type(cbf_geometry) :: g
    type(cbf_result) :: r, geometry_only
    real(c_double), allocatable :: xy(:, :), loop(:, :)
    integer, allocatable :: t(:, :), nb(:, :), tags(:, :)
    character(len=:), allocatable :: text
    real(c_double) :: area, total, a
    integer :: k, i, u, nt, bad_area, bad_neighbour, bad_boundary
    call cbf_geometry_load(ctx, dir // "/feature.cbg", g)
    call cbf_decompose(ctx, g, geometry_only, until=CB_STAGE_GEOMETRY)
    call cbf_result_triangles(geometry_only, xy, t, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no triangles at the geometry stage")
    call check(size(xy, 2) == 0 .and. size(t, 2) == 0, "and empty arrays")
    call cbf_result_triangle_adjacency(geometry_only, nb, tags, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no adjacency at the geometry stage")
    text = cbf_result_msh(geometry_only, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no MSH at the geometry stage")
    text = cbf_result_vtk(geometry_only, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no VTK at the geometry stage")

    call cbf_decompose(ctx, g, r, until=CB_STAGE_TRIANGULATE, ierr=ierr)
    if (ierr == CB_ERR_NOT_IMPLEMENTED) then
      call check(index(cbf_context_errmsg(ctx), "not implemented") > 0, "triangulate: not implemented yet")
      return
    end if
    call check_status(ierr, CB_OK, "decompose until triangulate")
    if (ierr /= CB_OK) return
    call check(cbf_result_stage(r) == CB_STAGE_TRIANGULATE, "the stage completed is triangulate")
    call cbf_result_triangles(r, xy, t, ierr)
    call check_status(ierr, CB_OK, "triangles")
    nt = size(t, 2)
    call check(size(xy, 1) == 2 .and. size(t, 1) == 3 .and. nt > 0, "xy(2, nv) and triangles(3, nt)")
    call check(all(t >= 1 .and. t <= size(xy, 2)), "vertex numbers are 1-based columns of xy")
    call cbf_geometry_loop(g, 1, loop)
    call check(size(xy, 2) >= size(loop, 2), "at least the input's points")
    if (size(xy, 2) >= size(loop, 2)) call check(all(xy(:, 1:size(loop, 2)) == loop), "the input's points first")
    call cbf_geometry_measures(g, area=area)
    total = 0
    bad_area = 0
    do k = 1, nt
      a = (xy(1, t(2, k)) - xy(1, t(1, k))) * (xy(2, t(3, k)) - xy(2, t(1, k))) &
          - (xy(2, t(2, k)) - xy(2, t(1, k))) * (xy(1, t(3, k)) - xy(1, t(1, k)))
      if (a <= 0) bad_area = bad_area + 1
      total = total + a / 2
    end do
    call check(bad_area == 0, "every triangle counter-clockwise")
    call check(abs(total - area) <= 1e-9_c_double * area, "the triangles cover the domain's area")

    call cbf_result_triangle_adjacency(r, nb, tags, ierr)
    call check_status(ierr, CB_OK, "adjacency")
    call check(all(shape(nb) == [3, nt]) .and. all(shape(tags) == [3, nt]), "adjacency is (3, nt)")
    bad_neighbour = 0
    bad_boundary = 0
    do k = 1, nt
      do i = 1, 3
        u = nb(i, k)
        if (u < 0 .or. u > nt) then
          bad_neighbour = bad_neighbour + 1
        else if (u > 0) then
          if (.not. any(nb(:, u) == k)) bad_neighbour = bad_neighbour + 1
        else if (tags(i, k) /= 1) then
          bad_boundary = bad_boundary + 1 ! feature.cbg has one loop: every boundary edge is on loop 1
        end if
      end do
    end do
    call check(bad_neighbour == 0, "neighbours are 1-based and mutual")
    call check(bad_boundary == 0, "boundary edges (neighbour 0) carry loop 1")
    call check(all(tags >= -1 .and. tags <= 1), "tags: 0, loop 1, or feature 1 as -1")
    call check(count(tags == -1) > 0 .and. modulo(count(tags == -1), 2) == 0, &
               "feature 1 (-1) on both triangles of each of its edges")

    text = cbf_result_msh(r, ierr)
    call check_status(ierr, CB_OK, "MSH")
    call check(index(text, "$MeshFormat" // new_line("a") // "4.1") == 1, "MSH 4.1")
    text = cbf_result_vtk(r, ierr)
    call check_status(ierr, CB_OK, "VTK")
    call check(index(text, "# vtk DataFile") == 1, "legacy VTK")
    call check(index(cbf_result_report(r), '"triangulation"') > 0, "the report has the triangulation")
  end subroutine test_triangulation

  ! Before the field stage every field accessor is CB_ERR_USAGE, and the outs say "nothing".
  subroutine test_field_before_the_stage()
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: theta(:), frames(:, :, :)
    integer :: ns, nc, chi, k, t, v, n_c
    real(c_double) :: x, angle
    call cbf_geometry_load(ctx, dir // "/square.cbg", g)
    call cbf_decompose(ctx, g, r, until=CB_STAGE_TRIANGULATE, ierr=ierr)
    call check_status(ierr, CB_OK, "decompose the square until triangulate")
    if (ierr /= CB_OK) return
    ns = 7
    call cbf_result_field_counts(r, ns, nc, chi, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no field counts at the triangulate stage")
    call check(ns == 0 .and. nc == 0 .and. chi == 0, "and zero counts")
    call check(index(cbf_context_errmsg(ctx), "field stage") > 0, "the message names the field stage")
    call cbf_result_singularity(r, 1, k, x=x, triangle=t, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no singularity at the triangulate stage")
    call check(t == 0, "and triangle 0 (none)")
    call cbf_result_field_corner(r, 1, v, angle, n_c, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no field corner at the triangulate stage")
    call check(v == 0, "and vertex 0 (none)")
    call cbf_result_crosses(r, theta, frames, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no crosses at the triangulate stage")
    call check(size(theta) == 0 .and. size(frames, 3) == 0, "and empty arrays")
  end subroutine test_field_before_the_stage

  ! The field of an example, seen from Fortran: counts (chi, singularities with k = -1 and
  ! +1, field corners with n_c = 1; -1 means "any number"), Poincare-Hopf, 1-based triangle
  ! and vertex numbers that agree with cbf_result_triangles, out-of-range numbers, the crosses.
  ! A heap context of its own: a field needs more than the fixed megabyte of the others.
  subroutine test_field(name, chi_expected, negative, positive, corners_n1)
    character(len=*), intent(in) :: name
    integer, intent(in) :: chi_expected, negative, positive, corners_n1
    real(c_double), parameter :: pi = 3.14159265358979323846_c_double
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :), theta(:), frames(:, :, :)
    integer, allocatable :: t(:, :)
    integer :: ns, nc, chi, i, k, tri, v, n_c, sum_k, sum_corners, bad, n_minus, n_plus, n_one
    real(c_double) :: x, y, z, angle, cx, cy
    character(len=:), allocatable :: json
    if (.not. decomposed(heap, name, CB_STAGE_FIELD, g, r, name // ": decompose until field")) return
    call check(cbf_result_stage(r) == CB_STAGE_FIELD, name // ": the stage completed is field")
    call cbf_result_triangles(r, xy, t)
    call cbf_result_field_counts(r, ns, nc, chi, ierr)
    call check_status(ierr, CB_OK, name // ": field counts")
    call check(chi == chi_expected, name // ": the Euler characteristic")

    ! Singularities 1..ns: k, the centroid of a 1-based triangle.
    sum_k = 0
    bad = 0
    n_minus = 0
    n_plus = 0
    do i = 1, ns
      call cbf_result_singularity(r, i, k, x, y, z, tri, ierr)
      if (ierr /= CB_OK .or. tri < 1 .or. tri > size(t, 2)) then
        bad = bad + 1
        cycle
      end if
      cx = sum(xy(1, t(:, tri))) / 3
      cy = sum(xy(2, t(:, tri))) / 3
      if (abs(x - cx) > 1e-12_c_double * (1 + abs(cx)) .or. abs(y - cy) > 1e-12_c_double * (1 + abs(cy)) &
          .or. z /= 0) bad = bad + 1
      sum_k = sum_k + k
      if (k == -1) n_minus = n_minus + 1
      if (k == 1) n_plus = n_plus + 1
    end do
    call check(bad == 0, name // ": each singularity at the centroid of its 1-based triangle")
    call check(n_minus == negative .and. n_plus == positive .and. ns == negative + positive, &
               name // ": the singularities expected")

    ! Corners 1..nc: 1-based vertices, angles, n_c; then Poincare-Hopf (design §5).
    sum_corners = 0
    bad = 0
    n_one = 0
    do i = 1, nc
      call cbf_result_field_corner(r, i, v, angle, n_c, ierr)
      if (ierr /= CB_OK .or. v < 1 .or. v > size(xy, 2) .or. .not. (angle > 0 .and. angle <= 360)) &
          bad = bad + 1
      sum_corners = sum_corners + (2 - n_c)
      if (n_c == 1) then
        n_one = n_one + 1
        if (abs(angle - 90) > 1e-9_c_double) bad = bad + 1
      end if
    end do
    call check(bad == 0, name // ": field corners at 1-based vertices, with their angles")
    if (corners_n1 >= 0) call check(n_one == corners_n1, name // ": the corners with n_c = 1")
    call check(-sum_k + sum_corners == 4 * chi, name // ": Poincare-Hopf, -sum k + sum (2 - n_c) = 4 chi")
    json = cbf_result_report(r)
    call check(index(json, '"poincare_hopf_ok": true') > 0, name // ": the report agrees")

    ! Out of range, on both sides.
    call cbf_result_singularity(r, ns + 1, k, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": singularity ns + 1 does not exist")
    call check(index(cbf_context_errmsg(heap), "out of range") > 0, name // ": the message says out of range")
    call cbf_result_singularity(r, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": singularity 0 does not exist (1-based)")
    call cbf_result_field_corner(r, nc + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": corner nc + 1 does not exist")

    ! Crosses: one per vertex, in [0, pi/2), planar frames.
    call cbf_result_crosses(r, theta, frames, ierr)
    call check_status(ierr, CB_OK, name // ": crosses")
    call check(size(theta) == size(xy, 2) .and. all(shape(frames) == [3, 3, size(xy, 2)]), &
               name // ": theta(nv) and frames(3, 3, nv)")
    call check(all(theta >= 0 .and. theta < pi / 2), name // ": theta in [0, pi/2)")
    call check(all(frames(1, 1, :) == 1 .and. frames(2, 1, :) == 0 .and. frames(3, 1, :) == 0) .and. &
               all(frames(1, 2, :) == 0 .and. frames(2, 2, :) == 1 .and. frames(3, 2, :) == 0) .and. &
               all(frames(1, 3, :) == 0 .and. frames(2, 3, :) == 0 .and. frames(3, 3, :) == 1), &
               name // ": planar frames are u = x, v = y, n = z")
    call cbf_context_destroy(heap)
  end subroutine test_field

  ! Before the layout stage every layout accessor is CB_ERR_USAGE, and the outs say "nothing".
  subroutine test_layout_before_the_stage()
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :)
    integer, allocatable :: arcs(:)
    logical, allocatable :: reversed(:)
    integer :: nodes, kind, ref, from, to, corners(4)
    real(c_double) :: x, area
    if (.not. decomposed(heap, "square.cbg", CB_STAGE_FIELD, g, r, "decompose the square until field")) return
    nodes = 7
    call cbf_result_layout_counts(r, nodes=nodes, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no layout counts at the field stage")
    call check(nodes == 0, "and zero counts")
    call check(index(cbf_context_errmsg(heap), "layout stage") > 0, "the message names the layout stage")
    call cbf_result_layout_node(r, 1, kind, x, ref=ref, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no layout node at the field stage")
    call check(kind == -1 .and. ref == 0, "and kind -1, ref 0 (none)")
    call cbf_result_layout_arc(r, 1, kind, ref, from, to, xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no layout arc at the field stage")
    call check(from == 0 .and. to == 0 .and. size(xy, 2) == 0, "and nodes 0, no points")
    call cbf_result_block(r, 1, corners, area, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no block at the field stage")
    call check(all(corners == 0) .and. area == 0, "and corners 0")
    call cbf_result_block_side(r, 1, 1, arcs, reversed, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no block side at the field stage")
    call check(size(arcs) == 0 .and. size(reversed) == 0, "and empty arrays")
    call cbf_context_destroy(heap)
  end subroutine test_layout_before_the_stage

  ! The layout of an example, seen from Fortran: 1-based node, arc and block numbers that hold
  ! together (arcs from node to node, sides from corner to corner), areas summing to the
  ! domain's, out-of-range numbers refused, and the raw interfaces' 0-based equivalents.
  ! blocks_expected -1: any number.
  subroutine test_layout(name, blocks_expected)
    character(len=*), intent(in) :: name
    integer, intent(in) :: blocks_expected
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :), node_xy(:, :)
    integer, allocatable :: arc_from(:), arc_to(:), arc_kind(:), arcs(:), uses(:)
    logical, allocatable :: reversed(:)
    integer :: nodes, narcs, blocks, separatrices, t_junctions, ns, nc, loops, features
    integer :: i, s, j, kind, ref, node, corners(4), bad_nodes, bad_arcs, bad_sides, bad_uses
    real(c_double) :: x, y, z, area, total, domain_area
    integer(c_int32_t) :: raw_corners(4), raw_n, raw_from, raw_to, raw_kind, raw_ref
    type(c_ptr) :: raw_side, raw_xy
    integer(c_int32_t), pointer :: entries(:)
    character(len=:), allocatable :: json
    if (.not. decomposed(heap, name, CB_STAGE_LAYOUT, g, r, name // ": decompose until layout")) return
    call check(cbf_result_stage(r) == CB_STAGE_LAYOUT, name // ": the stage completed is layout")
    call cbf_result_layout_counts(r, nodes, narcs, blocks, separatrices, t_junctions, ierr)
    call check_status(ierr, CB_OK, name // ": layout counts")
    call check(nodes > 0 .and. narcs > 0 .and. blocks > 0 .and. t_junctions <= separatrices, &
               name // ": nodes, arcs, blocks")
    if (blocks_expected >= 0) call check(blocks == blocks_expected, name // ": the blocks expected")
    json = cbf_result_report(r)
    call check(index(json, '"blocks_valid": true') > 0, name // ": the report says the blocks are valid")
    call cbf_result_field_counts(r, ns, nc)
    call cbf_geometry_counts(g, loops=loops, features=features)
    call cbf_geometry_measures(g, area=domain_area)

    ! Nodes 1..nodes: a kind and a 1-based ref of that kind, z = 0.
    allocate(node_xy(2, nodes))
    bad_nodes = 0
    do i = 1, nodes
      call cbf_result_layout_node(r, i, kind, x, y, z, ref, ierr)
      node_xy(:, i) = [x, y]
      if (ierr /= CB_OK .or. z /= 0) then
        bad_nodes = bad_nodes + 1
      else if (kind == CB_NODE_SINGULARITY) then
        if (ref < 1 .or. ref > ns) bad_nodes = bad_nodes + 1
      else if (kind == CB_NODE_CORNER) then
        if (ref < 1 .or. ref > nc) bad_nodes = bad_nodes + 1
      else if (kind == CB_NODE_LANDING .or. kind == CB_NODE_T_JUNCTION) then
        if (ref < 1 .or. ref > separatrices) bad_nodes = bad_nodes + 1
      else
        bad_nodes = bad_nodes + 1
      end if
    end do
    call check(bad_nodes == 0, name // ": nodes with kinds and 1-based refs")

    ! Arcs 1..narcs: 1-based refs and end nodes, a polyline xy(2, n) from one to the other.
    allocate(arc_from(narcs), arc_to(narcs), arc_kind(narcs))
    bad_arcs = 0
    do i = 1, narcs
      call cbf_result_layout_arc(r, i, arc_kind(i), ref, arc_from(i), arc_to(i), xy, ierr)
      if (ierr /= CB_OK .or. size(xy, 1) /= 2 .or. size(xy, 2) < 2) then
        bad_arcs = bad_arcs + 1
        cycle
      end if
      if (arc_from(i) < 1 .or. arc_from(i) > nodes .or. arc_to(i) < 1 .or. arc_to(i) > nodes) then
        bad_arcs = bad_arcs + 1
        cycle
      end if
      if (any(xy(:, 1) /= node_xy(:, arc_from(i))) .or. any(xy(:, size(xy, 2)) /= node_xy(:, arc_to(i)))) &
          bad_arcs = bad_arcs + 1
      select case (arc_kind(i))
      case (CB_ARC_BOUNDARY)
        if (ref < 1 .or. ref > loops) bad_arcs = bad_arcs + 1
      case (CB_ARC_FEATURE)
        if (ref < 1 .or. ref > features) bad_arcs = bad_arcs + 1
      case (CB_ARC_INTERIOR)
        if (ref < 1 .or. ref > separatrices) bad_arcs = bad_arcs + 1
      case default
        bad_arcs = bad_arcs + 1
      end select
    end do
    call check(bad_arcs == 0, name // ": arcs from node to node, with kinds and 1-based refs")

    ! Blocks: side s chains from corners(s) to corners(mod(s, 4) + 1); each boundary arc is run
    ! once forward, each interior or feature arc once each way; the areas sum to the domain's.
    allocate(uses(narcs))
    uses = 0
    bad_sides = 0
    total = 0
    do i = 1, blocks
      call cbf_result_block(r, i, corners, area, ierr)
      call check_status(ierr, CB_OK, name // ": block")
      if (any(corners < 1) .or. any(corners > nodes) .or. .not. (area > 0)) bad_sides = bad_sides + 1
      total = total + area
      do s = 1, 4
        call cbf_result_block_side(r, i, s, arcs, reversed, ierr)
        if (ierr /= CB_OK .or. size(arcs) < 1 .or. size(arcs) /= size(reversed)) then
          bad_sides = bad_sides + 1
          cycle
        end if
        node = corners(s)
        do j = 1, size(arcs)
          if (arcs(j) < 1 .or. arcs(j) > narcs) then
            bad_sides = bad_sides + 1
            exit
          end if
          if (reversed(j)) then
            if (arc_to(arcs(j)) /= node) bad_sides = bad_sides + 1
            node = arc_from(arcs(j))
            uses(arcs(j)) = uses(arcs(j)) + 100
          else
            if (arc_from(arcs(j)) /= node) bad_sides = bad_sides + 1
            node = arc_to(arcs(j))
            uses(arcs(j)) = uses(arcs(j)) + 1
          end if
        end do
        if (node /= corners(mod(s, 4) + 1)) bad_sides = bad_sides + 1
      end do
    end do
    call check(bad_sides == 0, name // ": block sides chain from corner to corner")
    bad_uses = count(arc_kind == CB_ARC_BOUNDARY .and. uses /= 1) + count(arc_kind /= CB_ARC_BOUNDARY .and. uses /= 101)
    call check(bad_uses == 0, name // ": boundary arcs on one block side, the others on two, once each way")
    call check(abs(total - domain_area) <= 1e-9_c_double * domain_area, name // ": block areas sum to the domain's")

    ! Out of range, on both sides; side numbers are 1 to 4.
    call cbf_result_layout_node(r, nodes + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": node nodes + 1 does not exist")
    call check(index(cbf_context_errmsg(heap), "out of range") > 0, name // ": the message says out of range")
    call cbf_result_layout_node(r, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": node 0 does not exist (1-based)")
    call cbf_result_layout_arc(r, narcs + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": arc narcs + 1 does not exist")
    call cbf_result_block(r, blocks + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": block blocks + 1 does not exist")
    call cbf_result_block_side(r, 1, 0, arcs, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": side 0 does not exist (1 to 4)")
    call check(size(arcs) == 0, name // ": and no arcs")
    call cbf_result_block_side(r, 1, 5, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": side 5 does not exist")
    call check(index(cbf_context_errmsg(heap), "side 4 out of range") > 0, name // ": C's message names side 4")

    ! The raw interfaces: 0-based, the friendly numbers minus 1; entries 2 * arc + reversed.
    call check_status(int(cb_result_block(r%ptr, 0_c_int32_t, raw_corners, area)), CB_OK, name // ": raw block 0")
    call cbf_result_block(r, 1, corners)
    call check(all(raw_corners == corners - 1), name // ": raw block 0 is friendly block 1, corners 0-based")
    call check_status(int(cb_result_block_side(r%ptr, 0_c_int32_t, 3_c_int32_t, raw_side, raw_n)), CB_OK, &
                      name // ": raw side 3")
    call cbf_result_block_side(r, 1, 4, arcs, reversed)
    call check(raw_n == size(arcs), name // ": raw side 3 is friendly side 4")
    if (raw_n == size(arcs) .and. raw_n > 0) then
      call c_f_pointer(raw_side, entries, [int(raw_n)])
      call check(all(entries == 2 * (arcs - 1) + merge(1, 0, reversed)), name // ": raw entries 2 * arc + reversed")
    end if
    call check_status(int(cb_result_layout_arc(r%ptr, 0_c_int32_t, raw_kind, raw_ref, raw_from, raw_to, raw_xy, raw_n)), &
                      CB_OK, name // ": raw arc 0")
    call check(raw_from == arc_from(1) - 1 .and. raw_to == arc_to(1) - 1 .and. raw_kind == arc_kind(1), &
               name // ": raw arc 0 is friendly arc 1, its nodes 0-based")
    call check_status(int(cb_result_block_side(r%ptr, 0_c_int32_t, 4_c_int32_t, raw_side, raw_n)), CB_ERR_USAGE, &
                      name // ": raw side 4 does not exist")
    call cbf_context_destroy(heap)
  end subroutine test_layout

  ! Before the divisions stage every divisions accessor is CB_ERR_USAGE, and the outs say "nothing".
  subroutine test_divisions_before_the_stage()
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    integer :: status, rounded, n, n_sides(4)
    real(c_double) :: target
    logical :: transition
    if (.not. decomposed(heap, "square.cbg", CB_STAGE_LAYOUT, g, r, "decompose the square until layout")) return
    status = 7
    call cbf_result_divisions_summary(r, status=status, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no divisions summary at the layout stage")
    call check(status == -1, "and status -1")
    call check(index(cbf_context_errmsg(heap), "divisions stage") > 0, "the message names the divisions stage")
    call cbf_result_segment_divisions(r, 1, target, rounded, n, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no segment divisions at the layout stage")
    call check(target == 0 .and. rounded == -1 .and. n == -1, "and target 0, rounded and n -1")
    transition = .true.
    call cbf_result_block_divisions(r, 1, n_sides, transition, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no block divisions at the layout stage")
    call check(all(n_sides == -1) .and. .not. transition, "and sides -1, no transition")
    call cbf_context_destroy(heap)
  end subroutine test_divisions_before_the_stage

  ! The divisions of an example, seen from Fortran: every block a grid (opposite sides equal) or
  ! a transition block (each pair differing by one), its side sums those of its arcs, loops and
  ! features with n >= 1, the summary's counts agreeing, 0 and past-the-end numbers refused,
  ! and the raw interfaces' 0-based equivalents.
  ! The cost of n divisions on a segment of the target t, as the header words it: r + 1/r - 2
  ! at r = n / t for the corners 1, floor t, ceil t and t 2^k rounded (k = -6 .. 6, those above
  ! 1), straight between them and past the last one, 2 t at n = 0.
  function division_cost(t, n) result(cost)
    real(c_double), intent(in) :: t
    integer, intent(in) :: n
    real(c_double) :: cost, wanted(15), a, b, ca, cb
    integer(c_int64_t) :: corners(20), swap
    integer :: used, i, k
    wanted(1) = floor(t)
    wanted(2) = ceiling(t)
    do k = -6, 6
      wanted(k + 9) = anint(t * 2.0_c_double**k)
    end do
    corners(1) = 0
    corners(2) = 1
    used = 2
    do i = 1, 15
      if (.not. (wanted(i) > 1 .and. wanted(i) < 4e18_c_double)) cycle
      if (any(corners(1:used) == int(wanted(i), c_int64_t))) cycle
      used = used + 1
      corners(used) = int(wanted(i), c_int64_t)
    end do
    do i = 2, used
      do k = i, 2, -1
        if (corners(k) >= corners(k - 1)) exit
        swap = corners(k)
        corners(k) = corners(k - 1)
        corners(k - 1) = swap
      end do
    end do
    k = 2
    do while (k < used .and. corners(k) < n)
      k = k + 1
    end do
    a = real(corners(k - 1), c_double)
    b = real(corners(k), c_double)
    if (a == 0) then
      ca = 2 * t
    else
      ca = a / t + t / a - 2
    end if
    cb = b / t + t / b - 2
    cost = ca + (cb - ca) * (real(n, c_double) - a) / (b - a)
  end function division_cost

  subroutine test_divisions(name)
    character(len=*), intent(in) :: name
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    integer, allocatable :: arc_n(:), arcs(:)
    integer :: narcs, blocks, status, transitions, zeros, i, s, kind, rounded, n_sides(4), flagged
    integer :: bad_arcs, bad_sides, bad_templates
    integer(c_int32_t) :: raw_status, raw_transitions, raw_zeros, raw_rounded, raw_n, raw_sides(4), raw_transition
    integer(c_int64_t) :: nodes, raw_nodes
    real(c_double) :: objective, bound, target, deviations, raw_objective, raw_bound, raw_target
    logical :: transition
    if (.not. decomposed(heap, name, CB_STAGE_DIVISIONS, g, r, name // ": decompose until divisions")) return
    call check(cbf_result_stage(r) == CB_STAGE_DIVISIONS, name // ": the stage completed is divisions")
    call cbf_result_layout_counts(r, arcs=narcs, blocks=blocks)
    call cbf_result_divisions_summary(r, status, objective, bound, nodes, transitions, zeros, ierr)
    call check_status(ierr, CB_OK, name // ": divisions summary")
    call check(status == CB_DIVISIONS_OPTIMAL .or. status == CB_DIVISIONS_FEASIBLE, name // ": a CB_DIVISIONS_* status")
    call check(nodes >= 0 .and. bound <= objective + 1e-9_c_double * max(1.0_c_double, objective), &
               name // ": nodes >= 0, bound <= objective")

    ! Arcs 1..narcs: n >= 0, >= 1 on loops and features; rounded is the target rounded.
    allocate(arc_n(narcs))
    bad_arcs = 0
    deviations = 0
    do i = 1, narcs
      call cbf_result_segment_divisions(r, i, target, rounded, arc_n(i), ierr)
      call cbf_result_layout_arc(r, i, kind)
      if (ierr /= CB_OK .or. .not. (target > 0) .or. arc_n(i) < 0 .or. rounded /= nint(target)) then
        bad_arcs = bad_arcs + 1
      else if (kind /= CB_ARC_INTERIOR .and. arc_n(i) < 1 .and. target >= 0.5_c_double) then
        bad_arcs = bad_arcs + 1
      end if
      deviations = deviations + division_cost(target, arc_n(i))
    end do
    call check(bad_arcs == 0, name // ": arcs with n >= 0, >= 1 on loops and features of half a division, rounded targets")
    call check(count(arc_n == 0) == zeros, name // ": the summary counts the arcs with n = 0")
    call check(abs(deviations - objective) <= 1e-9_c_double * max(1.0_c_double, objective), &
               name // ": the objective is the sum of the arcs' costs")

    ! Blocks 1..blocks: side s (1 to 4) sums its arcs; a grid or a transition template.
    bad_sides = 0
    bad_templates = 0
    flagged = 0
    do i = 1, blocks
      call cbf_result_block_divisions(r, i, n_sides, transition, ierr)
      if (ierr /= CB_OK) then
        bad_sides = bad_sides + 1
        cycle
      end if
      do s = 1, 4
        call cbf_result_block_side(r, i, s, arcs)
        if (sum_of(arc_n, arcs) /= n_sides(s)) bad_sides = bad_sides + 1
      end do
      if (transition) then
        flagged = flagged + 1
        if (abs(n_sides(1) - n_sides(3)) /= 1 .or. abs(n_sides(2) - n_sides(4)) /= 1 .or. minval(n_sides) < 2) &
          bad_templates = bad_templates + 1
      else
        if (n_sides(1) /= n_sides(3) .or. n_sides(2) /= n_sides(4)) bad_templates = bad_templates + 1
      end if
    end do
    call check(bad_sides == 0, name // ": block sides sum the divisions of their arcs")
    call check(bad_templates == 0, name // ": every block a grid or a transition block")
    call check(flagged == transitions, name // ": the summary counts the transition blocks")

    ! Out of range, on both sides: numbers are 1-based.
    call cbf_result_segment_divisions(r, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": arc 0 does not exist (1-based)")
    call check(index(cbf_context_errmsg(heap), "index -1 out of range") > 0, name // ": C's message names index -1")
    call cbf_result_segment_divisions(r, narcs + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": arc narcs + 1 does not exist")
    call cbf_result_block_divisions(r, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": block 0 does not exist (1-based)")
    call cbf_result_block_divisions(r, blocks + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": block blocks + 1 does not exist")

    ! The raw interfaces: 0-based, the friendly numbers minus 1.
    call check_status(int(cb_result_divisions_summary(r%ptr, raw_status, raw_objective, raw_bound, raw_nodes, &
                                                      raw_transitions, raw_zeros)), CB_OK, name // ": raw summary")
    call check(raw_status == status .and. raw_objective == objective .and. raw_nodes == nodes .and. &
               raw_zeros == zeros, name // ": raw summary is the friendly one")
    call check_status(int(cb_result_segment_divisions(r%ptr, 0_c_int32_t, raw_target, raw_rounded, raw_n)), CB_OK, &
                      name // ": raw segment 0")
    call check(raw_n == arc_n(1), name // ": raw segment 0 is friendly arc 1")
    call check_status(int(cb_result_block_divisions(r%ptr, 0_c_int32_t, raw_sides, raw_transition)), CB_OK, &
                      name // ": raw block 0")
    call cbf_result_block_divisions(r, 1, n_sides, transition)
    call check(all(raw_sides == n_sides) .and. (raw_transition /= 0 .eqv. transition), &
               name // ": raw block 0 is friendly block 1")
    call check_status(int(cb_result_segment_divisions(r%ptr, int(narcs, c_int32_t), raw_target, raw_rounded, raw_n)), &
                      CB_ERR_USAGE, name // ": raw segment narcs does not exist")
    call cbf_context_destroy(heap)
  end subroutine test_divisions

  ! Before the mesh stage every mesh accessor is CB_ERR_USAGE, and the outs say "nothing".
  subroutine test_mesh_before_the_stage()
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :), grid_xy(:, :, :)
    integer, allocatable :: quads(:, :), quad_block(:), vertices(:, :)
    integer :: nv, nq, ng, irregular, block, patch, ni, nj
    real(c_double) :: least, mean
    character(len=:), allocatable :: text
    if (.not. decomposed(heap, "square.cbg", CB_STAGE_DIVISIONS, g, r, "decompose the square until divisions")) return
    nv = 7
    nq = 7
    least = 7
    call cbf_result_mesh_summary(r, nv, nq, ng, irregular, least, mean, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no mesh summary at the divisions stage")
    call check(nv == 0 .and. nq == 0 .and. ng == 0 .and. irregular == 0 .and. least == 0 .and. mean == 0, &
               "and zero counts")
    call check(index(cbf_context_errmsg(heap), "mesh stage") > 0, "the message names the mesh stage")
    call cbf_result_quad_mesh(r, xy, quads, quad_block, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no quad mesh at the divisions stage")
    call check(size(xy, 2) == 0 .and. size(quads, 2) == 0 .and. size(quad_block) == 0, "and empty arrays")
    call cbf_result_grid(r, 1, block, patch, ni, nj, vertices, grid_xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no grid at the divisions stage")
    call check(block == 0 .and. patch == 0 .and. ni == 0 .and. nj == 0 .and. size(vertices) == 0 .and. &
               size(grid_xy) == 0, "and block 0, no points")
    text = cbf_result_plot3d(r, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no PLOT3D at the divisions stage")
    call check(len(text) == 0, "and an empty text")
    text = cbf_result_connectivity(r, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no connectivity at the divisions stage")
    call check(len(text) == 0, "and an empty text")
    text = cbf_result_su2(r, ierr)
    call check_status(ierr, CB_ERR_USAGE, "no SU2 mesh at the divisions stage")
    call check(len(text) == 0, "and an empty text")
    call check(index(cbf_result_report(r), '"mesh"') == 0, "no mesh in the report before the stage")
    least = 7
    mean = 7
    call cbf_result_mesh_figures(r, least, max_edge_ratio=mean, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no mesh figures at the divisions stage")
    call check(least == 0 .and. mean == 0, "and zero figures")
    call check(index(cbf_context_errmsg(heap), "cb_result_mesh_figures") > 0, "the message names the C call")
    call cbf_context_destroy(heap)
  end subroutine test_mesh_before_the_stage

  ! The quad mesh of an example, seen from Fortran: the summary's counts agree with the arrays,
  ! every quad counter-clockwise with 1-based vertex and block numbers, the grids cover the
  ! quads (sum of ni * nj), their points are mesh vertices (the same coordinates) and their
  ! cells the mesh's quads, a grid block's grid is n_sides(1) x n_sides(2); out-of-range grid
  ! numbers refused; the files and the report; the raw interfaces' 0-based equivalents.
  subroutine test_mesh(name)
    character(len=*), intent(in) :: name
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :), grid_xy(:, :, :)
    integer, allocatable :: quads(:, :), quad_block(:), vertices(:, :), cells(:)
    integer :: nv, nq, ng, irregular, blocks, k, i, j, block, patch, ni, nj, n_sides(4), lines, first
    integer :: bad_quads, bad_grids, bad_points, bad_cells, grid_quads, read_ng, read_ni, read_nj
    integer(c_int32_t) :: raw_nv, raw_nq, raw_ng, raw_irregular, raw_block, raw_patch, raw_ni, raw_nj
    real(c_double) :: least, mean, raw_least, raw_mean
    type(c_ptr) :: raw_vertices, raw_xy
    integer(c_int32_t), pointer :: raw_points(:)
    logical :: transition
    character(len=:), allocatable :: text, json, marker
    if (.not. decomposed(heap, name, CB_STAGE_MESH, g, r, name // ": decompose until the mesh")) return
    call check(cbf_result_stage(r) == CB_STAGE_MESH, name // ": the stage completed is mesh")
    call cbf_result_layout_counts(r, blocks=blocks)
    call cbf_result_mesh_summary(r, nv, nq, ng, irregular, least, mean, ierr)
    call check_status(ierr, CB_OK, name // ": mesh summary")
    call check(nv > 0 .and. nq > 0 .and. ng > 0 .and. irregular >= 0, name // ": vertices, quads, grids")
    call check(least > 0 .and. least <= mean .and. mean <= 1, name // ": 0 < min <= mean <= 1 scaled Jacobian")

    ! The quads: (4, nq) 1-based vertex numbers, counter-clockwise, and 1-based block numbers.
    call cbf_result_quad_mesh(r, xy, quads, quad_block, ierr)
    call check_status(ierr, CB_OK, name // ": quad mesh")
    call check(all(shape(xy) == [2, nv]) .and. all(shape(quads) == [4, nq]) .and. size(quad_block) == nq, &
               name // ": xy(2, nv), quads(4, nq), quad_block(nq)")
    if (.not. (all(shape(xy) == [2, nv]) .and. all(shape(quads) == [4, nq]) .and. size(quad_block) == nq)) then
      call cbf_context_destroy(heap)
      return
    end if
    call check(all(quads >= 1 .and. quads <= nv), name // ": vertex numbers are 1-based columns of xy")
    call check(all(quad_block >= 1 .and. quad_block <= blocks), name // ": block numbers are 1-based")
    bad_quads = 0
    do k = 1, nq
      if (.not. (quad_area(xy, quads(:, k)) > 0)) bad_quads = bad_quads + 1
    end do
    call check(bad_quads == 0, name // ": every quad counter-clockwise, of positive area")

    ! The grids: 1-based numbers, the points (ni + 1, nj + 1) the mesh's vertices.
    allocate(cells(nq))
    cells = 0
    bad_grids = 0
    bad_points = 0
    bad_cells = 0
    grid_quads = 0
    do k = 1, ng
      call cbf_result_grid(r, k, block, patch, ni, nj, vertices, grid_xy, ierr)
      if (ierr /= CB_OK .or. block < 1 .or. block > blocks .or. patch < 1 .or. patch > 6 .or. ni < 1 .or. nj < 1) then
        bad_grids = bad_grids + 1
        cycle
      end if
      if (.not. (all(shape(vertices) == [ni + 1, nj + 1]) .and. all(shape(grid_xy) == [2, ni + 1, nj + 1]))) then
        bad_grids = bad_grids + 1
        cycle
      end if
      grid_quads = grid_quads + ni * nj
      call cbf_result_block_divisions(r, block, n_sides, transition)
      if (.not. transition) then
        if (patch /= 1 .or. ni /= n_sides(1) .or. nj /= n_sides(2)) bad_grids = bad_grids + 1
      end if
      if (any(vertices < 1 .or. vertices > nv)) then
        bad_points = bad_points + 1
        cycle
      end if
      do j = 1, nj + 1
        do i = 1, ni + 1
          if (any(grid_xy(:, i, j) /= xy(:, vertices(i, j)))) bad_points = bad_points + 1
        end do
      end do
      ! Cell (i, j) is a quad of the block, counter-clockwise: (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1).
      do j = 1, nj
        do i = 1, ni
          call mark_cell([vertices(i, j), vertices(i + 1, j), vertices(i + 1, j + 1), vertices(i, j + 1)], &
                         block, quads, quad_block, cells, bad_cells)
        end do
      end do
    end do
    call check(bad_grids == 0, name // ": grids of 1-based blocks and patches; a grid block's is n_sides(1) x n_sides(2)")
    call check(bad_points == 0, name // ": grid points are mesh vertices, xy(:, i, j) = xy(:, vertices(i, j))")
    call check(grid_quads == nq, name // ": the grids' ni * nj sum to the quads")
    call check(bad_cells == 0 .and. all(cells == 1), name // ": each grid cell is a quad of its block, each quad one cell")
    call cbf_result_grid(r, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": grid 0 does not exist (1-based)")
    call check(index(cbf_context_errmsg(heap), "index -1 out of range") > 0, name // ": C's message names index -1")
    call cbf_result_grid(r, ng + 1, block, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, name // ": grid ng + 1 does not exist")
    call check(block == 0, name // ": and block 0")

    ! The files: PLOT3D (the grid count, then each grid's point counts), the connectivity, MSH, VTK, SVG.
    text = cbf_result_plot3d(r, ierr)
    call check_status(ierr, CB_OK, name // ": PLOT3D")
    lines = index(text, new_line("a"))
    read_ng = -1
    read_ni = -1
    read_nj = -1
    if (lines > 1) then
      read (text(1:lines - 1), *, iostat=i) read_ng
      first = index(text(lines + 1:), new_line("a"))
      if (first > 1) read (text(lines + 1:lines + first - 1), *, iostat=i) read_ni, read_nj
    end if
    call cbf_result_grid(r, 1, ni=ni, nj=nj)
    call check(read_ng == ng .and. read_ni == ni + 1 .and. read_nj == nj + 1, &
               name // ": PLOT3D starts with the grid count, then grid 1's ni + 1, nj + 1")
    text = cbf_result_connectivity(r, ierr)
    call check_status(ierr, CB_OK, name // ": connectivity")
    call check(index(text, "# crossblock block connectivity") == 1, name // ": the connectivity's first line")
    text = cbf_result_msh(r, ierr)
    call check_status(ierr, CB_OK, name // ": MSH of the quads")
    call check(index(text, "$MeshFormat" // new_line("a") // "4.1") == 1 .and. index(text, '"block_') > 0, &
               name // ": MSH 4.1 with block physical groups")
    text = cbf_result_vtk(r, ierr)
    call check_status(ierr, CB_OK, name // ": VTK of the quads")
    call check(index(text, "# vtk DataFile") == 1 .and. index(text, "scaled_jacobian") > 0, &
               name // ": legacy VTK with the scaled Jacobian")
    text = cbf_result_svg(r, ierr)
    call check_status(ierr, CB_OK, name // ": SVG of the quads")
    call check(index(text, "<svg") == 1, name // ": the picture starts with <svg")
    text = cbf_result_su2(r, ierr)
    call check_status(ierr, CB_OK, name // ": SU2 of the quads")
    marker = new_line("a") // "MARKER_TAG= " // cbf_geometry_loop_name(g, 1) // new_line("a")
    call check(index(text, "NDIME= 2" // new_line("a") // "NELEM= ") == 1 .and. index(text, marker) > 0, &
               name // ": SU2 with a marker named as loop 1")
    json = cbf_result_report(r)
    call check(index(json, '"mesh": {') > 0 .and. index(json, '"min_scaled_jacobian": ') > 0, &
               name // ": the report has the mesh")

    ! The raw interfaces: 0-based, the friendly numbers minus 1.
    call check_status(int(cb_result_mesh_summary(r%ptr, raw_nv, raw_nq, raw_ng, raw_irregular, raw_least, raw_mean)), &
                      CB_OK, name // ": raw mesh summary")
    call check(raw_nv == nv .and. raw_nq == nq .and. raw_ng == ng .and. raw_irregular == irregular .and. &
               raw_least == least .and. raw_mean == mean, name // ": raw summary is the friendly one")
    call check_status(int(cb_result_grid(r%ptr, 0_c_int32_t, raw_block, raw_patch, raw_ni, raw_nj, raw_vertices, raw_xy)), &
                      CB_OK, name // ": raw grid 0")
    call cbf_result_grid(r, 1, block, patch, ni, nj, vertices)
    call check(raw_block == block - 1 .and. raw_patch == patch - 1 .and. raw_ni == ni .and. raw_nj == nj, &
               name // ": raw grid 0 is friendly grid 1, block and patch 0-based")
    call c_f_pointer(raw_vertices, raw_points, [(ni + 1) * (nj + 1)])
    call check(all(raw_points == reshape(vertices, [(ni + 1) * (nj + 1)]) - 1), &
               name // ": raw point (i, j) at j * (ni + 1) + i, 0-based, is friendly (i + 1, j + 1)")
    call check_status(int(cb_result_grid(r%ptr, int(ng, c_int32_t), raw_block, raw_patch, raw_ni, raw_nj, raw_vertices, &
                                         raw_xy)), CB_ERR_USAGE, name // ": raw grid ng does not exist")
    call cbf_context_destroy(heap)
  end subroutine test_mesh

  ! The mesh contract's figures from Fortran: within the contract's limits and ordered, beside
  ! the summary's quads; the same as the raw call and the report's keys; where the size is
  ! uniform (no metric samples) the shortest edge and the largest edge ratio as recomputed from
  ! the quads (metric length: length / target size), and no unjoined vertices near.
  subroutine test_mesh_figures(name)
    character(len=*), intent(in) :: name
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    real(c_double), allocatable :: xy(:, :)
    integer, allocatable :: quads(:, :)
    real(c_double) :: min_edge, min_vertex, area_ratio, edge_ratio, p05, p50, p95, share, h, raw(8)
    real(c_double) :: shortest, longest, l, recomputed_edge, recomputed_ratio
    integer :: nq, samples, k, c
    character(len=:), allocatable :: json
    if (.not. decomposed(heap, name, CB_STAGE_MESH, g, r, name // ": decompose until the mesh")) return
    call cbf_result_mesh_summary(r, n_quads=nq, ierr=ierr)
    call check_status(ierr, CB_OK, name // ": mesh summary")
    call cbf_result_mesh_figures(r, min_edge, min_vertex, area_ratio, edge_ratio, p05, p50, p95, share, ierr)
    call check_status(ierr, CB_OK, name // ": mesh figures")
    call check(nq > 0, name // ": the summary has quads")
    call check(min_edge >= 0.05_c_double .and. min_edge <= p05, name // ": shortest edge >= 1/20 and <= p05")
    call check(min_vertex > huge(min_vertex) .or. min_vertex >= 0.05_c_double, &
               name // ": closest unjoined vertices +Infinity (none near) or >= 1/20")
    call check(area_ratio >= 1 .and. area_ratio <= 10, name // ": neighbouring areas within a factor 10")
    call check(edge_ratio >= 1 .and. edge_ratio <= huge(edge_ratio), name // ": edge ratio finite, >= 1")
    call check(p05 <= p50 .and. p50 <= p95 .and. p95 <= huge(p95), name // ": p05 <= p50 <= p95, finite")
    call check(share >= 0 .and. share <= 1, name // ": share near the target in [0, 1]")
    call cbf_result_mesh_figures(r, edge_metric_length_p50=l, ierr=ierr)
    call check(ierr == CB_OK .and. l == p50, name // ": one figure alone, the others absent")

    ! The raw interface and the report give the same numbers.
    call check_status(int(cb_result_mesh_figures(r%ptr, raw(1), raw(2), raw(3), raw(4), raw(5), raw(6), raw(7), &
                                                 raw(8))), CB_OK, name // ": raw mesh figures")
    call check(all(raw == [min_edge, min_vertex, area_ratio, edge_ratio, p05, p50, p95, share]), &
               name // ": raw figures are the friendly ones")
    json = cbf_result_report(r)
    call check(index(json, '"min_edge_metric_length": ') > 0 .and. index(json, '"max_neighbour_area_ratio": ') > 0 &
               .and. index(json, '"max_edge_ratio": ') > 0 .and. index(json, '"edge_metric_length_p05": ') > 0 .and. &
               index(json, '"edge_metric_length_p50": ') > 0 .and. index(json, '"edge_metric_length_p95": ') > 0 .and. &
               index(json, '"edge_share_near_target": ') > 0, name // ": the report has the figures")
    if (min_vertex > huge(min_vertex)) then
      call check(index(json, '"min_vertex_metric_distance": null') > 0, name // ": none near is null in the report")
    else
      call check(index(json, '"min_vertex_metric_distance": ') > 0 .and. &
                 index(json, '"min_vertex_metric_distance": null') == 0, name // ": the closest in the report")
    end if

    ! Recomputed from the quads under a uniform size.
    call cbf_geometry_counts(g, metric_samples=samples)
    call cbf_geometry_measures(g, target_size=h)
    if (samples == 0 .and. h > 0) then
      call cbf_result_quad_mesh(r, xy, quads)
      recomputed_edge = huge(h)
      recomputed_ratio = 1
      do k = 1, size(quads, 2)
        shortest = huge(h)
        longest = 0
        do c = 1, 4
          l = hypot(xy(1, quads(mod(c, 4) + 1, k)) - xy(1, quads(c, k)), &
                    xy(2, quads(mod(c, 4) + 1, k)) - xy(2, quads(c, k))) / h
          shortest = min(shortest, l)
          longest = max(longest, l)
        end do
        recomputed_edge = min(recomputed_edge, shortest)
        recomputed_ratio = max(recomputed_ratio, longest / shortest)
      end do
      if (recomputed_edge >= 0.05_c_double) then
        call check(abs(min_edge - recomputed_edge) <= 1e-12_c_double * recomputed_edge, &
                   name // ": the shortest edge, recomputed")
      else
        call check(min_edge >= recomputed_edge, name // ": the shortest edge leaves out the input's")
      end if
      call check(abs(edge_ratio - recomputed_ratio) <= 1e-12_c_double * recomputed_ratio, &
                 name // ": the largest edge ratio, recomputed")
      call check(min_vertex > huge(min_vertex), name // ": a uniform size has no unjoined vertices within reach")
    end if
    call cbf_context_destroy(heap)
  end subroutine test_mesh_figures

  ! Twice the signed area of a quad (counter-clockwise: > 0), by the shoelace formula.
  pure function quad_area(xy, q) result(a)
    real(c_double), intent(in) :: xy(:, :)
    integer, intent(in) :: q(4)
    real(c_double) :: a
    integer :: k, l
    a = 0
    do k = 1, 4
      l = mod(k, 4) + 1
      a = a + xy(1, q(k)) * xy(2, q(l)) - xy(1, q(l)) * xy(2, q(k))
    end do
  end function quad_area

  ! Finds the quad of block `block` that is the cell c (its vertices counter-clockwise, starting
  ! anywhere) and counts it in cells; a cell that is no such quad counts in bad.
  subroutine mark_cell(c, block, quads, quad_block, cells, bad)
    integer, intent(in) :: c(4), block, quads(:, :), quad_block(:)
    integer, intent(inout) :: cells(:), bad
    integer :: k, s
    do k = 1, size(quad_block)
      if (quad_block(k) /= block) cycle
      do s = 0, 3
        if (all(cshift(quads(:, k), s) == c)) then
          cells(k) = cells(k) + 1
          return
        end if
      end do
    end do
    bad = bad + 1
  end subroutine mark_cell

  ! mesh_smoothing_sweeps: negative is refused before any work, 0 keeps the grids unsmoothed.
  subroutine test_mesh_smoothing_option()
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    type(cb_options) :: o
    integer :: nq, nq_smoothed
    real(c_double) :: least
    call cbf_context_create(heap)
    call cbf_geometry_load(heap, dir // "/disk.cbg", g)
    call cbf_options_init(o)
    o%mesh_smoothing_sweeps = -1
    call cbf_decompose(heap, g, r, o, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "mesh_smoothing_sweeps = -1 is refused")
    call check(index(cbf_context_errmsg(heap), "mesh_smoothing_sweeps") > 0, "the message names the option")
    call check(.not. c_associated(r%ptr), "and gives no result")
    o%mesh_smoothing_sweeps = 0
    call cbf_decompose(heap, g, r, o, ierr=ierr)
    call check_status(ierr, CB_OK, "mesh_smoothing_sweeps = 0: the transfinite grids")
    call cbf_result_mesh_summary(r, n_quads=nq, min_scaled_jacobian=least, ierr=ierr)
    call check_status(ierr, CB_OK, "their summary")
    call check(nq > 0 .and. least > 0, "quads, none inverted")
    call cbf_decompose(heap, g, r, ierr=ierr)
    call cbf_result_mesh_summary(r, n_quads=nq_smoothed)
    call check(nq_smoothed == nq, "smoothing moves vertices, it adds no quads")
    call cbf_context_destroy(heap)
  end subroutine test_mesh_smoothing_option

  ! The example name decomposed until the stage, in a heap context of its own (a field needs
  ! more than the fixed megabyte of the others); false, the context destroyed, on failure.
  logical function decomposed(heap, name, until, g, r, what)
    type(cbf_context), intent(out) :: heap
    character(len=*), intent(in) :: name, what
    integer, intent(in) :: until
    type(cbf_geometry), intent(out) :: g
    type(cbf_result), intent(out) :: r
    call cbf_context_create(heap)
    call cbf_geometry_load(heap, dir // "/" // name, g)
    call cbf_decompose(heap, g, r, until=until, ierr=ierr)
    call check_status(ierr, CB_OK, what)
    decomposed = ierr == CB_OK
    if (.not. decomposed) call cbf_context_destroy(heap)
  end function decomposed

  ! The sum of n over the given arc numbers.
  pure function sum_of(n, arcs) result(total)
    integer, intent(in) :: n(:), arcs(:)
    integer :: total
    total = sum(n(arcs))
  end function sum_of

  ! The raw layer: C's names, arguments and 0-based indices.
  subroutine test_raw_interfaces()
    type(c_ptr) :: g, r, xy, text, options_ptr
    type(cb_options), target :: o
    real(c_double), pointer :: points(:, :)
    real(c_double), allocatable :: friendly(:, :)
    character(kind=c_char), pointer :: chars(:)
    integer(c_int32_t) :: n, loops, features, corners, metric_samples, loop, vertex, n_c, stage
    integer(c_size_t) :: length
    real(c_double) :: angle
    type(cbf_geometry) :: handle
    character(len=*), parameter :: square = "crossblock 1" // achar(10) // "rect 0 0 2 1" // achar(10)

    call check(cb_version_number_c() == CB_VERSION_NUMBER, "raw cb_version_number")
    call check(c_associated(cb_version_string_c()), "raw cb_version_string")
    call check_status(int(cb_geometry_parse(ctx%ptr, square, len(square, c_size_t), "raw.cbg" // c_null_char, &
                                            CB_FORMAT_AUTO, g)), CB_OK, "raw parse")
    call check_status(int(cb_geometry_counts(g, loops, features, corners, metric_samples)), CB_OK, "raw counts")
    call check(loops == 1 .and. corners == 4, "raw counts: 1 loop, 4 corners")
    call check_status(int(cb_geometry_loop(g, 0_c_int32_t, xy, n)), CB_OK, "raw loop 0")
    call c_f_pointer(xy, points, [2, int(n)])
    handle%ptr = g
    handle%ctx = ctx%ptr
    call cbf_geometry_loop(handle, 1, friendly)
    call check(n == 4 .and. all(points == friendly), "raw loop 0 is friendly loop 1, (2, n) in place")
    call check_status(int(cb_geometry_loop(g, 1_c_int32_t, xy, n)), CB_ERR_USAGE, "raw loop 1 does not exist")
    call check_status(int(cb_geometry_corner(g, 0_c_int32_t, loop, vertex, angle, n_c)), CB_OK, "raw corner 0")
    call check(loop == 0 .and. vertex >= 0 .and. vertex <= 3 .and. n_c == 1, "raw corner: 0-based loop, vertex")

    call check_status(int(cb_options_init(o, c_sizeof(o))), CB_OK, "raw options init")
    o%until = CB_STAGE_GEOMETRY
    options_ptr = c_loc(o)
    call check_status(int(cb_decompose(ctx%ptr, g, options_ptr, r)), CB_OK, "raw decompose")
    call check_status(int(cb_result_stage(r, stage)), CB_OK, "raw stage")
    call check(stage == CB_STAGE_GEOMETRY, "raw stage: geometry")
    call check_status(int(cb_result_report(r, text, length)), CB_OK, "raw report")
    call c_f_pointer(text, chars, [length + 1])
    call check(chars(1) == "{" .and. chars(length + 1) == c_null_char, "raw report: NUL-terminated JSON")
    call check_status(int(cb_decompose(ctx%ptr, g, c_null_ptr, r)), CB_OK, &
                      "raw decompose with NULL options: the default stages, to the mesh")
    call check_status(int(cb_result_stage(r, stage)), CB_OK, "raw stage of the default run")
    call check(stage == CB_STAGE_MESH, "raw: the defaults run to the mesh")
    call check(c_associated(cb_context_errmsg(ctx%ptr)), "raw errmsg is never NULL")
    call check(c_associated(cb_status_string(CB_ERR_IO)), "raw status string")
    call test_raw_field()
  end subroutine test_raw_interfaces

  ! The raw field interfaces: 0-based, the friendly ones' numbers minus 1.
  subroutine test_raw_field()
    type(cbf_context) :: heap
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    type(c_ptr) :: theta, frames
    real(c_double), pointer :: th(:)
    real(c_double), allocatable :: friendly_theta(:)
    integer(c_int32_t) :: ns, nc, chi, k, tri, vertex, n_c, nv
    real(c_double) :: x, y, z, angle
    integer :: friendly_tri, friendly_vertex
    call cbf_context_create(heap)
    call cbf_geometry_load(heap, dir // "/disk.cbg", g)
    call cbf_decompose(heap, g, r, until=CB_STAGE_FIELD, ierr=ierr)
    call check_status(ierr, CB_OK, "raw field: decompose the disk")
    if (ierr /= CB_OK) then
      call cbf_context_destroy(heap)
      return
    end if
    call check_status(int(cb_result_field_counts(r%ptr, ns, nc, chi)), CB_OK, "raw field counts")
    call check(ns == 4 .and. chi == 1, "raw field counts: 4 singularities, chi 1")
    call check_status(int(cb_result_singularity(r%ptr, 0_c_int32_t, k, x, y, z, tri)), CB_OK, "raw singularity 0")
    call cbf_result_singularity(r, 1, triangle=friendly_tri)
    call check(tri == friendly_tri - 1, "raw singularity 0 is friendly 1, its triangle 0-based")
    call check_status(int(cb_result_singularity(r%ptr, ns, k, x, y, z, tri)), CB_ERR_USAGE, &
                      "raw singularity ns does not exist")
    if (nc > 0) then
      call check_status(int(cb_result_field_corner(r%ptr, 0_c_int32_t, vertex, angle, n_c)), CB_OK, "raw corner 0")
      call cbf_result_field_corner(r, 1, vertex=friendly_vertex)
      call check(vertex == friendly_vertex - 1, "raw corner 0 is friendly 1, its vertex 0-based")
    end if
    call check_status(int(cb_result_field_corner(r%ptr, nc, vertex, angle, n_c)), CB_ERR_USAGE, &
                      "raw corner nc does not exist")
    call check_status(int(cb_result_crosses(r%ptr, theta, frames, nv)), CB_OK, "raw crosses")
    call c_f_pointer(theta, th, [int(nv)])
    call cbf_result_crosses(r, friendly_theta)
    call check(size(friendly_theta) == nv, "raw crosses: as many as the friendly copy")
    if (size(friendly_theta) == nv) call check(all(th == friendly_theta), "raw crosses: the same values")
    call cbf_context_destroy(heap)
  end subroutine test_raw_field

end program test_results
