! Memory from Fortran (design §4): a context inside a Fortran array, a buffer too small,
! CB_ERR_NOMEM and recovery after cbf_context_reset, the memory figures, a memory limit on a
! heap context, and an allocator written in Fortran. Run: fortran_memory examples/geometries
module fortran_allocator
  use, intrinsic :: iso_c_binding, only: c_f_pointer, c_int64_t, c_int8_t, c_intptr_t, c_loc, &
                                         c_null_ptr, c_ptr, c_size_t
  implicit none
  private
  public :: counters, pool_alloc, pool_free, failing_alloc

  ! What the callbacks saw; passed to them as `user`.
  type, bind(C) :: counters
    integer(c_int64_t) :: allocs = 0
    integer(c_int64_t) :: frees = 0
    integer(c_int64_t) :: bytes_allocated = 0
    integer(c_int64_t) :: bytes_freed = 0
    integer(c_int64_t) :: misaligned = 0
    integer(c_int64_t) :: refused = 0       ! by failing_alloc, with the last size and align
    integer(c_int64_t) :: refused_size = 0
    integer(c_int64_t) :: refused_align = 0
  end type counters

  ! A bump allocator over a Fortran array; free gives nothing back, it only counts.
  integer(c_int8_t), target, save :: pool(16777216) ! 16 MiB
  integer(c_size_t), save :: pool_used = 0

contains

  function pool_alloc(user, size, align) bind(C) result(p)
    type(c_ptr), value :: user
    integer(c_size_t), value :: size, align
    type(c_ptr) :: p
    type(counters), pointer :: seen
    integer(c_intptr_t) :: base, at
    call c_f_pointer(user, seen)
    p = c_null_ptr
    base = transfer(c_loc(pool(1)), base)
    at = base + int(pool_used, c_intptr_t)
    at = (at + int(align, c_intptr_t) - 1) / int(align, c_intptr_t) * int(align, c_intptr_t)
    if (at - base + int(size, c_intptr_t) > int(size_of_pool(), c_intptr_t)) return
    p = c_loc(pool(at - base + 1))
    pool_used = int(at - base, c_size_t) + size
    seen%allocs = seen%allocs + 1
    seen%bytes_allocated = seen%bytes_allocated + int(size, c_int64_t)
    if (modulo(transfer(p, at), int(align, c_intptr_t)) /= 0) seen%misaligned = seen%misaligned + 1
  end function pool_alloc

  subroutine pool_free(user, ptr, size) bind(C)
    type(c_ptr), value :: user, ptr
    integer(c_size_t), value :: size
    type(counters), pointer :: seen
    call c_f_pointer(user, seen)
    if (transfer(ptr, 0_c_intptr_t) == 0) return
    seen%frees = seen%frees + 1
    seen%bytes_freed = seen%bytes_freed + int(size, c_int64_t)
  end subroutine pool_free

  function failing_alloc(user, size, align) bind(C) result(p)
    type(c_ptr), value :: user
    integer(c_size_t), value :: size, align
    type(c_ptr) :: p
    type(counters), pointer :: seen
    call c_f_pointer(user, seen)
    seen%refused = seen%refused + 1
    seen%refused_size = int(size, c_int64_t)
    seen%refused_align = int(align, c_int64_t)
    p = c_null_ptr
  end function failing_alloc

  integer(c_size_t) function size_of_pool()
    size_of_pool = int(size(pool), c_size_t)
  end function size_of_pool

end module fortran_allocator

program test_memory
  use, intrinsic :: iso_c_binding, only: c_associated, c_int64_t, c_intptr_t, c_loc, c_null_ptr, &
                                         c_size_t, c_sizeof
  use crossblock
  use checks
  use fortran_allocator
  implicit none

  character(len=1), parameter :: nl = new_line("a")
  character(len=*), parameter :: square = "crossblock 1" // nl // "rect 0 0 1 1" // nl
  ! A circle of 20000 points: far more than a small arena holds.
  character(len=*), parameter :: big = "crossblock 1" // nl // "circle 0 0 1 20000" // nl
  integer :: ierr

  call test_too_small()
  call test_nomem_and_reset()
  call test_memory_limit()
  call test_fortran_allocator()
  call finish("fortran_memory")

contains

  subroutine test_too_small()
    integer(c_int64_t), target, save :: tiny(8) ! 64 bytes, below CB_CONTEXT_OVERHEAD
    type(cbf_context) :: ctx
    call cbf_context_create_fixed(ctx, c_loc(tiny), c_sizeof(tiny), ierr)
    call check_status(ierr, CB_ERR_NOMEM, "a buffer below the overhead")
    call check(.not. c_associated(ctx%ptr), "no context")
    call cbf_context_create_fixed(ctx, c_null_ptr, 100000_c_size_t, ierr)
    call check_status(ierr, CB_ERR_USAGE, "a null buffer")
  end subroutine test_too_small

  subroutine test_nomem_and_reset()
    integer(c_int64_t), target, save :: buffer(4096) ! 32 KiB
    type(cbf_context) :: ctx
    type(cbf_geometry) :: g
    type(cbf_result) :: r
    integer(c_size_t) :: used, peak, reserved, failed_request
    integer(c_intptr_t) :: base, at
    integer :: loops
    buffer = 0
    call cbf_context_create_fixed(ctx, c_loc(buffer), c_sizeof(buffer), ierr)
    call check_status(ierr, CB_OK, "a 32 KiB buffer")
    if (ierr /= CB_OK) return
    base = transfer(c_loc(buffer), base)
    at = transfer(ctx%ptr, at)
    call check(at >= base .and. at < base + c_sizeof(buffer), "the context lives in the Fortran array")
    call check(any(buffer /= 0), "the library wrote into the array")

    call cbf_geometry_parse(ctx, big, g, "big.cbg", ierr=ierr)
    call check_status(ierr, CB_ERR_NOMEM, "a big input in a small buffer")
    call check(.not. c_associated(g%ptr), "no geometry")
    call check(index(cbf_context_errmsg(ctx), "out of memory") > 0, "the message says out of memory")
    call cbf_context_memory(ctx, used, peak, reserved, failed_request, ierr)
    call check_status(ierr, CB_OK, "memory figures")
    call check(failed_request > 0, "the failed request is known")
    call check(used <= peak .and. peak <= reserved, "used <= peak <= reserved")
    call check(reserved <= c_sizeof(buffer), "reserved within the buffer")

    call cbf_context_reset(ctx, ierr)
    call check_status(ierr, CB_OK, "reset")
    call cbf_context_memory(ctx, used=used, failed_request=failed_request)
    call check(failed_request == 0, "reset forgets the failed request")
    call check(cbf_context_errmsg(ctx) == "", "and the message")

    call cbf_geometry_parse(ctx, square, g, "square.cbg", ierr=ierr)
    call check_status(ierr, CB_OK, "the context works again after reset")
    call cbf_geometry_counts(g, loops=loops)
    call check(loops == 1, "a square")
    call cbf_decompose(ctx, g, r, until=CB_STAGE_GEOMETRY, ierr=ierr)
    call check_status(ierr, CB_OK, "and decomposes")
    call check(index(cbf_result_report(r), '"arena_peak_bytes": ') > 0, "the report gives the arena's peak")
    call cbf_context_memory(ctx, peak=peak)
    call check(peak > 0 .and. peak <= c_sizeof(buffer), "a peak within the buffer")
    call cbf_context_destroy(ctx)
  end subroutine test_nomem_and_reset

  subroutine test_memory_limit()
    type(cbf_context) :: ctx
    type(cbf_geometry) :: g
    integer(c_size_t) :: reserved
    call cbf_context_create(ctx, ierr=ierr)
    call check_status(ierr, CB_OK, "a heap context")
    if (ierr /= CB_OK) return
    call cbf_context_set_memory_limit(ctx, 65536_c_size_t, ierr)
    call check_status(ierr, CB_OK, "a 64 KiB limit")
    call cbf_geometry_parse(ctx, big, g, ierr=ierr)
    call check_status(ierr, CB_ERR_NOMEM, "a big input over the limit")
    call cbf_context_memory(ctx, reserved=reserved)
    call check(reserved <= 65536, "the limit holds")
    call cbf_context_reset(ctx)
    call cbf_context_set_memory_limit(ctx, 0_c_size_t)
    call cbf_geometry_parse(ctx, big, g, ierr=ierr)
    call check_status(ierr, CB_OK, "the same input without the limit")
    call cbf_context_destroy(ctx)
  end subroutine test_memory_limit

  subroutine test_fortran_allocator()
    type(counters), target, save :: seen
    type(cbf_context) :: ctx
    type(cbf_geometry) :: g
    integer :: loops
    call cbf_context_create(ctx, pool_alloc, pool_free, c_loc(seen), ierr)
    call check_status(ierr, CB_OK, "a context on a Fortran allocator")
    if (ierr /= CB_OK) return
    call check(seen%allocs >= 1, "the context itself came from the allocator")
    call cbf_geometry_parse(ctx, big, g, "big.cbg", ierr=ierr)
    call check_status(ierr, CB_OK, "parse a big input there")
    call cbf_geometry_counts(g, loops=loops)
    call check(loops == 1, "one loop")
    call check(seen%misaligned == 0, "every block aligned as asked")
    call cbf_context_destroy(ctx)
    call check(seen%allocs > 1 .and. seen%frees == seen%allocs, "every block given back")
    call check(seen%bytes_freed == seen%bytes_allocated, "with the size it was asked for")

    call cbf_context_create(ctx, failing_alloc, pool_free, c_loc(seen), ierr)
    call check_status(ierr, CB_ERR_NOMEM, "an allocator that fails")
    call check(.not. c_associated(ctx%ptr), "no context")
    call check(seen%refused == 1 .and. seen%refused_size > 0 .and. seen%refused_align > 0, &
               "the allocator was asked once, for the context with its alignment")
    call cbf_context_create(ctx, alloc=pool_alloc, user=c_loc(seen), ierr=ierr)
    call check_status(ierr, CB_ERR_USAGE, "alloc without free_fn")
  end subroutine test_fortran_allocator

end program test_memory
