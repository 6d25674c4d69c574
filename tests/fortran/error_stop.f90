! Without ierr, a failing call ends the program: "crossblock: <call>: <message>" on
! error_unit, then `error stop`. Run by error_stop.sh: error_stop parse | load | handle
program error_stop
  use crossblock
  implicit none
  type(cbf_context) :: ctx
  type(cbf_geometry) :: g
  character(len=16) :: mode
  character(len=1), parameter :: nl = new_line("a")
  call get_command_argument(1, mode)
  call cbf_context_create(ctx)
  select case (mode)
  case ("parse")
    call cbf_geometry_parse(ctx, "crossblock 1" // nl // "loop" // nl // "  p 0 zero" // nl // "end", g, "bad.cbg")
  case ("load")
    call cbf_geometry_load(ctx, "no/such/file.cbg    ", g)
  case ("handle")
    call cbf_geometry_validate(g)
  case default
    print '(a)', "usage: error_stop parse | load | handle"
    stop
  end select
  print '(a)', "not reached"
end program error_stop
