! Triangulated surfaces from Fortran (issue 17) through the crossblock module: a surface file
! loaded, a surface built from (3, n) points and 1-based triangles, the surface views with
! 1-based numbers, the context's surface options, the geometry stage and its report, and
! the refusals.
! Run: fortran_surface examples/geometries
program test_surface
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t, c_loc, c_sizeof
  use crossblock
  use checks
  implicit none

  ! A buffer this program owns: the context lives in it, no heap is used (2 MiB).
  integer(c_int64_t), target, save :: buffer(262144)
  real(c_double), parameter :: pi = 3.14159265358979323846_c_double
  type(cbf_context) :: ctx
  character(len=:), allocatable :: dir
  integer :: ierr

  dir = geometry_dir()
  call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer), ierr)
  call check_status(ierr, CB_OK, "create a context over a Fortran array")
  if (ierr /= CB_OK) call finish("fortran_surface")

  call test_loaded_octant()
  call test_built_square()
  call test_options_and_refusals()

  call cbf_context_destroy(ctx)
  deallocate(dir)
  call finish("fortran_surface")

contains

  subroutine test_loaded_octant()
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    integer :: nv, nt, chi, faces, welded, loops, corners, c, vertex, from, to, n_c
    integer, allocatable :: loop(:), triangles(:, :), neighbours(:, :), tags(:, :), points(:), sources(:)
    real(c_double), allocatable :: xyz(:, :), defects(:)
    real(c_double) :: curvature, turning, angle
    character(len=:), allocatable :: json
    call cbf_context_reset(ctx)
    call cbf_geometry_load(ctx, dir // "/sphere_octant.obj", g, ierr)
    call check_status(ierr, CB_OK, "load a surface file: " // cbf_context_errmsg(ctx))
    if (ierr /= CB_OK) return
    call check(cbf_geometry_is_surface(g), "a loaded OBJ is a surface")
    call cbf_geometry_surface_summary(g, nv, nt, chi, faces, welded, curvature, turning, ierr)
    call check_status(ierr, CB_OK, "surface summary")
    call check(nv == 91 .and. nt == 144 .and. chi == 1 .and. faces == 144 .and. welded == 0, "octant counts")
    call check(abs(curvature + turning - 2 * pi) < 1e-12_c_double, "Gauss-Bonnet")
    call cbf_geometry_counts(g, loops=loops, corners=corners)
    call check(loops == 1 .and. corners == 3, "one loop, three corners")
    do c = 1, corners
      call cbf_geometry_surface_corner(g, c, vertex, from, to, angle, n_c, ierr)
      call check(ierr == CB_OK .and. n_c == 1 .and. abs(angle - 90) < 5, "a right-angled corner, n_c = 1")
      call check(vertex >= 1 .and. vertex <= nv .and. from >= 1 .and. to >= 1 .and. from /= to, &
                 "corner vertices are 1-based numbers")
    end do
    call cbf_geometry_surface_loop(g, 1, loop, ierr)
    call check(ierr == CB_OK .and. size(loop) == 36 .and. loop(1) == 1, "the loop, from its lowest vertex 1")
    call cbf_geometry_surface_loop(g, 2, loop, ierr)
    call check_status(ierr, CB_ERR_USAGE, "loop 2 does not exist")
    call check(size(loop) == 0, "a failed view gives an empty array")
    call cbf_geometry_surface_mesh(g, xyz, triangles, neighbours, tags, ierr)
    call check(ierr == CB_OK .and. size(xyz, 1) == 3 .and. size(xyz, 2) == nv, "points are (3, nv)")
    call check(size(triangles, 2) == nt .and. minval(triangles) == 1 .and. maxval(triangles) == nv, &
               "triangles are 1-based vertex numbers")
    call check(count(neighbours == 0) == 36 .and. count(tags == 1) == 36, "36 edges on loop 1, no neighbour there")
    call check(abs(sum(xyz(:, 1) ** 2) - 1) < 1e-12_c_double, "the points lie on the unit sphere")
    call cbf_geometry_surface_curvature(g, defects, ierr)
    call check(ierr == CB_OK .and. size(defects) == nv, "a defect per vertex")
    call check(abs(sum(defects) - 2 * pi) < 1e-12_c_double, "the defects sum to 2 pi chi")
    call cbf_geometry_surface_origin(g, points, sources, ierr)
    call check(ierr == CB_OK .and. points(nv) == nv .and. sources(nt) == nt, "input numbers, 1-based")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_OK, "the geometry stage on a surface")
    json = cbf_result_report(r)
    call check(index(json, '"surface": {"vertices": 91, "triangles": 144, "loops": 1,') > 0, "the report's surface")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_MESH, ierr=ierr)
    call check_status(ierr, CB_ERR_NOT_IMPLEMENTED, "the mesh stage")
    call check(index(cbf_context_errmsg(ctx), "not implemented yet") > 0, "... say so")
  end subroutine test_loaded_octant

  subroutine test_built_square()
    type(cbf_geometry) :: g, planar
    real(c_double) :: xyz(3, 4)
    integer :: triangles(3, 2), corners, chi, n_c, c
    xyz = reshape([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0] * 1.0_c_double, [3, 4])
    triangles = reshape([1, 2, 3, 1, 3, 4], [3, 2])
    call cbf_context_reset(ctx)
    call cbf_geometry_from_triangles(ctx, xyz, triangles, g, ierr)
    call check_status(ierr, CB_OK, "a square from two triangles: " // cbf_context_errmsg(ctx))
    if (ierr /= CB_OK) return
    call cbf_geometry_surface_summary(g, euler_characteristic=chi)
    call cbf_geometry_counts(g, corners=corners)
    call check(chi == 1 .and. corners == 4, "a square: chi 1, four corners")
    do c = 1, corners
      call cbf_geometry_surface_corner(g, c, n_c=n_c)
      call check(n_c == 1, "each a right angle")
    end do
    call cbf_geometry_parse(ctx, "crossblock 1" // new_line("a") // "rect 0 0 1 1", planar, name="square.cbg")
    call check(.not. cbf_geometry_is_surface(planar), "a planar geometry is no surface")
    call cbf_geometry_surface_summary(planar, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no surface views on a planar geometry")
  end subroutine test_built_square

  subroutine test_options_and_refusals()
    type(cbf_geometry) :: g
    real(c_double) :: xyz(3, 4), flat(2, 4)
    integer :: triangles(3, 2), features, corners
    xyz = reshape([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0] * 1.0_c_double, [3, 4])
    flat = 0
    call cbf_context_reset(ctx)
    triangles = reshape([1, 2, 3, 1, 3, 0], [3, 2])
    call cbf_geometry_from_triangles(ctx, xyz, triangles, g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "a point number 0")
    call check(index(cbf_context_errmsg(ctx), "geometry: error: triangle 1 uses point -1") == 1, &
               "the message names the triangle (C's numbers): " // cbf_context_errmsg(ctx))
    triangles = reshape([1, 2, 3, 1, 3, 4], [3, 2])
    call cbf_geometry_from_triangles(ctx, flat, triangles, g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "points must be (3, n)")
    call cbf_context_set_surface_options(ctx, -1.0_c_double, 60.0_c_double, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a negative weld tolerance")
    call cbf_context_set_surface_options(ctx, 0.0_c_double, 0.0_c_double, ierr)
    call check_status(ierr, CB_OK, "no sharp edges")
    call cbf_geometry_load(ctx, dir // "/cube.obj", g, ierr)
    call check_status(ierr, CB_OK, "load the cube")
    call cbf_geometry_counts(g, features=features, corners=corners)
    call check(features == 0 .and. corners == 0, "without a feature angle the cube has no features")
    call cbf_context_set_surface_options(ctx, 0.0_c_double, 60.0_c_double)
    call cbf_geometry_load(ctx, dir // "/cube.obj", g)
    call cbf_geometry_counts(g, features=features, corners=corners)
    call check(features == 12 .and. corners == 24, "at 60 degrees its 12 edges and 24 corners")
  end subroutine test_options_and_refusals

end program test_surface
