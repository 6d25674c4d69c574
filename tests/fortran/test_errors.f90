! Errors from Fortran (design §3, §6): a bad input's status, message, line, column and
! offset; files that cannot be read; messages of any length; null handles; status strings;
! every stage implemented, and one past the mesh refused. Run: fortran_errors examples/geometries
program test_errors
  use, intrinsic :: iso_c_binding, only: c_associated, c_double, c_int64_t, c_loc, c_size_t, c_sizeof
  use crossblock
  use checks
  implicit none

  integer(c_int64_t), target, save :: buffer(131072) ! 1 MiB
  type(cbf_context) :: ctx
  character(len=:), allocatable :: dir
  character(len=1), parameter :: nl = new_line("a")
  integer :: ierr

  dir = geometry_dir()
  call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer), ierr)
  call check_status(ierr, CB_OK, "create a fixed context")
  if (ierr /= CB_OK) call finish("fortran_errors")

  call test_parse_error_and_location()
  call test_geometry_error()
  call test_files()
  call test_long_message()
  call test_limits()
  call test_status_strings()
  call test_null_handles()
  call test_stages()
  call test_contexts_are_independent()

  call cbf_context_destroy(ctx)
  deallocate(dir) ! a main program's allocatables outlive it: leak checkers would complain
  call finish("fortran_errors")

contains

  subroutine test_parse_error_and_location()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: text, message
    character(len=32) :: name
    integer :: line, column
    integer(c_int64_t) :: offset
    text = "crossblock 1" // nl // "loop" // nl // "  p 0 zero" // nl // "end" // nl
    name = "bad.cbg" ! padded with blanks: they are not part of the name
    call cbf_geometry_parse(ctx, text, g, name, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "a bad number")
    call check(.not. c_associated(g%ptr), "no geometry on failure")
    message = cbf_context_errmsg(ctx)
    call check(index(message, "bad.cbg:3:7: error: ") == 1, "message bad.cbg:3:7: error: ...: " // message)
    call check(index(message, "zero") > 0, "the message quotes the bad token")
    call cbf_context_error_location(ctx, line, column, offset, ierr)
    call check_status(ierr, CB_OK, "error location")
    call check(line == 3 .and. column == 7, "line 3, column 7")
    call check(offset == int(index(text, "zero") - 1, c_int64_t), "offset: 0-based byte offset of the token")
    ! The location stays until the next call that can fail; the message too.
    call check(cbf_context_errmsg(ctx) == message, "errmsg does not clear the message")
    call cbf_context_error_location(ctx, line=line)
    call check(line == 3, "error_location does not clear it either")

    ! The same text as lines: the same line numbers.
    call cbf_geometry_parse(ctx, [character(len=20) :: "crossblock 1", "", "rect 0 0 1 1", "bogus 1 2"], &
                            g, "lines.cbg", ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "an unknown keyword")
    call check(index(cbf_context_errmsg(ctx), "lines.cbg:4:1: error: ") == 1, &
               "unknown keyword at lines.cbg:4:1: " // cbf_context_errmsg(ctx))

    ! A success clears the message and the location.
    call cbf_geometry_parse(ctx, "crossblock 1" // nl // "rect 0 0 1 1", g, ierr=ierr)
    call check_status(ierr, CB_OK, "a good parse")
    call check(cbf_context_errmsg(ctx) == "", "the message is cleared")
    call cbf_context_error_location(ctx, line, column, offset)
    call check(line == 0 .and. column == 0 .and. offset == -1, "no location: 0, 0, -1")
  end subroutine test_parse_error_and_location

  subroutine test_geometry_error()
    type(cbf_geometry) :: g
    integer :: line
    ! Two squares that cross.
    call cbf_geometry_parse(ctx, "crossblock 1" // nl // "rect 0 0 2 2" // nl // "rect 1 1 3 3" // nl, g, &
                            "cross.cbg", ierr=ierr)
    call check_status(ierr, CB_ERR_GEOMETRY, "crossing loops")
    call check(index(cbf_context_errmsg(ctx), "cross.cbg:") == 1, "a geometry error names the file")
    call cbf_context_error_location(ctx, line=line)
    call check(line == 2 .or. line == 3, "and the line of a loop")
  end subroutine test_geometry_error

  subroutine test_files()
    type(cbf_geometry) :: g
    character(len=300) :: path
    integer :: line
    integer(c_int64_t) :: offset
    path = dir // "/no_such_file.cbg"
    call cbf_geometry_load(ctx, path, g, ierr)
    call check_status(ierr, CB_ERR_IO, "a missing file")
    call check(index(cbf_context_errmsg(ctx), trim(path) // ": error: cannot open") == 1, &
               "the message names the path, without its trailing blanks: " // cbf_context_errmsg(ctx))
    call cbf_context_error_location(ctx, line=line, offset=offset)
    call check(line == 0 .and. offset == -1, "an I/O error has no text location")
    call cbf_geometry_load(ctx, "geometry.txt", g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "an unknown extension")
    call cbf_geometry_load(ctx, "no_such_surface.obj   ", g, ierr)
    call check_status(ierr, CB_ERR_IO, "a missing surface mesh (padded name)")
    call cbf_geometry_load(ctx, "", g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "an empty path")
  end subroutine test_files

  ! Messages are as long as they need to be: with a 300-character name the message is longer
  ! than the 256 characters a fixed-length buffer would typically hold, and comes back whole.
  ! (The library shortens very long names in its messages to their first 200 characters.)
  subroutine test_long_message()
    type(cbf_geometry) :: g
    character(len=300) :: name
    character(len=:), allocatable :: message
    character(len=*), parameter :: tail = "(this library reads version 1)"
    integer :: i
    do i = 1, len(name)
      name(i:i) = achar(iachar("a") + modulo(i, 26))
    end do
    name(len(name) - 3:) = ".cbg"
    call cbf_geometry_parse(ctx, "crossblock 2", g, name, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "an unsupported version")
    message = cbf_context_errmsg(ctx)
    call check(len(message) > 256, "a message longer than 256 characters")
    call check(index(message, name(1:200)) == 1, "it starts with the name")
    call check(index(message, ":1:12: error: format version 2") > 200, "then the location and the error")
    call check(len(message) >= len(tail), "the message is long enough for its end")
    if (len(message) >= len(tail)) call check(message(len(message) - len(tail) + 1:) == tail, &
                                               "it ends where the message ends: " // message)
  end subroutine test_long_message

  subroutine test_limits()
    type(cbf_geometry) :: g
    character(len=:), allocatable :: text
    text = "crossblock 1" // nl // "# " // repeat("x", CB_MAX_LINE_LENGTH) // nl // "rect 0 0 1 1" // nl
    call cbf_geometry_parse(ctx, text, g, "long.cbg", ierr=ierr)
    call check_status(ierr, CB_ERR_LIMIT, "a line longer than CB_MAX_LINE_LENGTH")
    call check(index(cbf_context_errmsg(ctx), "long.cbg:2:") == 1, "at line 2")
  end subroutine test_limits

  subroutine test_status_strings()
    integer :: code
    do code = CB_OK, CB_ERR_INTERNAL
      call check(len(cbf_status_string(code)) > 0, "every status has a description")
    end do
    call check(cbf_status_string(CB_ERR_NOMEM) == "out of memory", "CB_ERR_NOMEM: out of memory")
    call check(cbf_status_string(CB_ERR_NOT_IMPLEMENTED) /= cbf_status_string(CB_ERR_STAGE), &
               "distinct codes, distinct descriptions")
    call check(len(cbf_status_string(-1)) > 0, "a negative code gets a description too")
    call check(len(cbf_status_string(1000)) > 0, "an unknown code too")
  end subroutine test_status_strings

  ! Handles never created, or from failed calls, give CB_ERR_USAGE, never a crash.
  subroutine test_null_handles()
    type(cbf_context) :: none
    type(cbf_geometry) :: g, g2
    type(cbf_result) :: r
    real(c_double) :: xy(2, 3)
    integer :: line
    character(len=:), allocatable :: s
    call check(cbf_context_errmsg(none) == "", "errmsg of a null context is empty")
    call cbf_context_reset(none, ierr)
    call check_status(ierr, CB_ERR_USAGE, "reset a null context")
    call cbf_context_error_location(none, line, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "error location of a null context")
    call cbf_context_memory(none, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "memory of a null context")
    call cbf_context_set_memory_limit(none, 0_c_size_t, ierr)
    call check_status(ierr, CB_ERR_USAGE, "memory limit of a null context")
    call cbf_geometry_parse(none, "crossblock 1", g, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "parse in a null context")
    call cbf_geometry_load(none, dir // "/square.cbg", g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "load in a null context")
    call cbf_geometry_create(none, g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "create in a null context")
    call cbf_geometry_validate(g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "validate a null geometry")
    xy = 0
    call cbf_geometry_add_loop(g, xy, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "add to a null geometry")
    s = cbf_geometry_write(g, ierr)
    call check_status(ierr, CB_ERR_USAGE, "write a null geometry")
    call check(s == "", "and get an empty text")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "decompose a null geometry")
    call check(cbf_result_stage(r, ierr) == -1, "stage of a null result: -1")
    call check_status(ierr, CB_ERR_USAGE, "stage of a null result")
    s = cbf_result_report(r, ierr)
    call check_status(ierr, CB_ERR_USAGE, "report of a null result")
    call check(s == "", "an empty report")
    s = cbf_result_svg(r, ierr)
    call check_status(ierr, CB_ERR_USAGE, "svg of a null result")
    call cbf_result_geometry(r, g2, ierr)
    call check_status(ierr, CB_ERR_USAGE, "geometry of a null result")
    call cbf_result_field_counts(r, line, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "field counts of a null result")
    call cbf_result_singularity(r, 1, line, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "a singularity of a null result")
    call cbf_result_field_corner(r, 1, line, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "a field corner of a null result")
    call cbf_result_crosses(r, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "the crosses of a null result")
    call cbf_result_mesh_summary(r, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "the mesh summary of a null result")
    call cbf_result_mesh_figures(r, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "the mesh figures of a null result")
    call cbf_result_quad_mesh(r, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "the quad mesh of a null result")
    call cbf_result_grid(r, 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "a grid of a null result")
    call check(len(cbf_result_plot3d(r, ierr)) == 0, "no PLOT3D text of a null result")
    call check_status(ierr, CB_ERR_USAGE, "PLOT3D of a null result")
    call check(len(cbf_result_connectivity(r, ierr)) == 0, "no connectivity text of a null result")
    call check_status(ierr, CB_ERR_USAGE, "the connectivity of a null result")
  end subroutine test_null_handles

  ! Every stage is implemented: each gives a result at that stage, the default (the mesh) too;
  ! a stage past the mesh is refused.
  subroutine test_stages()
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    type(cb_options) :: options, blank
    integer :: stage
    real(c_double) :: figure
    ! Each run in a fresh arena: a field of the disk is most of the fixed megabyte.
    do stage = CB_STAGE_TRIANGULATE, CB_STAGE_MESH
      call cbf_context_reset(ctx)
      call cbf_geometry_load(ctx, dir // "/disk.cbg", g)
      call cbf_decompose(ctx, g, r, until=stage, ierr=ierr)
      call check_status(ierr, CB_OK, "every stage is implemented")
      if (ierr == CB_OK) call check(cbf_result_stage(r) == stage, "and gives its result")
      if (ierr /= CB_OK) cycle
      ! The mesh figures only from the mesh stage on.
      call cbf_result_mesh_figures(r, min_edge_metric_length=figure, ierr=ierr)
      if (stage < CB_STAGE_MESH) then
        call check_status(ierr, CB_ERR_USAGE, "no mesh figures before the mesh stage")
        call check(figure == 0, "and the figure 0")
      else
        call check_status(ierr, CB_OK, "the mesh figures at the mesh stage")
        call check(figure >= 0.05_c_double, "the shortest edge at least 1/20 of a target size")
      end if
    end do
    call cbf_context_reset(ctx)
    call cbf_geometry_load(ctx, dir // "/disk.cbg", g)
    call cbf_decompose(ctx, g, r, ierr=ierr) ! the default: every stage up to the mesh
    call check_status(ierr, CB_OK, "the default stages")
    if (ierr == CB_OK) call check(cbf_result_stage(r) == CB_STAGE_MESH, "the default runs to the mesh")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_MESH + 1, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "a stage that does not exist")
    call cbf_decompose(ctx, g, r, options=blank, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "options never initialised (struct_size 0)")
    call check(index(cbf_context_errmsg(ctx), "cb_options_init") > 0, "the message says call cb_options_init")
    call cbf_options_init(options)
    options%until = CB_STAGE_GEOMETRY
    options%min_angle_deg = 70
    call cbf_decompose(ctx, g, r, options, ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "an option out of range")
  end subroutine test_stages

  ! An error on one context leaves another's message alone.
  subroutine test_contexts_are_independent()
    type(cbf_context) :: other
    type(cbf_geometry) :: g
    call cbf_context_create(other, ierr=ierr)
    call check_status(ierr, CB_OK, "a second context, on the heap")
    call cbf_geometry_parse(ctx, "crossblock 1" // nl // "rect 0 0 1 1", g, ierr=ierr)
    call cbf_geometry_parse(other, "nonsense", g, ierr=ierr)
    call check_status(ierr, CB_ERR_PARSE, "an error on the second context")
    call check(cbf_context_errmsg(ctx) == "", "the first context has no message")
    call check(len(cbf_context_errmsg(other)) > 0, "the second has one")
    call cbf_context_destroy(other)
  end subroutine test_contexts_are_independent

end program test_errors
