! The geometry API from Fortran (design §3, §6) through the crossblock module: parse from a
! string, from lines and from a file, the views (counts, loops, features, corners, measures)
! with 1-based indices and (2, n) coordinates, building by calls, empty and non-contiguous
! arrays, trailing blanks, names of loops and features, and writing back.
! Run: fortran_geometry examples/geometries
program test_geometry
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t, c_loc, c_sizeof
  use crossblock
  use checks
  implicit none

  ! A buffer this program owns: the context lives in it, no heap is used (2 MiB).
  integer(c_int64_t), target, save :: buffer(262144)
  type(cbf_context) :: ctx
  character(len=:), allocatable :: dir
  character(len=1), parameter :: nl = new_line("a")
  integer :: ierr

  dir = geometry_dir()
  call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer), ierr)
  call check_status(ierr, CB_OK, "create a context over a Fortran array")
  if (ierr /= CB_OK) call finish("fortran_geometry")

  call test_views_of_parsed_text()
  call test_lines_with_trailing_blanks()
  call test_padded_text_and_file_name()
  call test_features()
  call test_poly()
  call test_built_geometry()
  call test_empty_and_bad_arrays()
  call test_write_round_trip()
  call test_names()
  call test_grades()
  call test_layers()
  call test_every_example()

  call cbf_context_destroy(ctx)
  call check(.not. c_associated_ctx(ctx), "destroy makes the handle null")
  call cbf_context_destroy(ctx) ! a null handle is a no-op
  deallocate(dir) ! a main program's allocatables outlive it: leak checkers would complain
  call finish("fortran_geometry")

contains

  logical function c_associated_ctx(c)
    use, intrinsic :: iso_c_binding, only: c_associated
    type(cbf_context), intent(in) :: c
    c_associated_ctx = c_associated(c%ptr)
  end function c_associated_ctx

  ! Twice the signed area of a closed polygon xy(2, n).
  real(c_double) function twice_area(xy)
    real(c_double), intent(in) :: xy(:, :)
    integer :: i, j
    twice_area = 0
    do i = 1, size(xy, 2)
      j = modulo(i, size(xy, 2)) + 1
      twice_area = twice_area + xy(1, i) * xy(2, j) - xy(1, j) * xy(2, i)
    end do
  end function twice_area

  subroutine test_views_of_parsed_text()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: text
    real(c_double), allocatable :: xy(:, :), hole(:, :)
    real(c_double) :: area, h, angle
    integer :: loops, features, corners, metric, i, loop, vertex, n_c, convex, reentrant
    text = "crossblock 1" // nl // "# a 2 x 2 square with a square hole" // nl // "size 0.25" // nl // &
           "rect 0 0 2 2" // nl // "loop" // nl // "  p 0.5 0.5" // nl // "  p 1.5 0.5" // nl // &
           "  p 1.5 1.5" // nl // "  p 0.5 1.5" // nl // "end" // nl
    call cbf_geometry_parse(ctx, text, g, name="hole.cbg", ierr=ierr)
    call check_status(ierr, CB_OK, "parse a string")
    call check(cbf_context_errmsg(ctx) == "", "no message after a success")
    call cbf_geometry_counts(g, loops, features, corners, metric, ierr)
    call check_status(ierr, CB_OK, "counts")
    call check(loops == 2 .and. features == 0 .and. corners == 8 .and. metric == 0, "counts 2 0 8 0")
    call cbf_geometry_counts(g, corners=corners) ! any count alone
    call check(corners == 8, "counts by keyword")
    call cbf_geometry_measures(g, area, h)
    call check(area == 3 .and. h == 0.25_c_double, "measures: area 3, size 0.25")

    ! Loop 1 is the outer loop, counter-clockwise, as xy(2, 4); loop 2 the hole, clockwise.
    call cbf_geometry_loop(g, 1, xy, ierr)
    call check_status(ierr, CB_OK, "loop 1")
    call check(size(xy, 1) == 2 .and. size(xy, 2) == 4, "loop 1 is (2, 4)")
    call check(twice_area(xy) == 8, "loop 1 counter-clockwise, twice its area 8")
    call check(all(xy >= 0 .and. xy <= 2), "loop 1 inside [0, 2]^2")
    call cbf_geometry_loop(g, 2, hole)
    call check(size(hole, 2) == 4 .and. twice_area(hole) == -2, "loop 2 clockwise, twice its area -2")
    call cbf_geometry_loop(g, 3, xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "loop 3 does not exist")
    call check(allocated(xy) .and. size(xy, 2) == 0, "a failed view gives an empty (2, 0) array")
    call check(index(cbf_context_errmsg(ctx), "out of range") > 0, "the message says out of range")
    call cbf_geometry_loop(g, 0, xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "loop 0 does not exist: indices are 1-based")

    ! Corners: 1-based loop and vertex, pointing at the right points.
    convex = 0
    reentrant = 0
    do i = 1, corners
      call cbf_geometry_corner(g, i, loop, vertex, angle, n_c, ierr)
      call check_status(ierr, CB_OK, "corner i")
      call check(loop == 1 .or. loop == 2, "corner loop is 1 or 2")
      call check(vertex >= 1 .and. vertex <= 4, "corner vertex in 1..4")
      if (loop == 1) then
        call check(n_c == 1 .and. abs(angle - 90) < 1e-9_c_double, "outer corners: 90 degrees, n_c 1")
        call cbf_geometry_loop(g, 1, xy)
        call check(xy(1, vertex) == 0 .or. xy(1, vertex) == 2, "an outer corner is a square corner")
        convex = convex + 1
      else
        call check(n_c == 3 .and. abs(angle - 270) < 1e-9_c_double, "hole corners: 270 degrees, n_c 3")
        call check(hole(1, vertex) == 0.5_c_double .or. hole(1, vertex) == 1.5_c_double, &
                   "a hole corner is a corner of the hole")
        reentrant = reentrant + 1
      end if
    end do
    call check(convex == 4 .and. reentrant == 4, "four corners on each loop")
    call cbf_geometry_corner(g, corners + 1, loop, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "corner n + 1 does not exist")
    call cbf_geometry_corner(g, 0, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "corner 0 does not exist")

    ! A parsed geometry cannot be changed.
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 1d0, 0d0, 1d0, 1d0], [2, 3]), ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "a parsed geometry cannot be changed")
  end subroutine test_views_of_parsed_text

  ! Text as an array of fixed-length lines, each padded with blanks.
  subroutine test_lines_with_trailing_blanks()
    type(cbf_geometry) :: g
    character(len=60) :: lines(4)
    integer :: loops, corners, loop, n_c
    lines(1) = "crossblock 1"
    lines(2) = "size 0.1"
    lines(3) = "rect 0 0 2 1"
    lines(4) = "circle 1 0.5 0.2"
    call cbf_geometry_parse(ctx, lines, g, "lines.cbg", CB_FORMAT_CBG, ierr)
    call check_status(ierr, CB_OK, "parse an array of padded lines")
    call cbf_geometry_counts(g, loops=loops, corners=corners)
    call check(loops == 2 .and. corners == 5, "a rectangle with a circular hole: 2 loops, 4 + 1 corners")
    call cbf_geometry_corner(g, 5, loop=loop, n_c=n_c)
    call check(loop == 2 .and. n_c == 2, "the smooth hole has one corner with n_c 2")
  end subroutine test_lines_with_trailing_blanks

  ! A fixed-length text variable and a fixed-length file name, both padded with blanks.
  subroutine test_padded_text_and_file_name()
    type(cbf_geometry) :: g
    character(len=500) :: text
    character(len=400) :: path
    real(c_double) :: area, h
    integer :: loops, corners
    text = "crossblock 1" // nl // "rect 0 0 3 1" // nl
    call cbf_geometry_parse(ctx, text, g, ierr=ierr)
    call check_status(ierr, CB_OK, "parse a padded text variable")
    call cbf_geometry_measures(g, area=area)
    call check(area == 3, "padded text: area 3")

    path = dir // "/naca0012.cbg"
    call cbf_geometry_load(ctx, path, g, ierr)
    call check_status(ierr, CB_OK, "load a padded file name")
    if (ierr /= CB_OK) write (*, '(a)') cbf_context_errmsg(ctx)
    call cbf_geometry_counts(g, loops=loops, corners=corners)
    call check(loops == 2 .and. corners == 5, "naca0012: 2 loops, 5 corners")
    call cbf_geometry_measures(g, target_size=h)
    call check(h == 0.1_c_double, "naca0012: size 0.1")
  end subroutine test_padded_text_and_file_name

  subroutine test_features()
    type(cbf_geometry) :: g
    real(c_double), allocatable :: xy(:, :)
    integer :: features, metric
    call cbf_geometry_load(ctx, dir // "/feature.cbg", g, ierr)
    call check_status(ierr, CB_OK, "load feature.cbg")
    call cbf_geometry_counts(g, features=features, metric_samples=metric)
    call check(features == 1 .and. metric == 2, "feature.cbg: 1 feature, 2 metric samples")
    call cbf_geometry_feature(g, 1, xy, ierr)
    call check_status(ierr, CB_OK, "feature 1")
    call check(size(xy, 1) == 2 .and. size(xy, 2) == 3, "feature 1 is (2, 3)")
    if (size(xy, 2) == 3) then
      call check(all(xy(:, 1) == [0.5_c_double, 0.3_c_double]) .and. &
                 all(xy(:, 3) == [2.5_c_double, 0.5_c_double]), "feature 1: x, y in order")
    end if
    call cbf_geometry_feature(g, 2, xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "feature 2 does not exist")
    call check(size(xy, 2) == 0, "a failed feature view is empty")
    call cbf_geometry_feature(g, 0, xy, ierr)
    call check_status(ierr, CB_ERR_USAGE, "feature 0 does not exist")
  end subroutine test_features

  ! Triangle's .poly, by the name's extension and by the format argument.
  subroutine test_poly()
    type(cbf_geometry) :: g
    character(len=40) :: lines(11)
    real(c_double), allocatable :: xy(:, :)
    integer :: loops
    lines = [character(len=40) :: "4 2 0 0", "0 0 0", "1 1 0", "2 1 1", "3 0 1", "4 0", &
             "0 0 1", "1 1 2", "2 2 3", "3 3 0", "0"]
    call cbf_geometry_parse(ctx, lines, g, name="square.poly", ierr=ierr)
    call check_status(ierr, CB_OK, "parse .poly by its name")
    call cbf_geometry_counts(g, loops=loops)
    call cbf_geometry_loop(g, 1, xy)
    call check(loops == 1 .and. size(xy, 2) == 4 .and. twice_area(xy) == 2, ".poly: the unit square")
    call cbf_geometry_parse(ctx, lines, g, name="square.txt", format=CB_FORMAT_POLY, ierr=ierr)
    call check_status(ierr, CB_OK, "parse .poly by the format argument")
    call cbf_geometry_parse(ctx, lines, g, name="square.txt", ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "the same as format v1 is a parse error")
  end subroutine test_poly

  subroutine test_built_geometry()
    type(cbf_geometry) :: g
    real(c_double) :: outer(2, 4), big(2, 8), area, h
    real(c_double), allocatable :: xy(:, :)
    integer :: loops, features, corners, metric
    call cbf_geometry_create(ctx, g, ierr)
    call check_status(ierr, CB_OK, "create a geometry")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "validate without a loop")
    call check(index(cbf_context_errmsg(ctx), "geometry: error: ") == 1, "a built geometry is named geometry")
    ! Clockwise on purpose: the library turns the outer loop counter-clockwise.
    outer = reshape([0d0, 0d0, 0d0, 1d0, 4d0, 1d0, 4d0, 0d0], [2, 4])
    call cbf_geometry_add_loop(g, outer, [.false., .false., .false., .false.], ierr)
    call check_status(ierr, CB_OK, "add a loop with corner marks")
    ! A hole from every other column of a larger array: a non-contiguous section.
    big = 0
    big(:, 1) = [1.0d0, 0.25d0]
    big(:, 3) = [1.5d0, 0.25d0]
    big(:, 5) = [1.5d0, 0.75d0]
    big(:, 7) = [1.0d0, 0.75d0]
    call cbf_geometry_add_loop(g, big(:, 1:8:2), ierr=ierr)
    call check_status(ierr, CB_OK, "add a loop from a non-contiguous section")
    call cbf_geometry_add_feature(g, reshape([2.5d0, 0.2d0, 3.5d0, 0.8d0], [2, 2]), ierr)
    call check_status(ierr, CB_OK, "add a feature")
    call cbf_geometry_add_metric(g, 2.0d0, 0.5d0, 0.05d0, 0.1d0, 30d0, ierr)
    call check_status(ierr, CB_OK, "add a metric sample")
    call cbf_geometry_set_size(g, 0.125d0, ierr)
    call check_status(ierr, CB_OK, "set the size")
    call cbf_geometry_set_size(g, -1d0, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a negative size")
    call cbf_geometry_set_weights(g, 10d0, 20d0, ierr)
    call check_status(ierr, CB_OK, "set the weights")
    call cbf_geometry_set_weights(g, -1d0, 20d0, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a negative weight")
    call cbf_geometry_counts(g, loops, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "no views before validation")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_OK, "validate the built geometry")
    if (ierr /= CB_OK) write (*, '(a)') cbf_context_errmsg(ctx)
    call cbf_geometry_counts(g, loops, features, corners, metric)
    call check(loops == 2 .and. features == 1 .and. corners == 8 .and. metric == 1, "built: counts 2 1 8 1")
    call cbf_geometry_measures(g, area, h)
    call check(area == 3.75_c_double .and. h == 0.125_c_double, "built: area 4 - 0.25, size 0.125")
    call cbf_geometry_loop(g, 1, xy)
    call check(twice_area(xy) == 8, "built: the outer loop turned counter-clockwise")
    call cbf_geometry_loop(g, 2, xy)
    call check(twice_area(xy) == -0.5_c_double, "built: the hole clockwise")
    call check(any(xy(1, :) == 1.5_c_double .and. xy(2, :) == 0.75_c_double), "built: the section's points")
  end subroutine test_built_geometry

  ! Zero-length and badly shaped arrays get the right error, never a crash.
  subroutine test_empty_and_bad_arrays()
    type(cbf_geometry) :: g, empty_text
    real(c_double) :: none(2, 0), three(3, 4)
    character(len=10) :: no_lines(0)
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, none, ierr=ierr)
    call check_status(ierr, CB_OK, "a 0-point loop is accepted by add_loop")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "a 0-point loop is refused by validate")
    call check(index(cbf_context_errmsg(ctx), "geometry: error: loop 0") == 1, &
               "the message names the loop (0-based, as the C API): " // cbf_context_errmsg(ctx))
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, none, corners=[logical ::], ierr=ierr)
    call check_status(ierr, CB_OK, "a 0-point loop with 0 corner marks")
    call cbf_geometry_add_feature(g, none, ierr)
    call check_status(ierr, CB_OK, "a 0-point feature is accepted by add_feature")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "and refused by validate")

    call cbf_geometry_create(ctx, g)
    three = 0
    call cbf_geometry_add_loop(g, three, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "xy(3, n) is not (2, n)")
    call check(index(cbf_context_errmsg(ctx), "cb_geometry_add_loop") > 0, "the message names the call")
    call cbf_geometry_add_loop(g, three(1:2, :), [.true.], ierr)
    call check_status(ierr, CB_ERR_USAGE, "corners of another length than xy")
    call cbf_geometry_add_feature(g, three, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a feature xy(3, n)")

    call cbf_geometry_parse(ctx, "", empty_text, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "an empty text")
    call cbf_geometry_parse(ctx, "    ", empty_text, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "a blank text")
    call cbf_geometry_parse(ctx, no_lines, empty_text, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "an empty array of lines")
    call cbf_geometry_counts(empty_text, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "the handle of a failed parse is null")
  end subroutine test_empty_and_bad_arrays

  subroutine test_write_round_trip()
    type(cbf_geometry) :: g, back
    character(len=:), allocatable :: text
    real(c_double), allocatable :: a(:, :), b(:, :)
    integer :: i, loops, loops_back
    call cbf_geometry_load(ctx, dir // "/naca0012.cbg", g)
    text = cbf_geometry_write(g, ierr)
    call check_status(ierr, CB_OK, "write")
    call check(index(text, "crossblock 1" // nl) == 1, "the text starts with crossblock 1")
    call check(text(len(text):) == nl, "the text ends with a new line")
    call cbf_geometry_parse(ctx, text, back, name="copy.cbg", ierr=ierr)
    call check_status(ierr, CB_OK, "parse the written text")
    call cbf_geometry_counts(g, loops=loops)
    call cbf_geometry_counts(back, loops=loops_back)
    call check(loops == loops_back, "the same loops")
    do i = 1, loops
      call cbf_geometry_loop(g, i, a)
      call cbf_geometry_loop(back, i, b)
      call check(size(a, 2) == size(b, 2), "the same number of points")
      if (size(a, 2) == size(b, 2)) call check(all(a == b), "the same points, bit for bit")
    end do
  end subroutine test_write_round_trip

  ! Names from the text and by calls, 1-based numbers, C's 0-based default names.
  subroutine test_names()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: name, text
    call cbf_geometry_parse(ctx, "crossblock 1" // nl // "rect 0 0 4 4" // nl // "circle 2 2 1 24 port" // nl // &
                            "feature" // nl // "p 0.5 2" // nl // "p 0.9 2" // nl // "end" // nl, g, ierr=ierr)
    call check_status(ierr, CB_OK, "parse a text with a named circle")
    call check(cbf_geometry_loop_name(g, 1) == "loop_0", "loop 1 unnamed: loop_0")
    call check(cbf_geometry_loop_name(g, 2) == "port", "loop 2: port")
    call check(cbf_geometry_feature_name(g, 1) == "feature_0", "feature 1 unnamed: feature_0")
    call cbf_geometry_set_loop_name(g, 1, "farfield   ", ierr) ! trailing blanks are not the name's
    call check_status(ierr, CB_OK, "name loop 1")
    call cbf_geometry_set_feature_name(g, 1, "cut.1", ierr)
    call check_status(ierr, CB_OK, "name feature 1")
    name = cbf_geometry_loop_name(g, 1)
    call check(name == "farfield" .and. len(name) == 8, "loop 1: farfield, no blanks")
    call check(cbf_geometry_feature_name(g, 1) == "cut.1", "feature 1: cut.1")
    call cbf_geometry_set_loop_name(g, 2, "farfield", ierr)
    call check_status(ierr, CB_ERR_USAGE, "a name another loop has")
    call check(index(cbf_context_errmsg(ctx), "already loop 0's") > 0, "the message names the other loop")
    call cbf_geometry_set_loop_name(g, 2, "Inf", ierr)
    call check_status(ierr, CB_ERR_USAGE, "a number is no name")
    call cbf_geometry_set_loop_name(g, 3, "x", ierr)
    call check_status(ierr, CB_ERR_USAGE, "loop 3 does not exist")
    name = cbf_geometry_loop_name(g, 0, ierr)
    call check_status(ierr, CB_ERR_USAGE, "loop 0 does not exist")
    call check(name == "", "a failed name is empty")
    name = cbf_geometry_feature_name(g, 2, ierr)
    call check_status(ierr, CB_ERR_USAGE, "feature 2 does not exist")
    text = cbf_geometry_write(g)
    call check(index(text, "loop farfield" // nl) > 0 .and. index(text, "loop port" // nl) > 0 .and. &
               index(text, "feature cut.1" // nl) > 0, "written with the names")
  end subroutine test_names

  ! A grade by a default name (0-based, as in C), bad values refused at the call, an unknown
  ! name at validation; written back.
  subroutine test_grades()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: text
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 4d0, 0d0, 4d0, 3d0, 0d0, 3d0], [2, 4]), ierr=ierr)
    call cbf_geometry_add_grade(g, "loop_0", 0.05d0, 0.5d0, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a grade's rate below 1")
    call cbf_geometry_add_grade(g, "loop_0  ", 0.05d0, 1.25d0, ierr)
    call check_status(ierr, CB_OK, "a grade on loop_0")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_OK, "validate with a grade")
    text = cbf_geometry_write(g)
    call check(index(text, "grade loop_0 0.05 1.25" // nl) > 0, "the grade written back")
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 4d0, 0d0, 4d0, 3d0, 0d0, 3d0], [2, 4]), ierr=ierr)
    call cbf_geometry_add_grade(g, "wall", 0.05d0, 1.25d0, ierr)
    call check_status(ierr, CB_OK, "a grade on a name not yet known")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "a grade naming no part")
    call check(index(cbf_context_errmsg(ctx), "names 'wall'") > 0, "the message names the grade")
  end subroutine test_grades

  ! A layer by a default name, bad values refused at the call, a feature's name at validation;
  ! written back.
  subroutine test_layers()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: text
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 4d0, 0d0, 4d0, 3d0, 0d0, 3d0], [2, 4]), ierr=ierr)
    call cbf_geometry_add_layer(g, "loop_0", 0.01d0, 1.2d0, 0d0, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a layer's thickness 0")
    call cbf_geometry_add_layer(g, "loop_0  ", 0.01d0, 1.25d0, 0.1d0, ierr)
    call check_status(ierr, CB_OK, "a layer on loop_0")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_OK, "validate with a layer")
    text = cbf_geometry_write(g)
    call check(index(text, "layer loop_0 0.01 1.25 0.1" // nl) > 0, "the layer written back")
    call cbf_geometry_create(ctx, g)
    call cbf_geometry_add_loop(g, reshape([0d0, 0d0, 4d0, 0d0, 4d0, 3d0, 0d0, 3d0], [2, 4]), ierr=ierr)
    call cbf_geometry_add_feature(g, reshape([1d0, 1d0, 2d0, 1d0], [2, 2]), ierr=ierr)
    call cbf_geometry_add_layer(g, "feature_0", 0.01d0, 1.25d0, 0.1d0, ierr)
    call check_status(ierr, CB_OK, "a layer on a name not yet known")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "a layer naming a feature")
    call check(index(cbf_context_errmsg(ctx), "a boundary layer grows from a loop") > 0, "the message says why")
  end subroutine test_layers

  subroutine test_every_example()
    character(len=20), parameter :: names(6) = [character(len=20) :: "square.cbg", "disk.cbg", &
        "lshape.cbg", "square_hole.cbg", "naca0012.cbg", "feature.cbg"]
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    integer :: i, loops
    do i = 1, size(names)
      call cbf_context_reset(ctx) ! each file in a fresh arena
      call cbf_geometry_load(ctx, dir // "/" // names(i), g, ierr)
      call check_status(ierr, CB_OK, "load " // trim(names(i)))
      if (ierr /= CB_OK) cycle
      call cbf_geometry_counts(g, loops=loops)
      call check(loops >= 1, "at least one loop")
      call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
      call check_status(ierr, CB_OK, "decompose " // trim(names(i)))
      call check(index(cbf_result_report(r), '"status": "ok"') > 0, "report ok")
    end do
  end subroutine test_every_example

end program test_geometry
