! The checks of the Fortran tests: count every check, print only the failures, and end with
! "fortran_<name>: N passed, M failed" and `error stop 1` on any failure.
module checks
  use, intrinsic :: iso_fortran_env, only: error_unit
  implicit none
  private
  public :: check, check_status, finish, geometry_dir

  integer, save :: passed = 0
  integer, save :: failed = 0

contains

  subroutine check(condition, what)
    logical, intent(in) :: condition
    character(len=*), intent(in) :: what
    if (condition) then
      passed = passed + 1
    else
      failed = failed + 1
      write (error_unit, '(a)') "check failed: " // what
    end if
  end subroutine check

  ! A status compared with the one expected, both printed on a failure.
  subroutine check_status(got, expected, what)
    integer, intent(in) :: got, expected
    character(len=*), intent(in) :: what
    character(len=80) :: detail
    write (detail, '(a,i0,a,i0)') " (status ", got, ", expected ", expected
    call check(got == expected, what // trim(detail) // ")")
  end subroutine check_status

  subroutine finish(name)
    character(len=*), intent(in) :: name
    write (*, '(a,a,i0,a,i0,a)') name, ": ", passed, " passed, ", failed, " failed"
    if (failed > 0) error stop 1
  end subroutine finish

  ! The folder of the example geometries: the first command-line argument, or
  ! examples/geometries (the tests run from the repository root).
  function geometry_dir() result(dir)
    character(len=:), allocatable :: dir
    integer :: length, stat
    call get_command_argument(1, length=length, status=stat)
    if (stat /= 0 .or. length == 0) then
      dir = "examples/geometries"
      return
    end if
    allocate(character(len=length) :: dir)
    call get_command_argument(1, dir)
  end function geometry_dir

end module checks
