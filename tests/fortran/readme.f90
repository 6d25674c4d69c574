! The Fortran usage example of README.md, kept compiling and running by `make test`.
program readme
  use, intrinsic :: iso_c_binding, only: c_int64_t, c_loc, c_sizeof
  use crossblock
  implicit none
  integer(c_int64_t), target, save :: arena(131072) ! 1 MiB the program owns: no heap at all
  type(cbf_context) :: ctx
  type(cbf_geometry) :: g
  type(cbf_result) :: r
  integer :: ierr, loops
  call cbf_context_create_fixed(ctx, c_loc(arena), c_sizeof(arena))
  call cbf_geometry_load(ctx, "examples/geometries/naca0012.cbg", g, ierr)
  if (ierr /= CB_OK) then
    print '(a)', cbf_context_errmsg(ctx) ! naca0012.cbg:7:5: error: ...
    stop 2
  end if
  call cbf_geometry_counts(g, loops=loops) ! loop 1 is the outer loop, 2 to loops the holes
  call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY) ! no ierr: stops with the message
  print '(a)', cbf_result_report(r)
  call cbf_context_destroy(ctx)
end program readme
