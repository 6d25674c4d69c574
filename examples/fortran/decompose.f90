! decompose.f90 - crossblock from Fortran, start to finish: load a geometry file, decompose
! it, print what was found (corners, the cross-field's singularities, the blocks of the
! layout, the divisions of their sides and the quad mesh's structured grids) and the JSON
! report. Read this first; include/crossblock.f90 explains the module, include/crossblock.h
! each call.
!
!   gfortran -c crossblock.f90                       ! the module, once, with your compiler
!   gfortran decompose.f90 crossblock.o $(pkg-config --libs crossblock) -o decompose
!   ./decompose [FILE]     FILE: .cbg (format v1) or .poly; default examples/geometries/naca0012.cbg
!
! Exit status as the crossblock command: 0 ok, 2 bad input (the message says where),
! 3 a stage failed, 4 out of memory.
program decompose
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t, c_loc, c_sizeof
  use, intrinsic :: iso_fortran_env, only: error_unit
  use crossblock
  implicit none

  ! Every byte the library uses comes from this array, which the program owns (8 MiB): no
  ! heap at all. It must stay untouched until cbf_context_destroy. (cbf_context_create(ctx)
  ! would grow on the heap instead.)
  integer(c_int64_t), target, save :: arena(1048576)
  type(cbf_context) :: ctx
  type(cbf_geometry) :: g
  type(cbf_result) :: r
  character(len=1024) :: path
  real(c_double), allocatable :: xy(:, :)
  real(c_double) :: area, target_size, angle
  real(c_double) :: x, y
  integer :: ierr, loops, features, corners, samples, i, loop, vertex, n_c
  integer :: singularities, field_corners, chi, k, triangle
  integer :: nodes, arcs, blocks, separatrices, t_junctions, block_corners(4), c
  real(c_double) :: cx(4), cy(4)
  integer :: division_status, transition_blocks, zero_segments, n_sides(4)
  real(c_double) :: objective, bound
  logical :: transition
  integer :: mesh_vertices, quads, grids, irregular, block, patch, ni, nj
  real(c_double) :: min_jacobian, mean_jacobian

  path = "examples/geometries/naca0012.cbg"
  if (command_argument_count() >= 1) call get_command_argument(1, path)

  ! Without ierr= a failing call stops the program with its message; with ierr= it returns
  ! the status (CB_OK = 0) and cbf_context_errmsg(ctx) says what went wrong.
  call cbf_context_create_fixed(ctx, c_loc(arena), c_sizeof(arena))

  ! Parsed and validated at once; the trailing blanks of path do not matter. On bad input
  ! nothing is made and the message reads "file:line:column: error: ..."
  ! (cbf_context_error_location gives the numbers).
  call cbf_geometry_load(ctx, path, g, ierr)
  if (ierr /= CB_OK) then
    write (error_unit, '(a)') cbf_context_errmsg(ctx)
    if (ierr == CB_ERR_NOMEM) stop 4
    stop 2
  end if

  ! What the geometry stage found. In the Fortran module numbers are 1-based: loop 1 is the
  ! outer loop; coordinates come as xy(2, n), point i at xy(:, i).
  call cbf_geometry_counts(g, loops, features, corners, samples)
  call cbf_geometry_measures(g, area, target_size)
  write (*, '(a,": loops ",i0," (holes ",i0,"), features ",i0,", corners ",i0,", metric samples ",i0)') &
      trim(path), loops, loops - 1, features, corners, samples
  write (*, '(a,g0.6,a,g0.6)') "  area ", area, ", target size ", target_size
  do i = 1, loops
    call cbf_geometry_loop(g, i, xy)
    if (i == 1) then
      write (*, '(a,i0,a,i0,a,g0.6,a,g0.6,a)') "  loop ", i, ": ", size(xy, 2), " points from (", &
          xy(1, 1), ", ", xy(2, 1), "), the outer loop, counter-clockwise"
    else
      write (*, '(a,i0,a,i0,a,g0.6,a,g0.6,a)') "  loop ", i, ": ", size(xy, 2), " points from (", &
          xy(1, 1), ", ", xy(2, 1), "), a hole, clockwise"
    end if
  end do
  do i = 1, corners
    call cbf_geometry_corner(g, i, loop, vertex, angle, n_c)
    write (*, '(a,i0,a,i0,a,i0,a,f0.1,a,i0)') "  corner ", i, ": loop ", loop, " vertex ", vertex, &
        ", ", angle, " degrees, n_c = ", n_c
  end do

  ! The pipeline, up to until= (default: every stage, the quad mesh last). A layout that is
  ! not all four-sided blocks, blocks no division numbers fit, or a mesh that would keep an
  ! inverted quad is CB_ERR_STAGE, never a result.
  call cbf_decompose(ctx, g, r, ierr=ierr)
  if (ierr /= CB_OK) then
    write (error_unit, '(a)') cbf_context_errmsg(ctx)
    if (ierr == CB_ERR_NOMEM) stop 4
    stop 3
  end if

  ! The cross-field: singular triangles (k = valence - 4: -1 is a 3-valent node of the block
  ! layout, +1 a 5-valent one) and the boundary fans where separatrices start.
  ! Numbers are 1-based here too: singularity 1 is the first, and its triangle is a column
  ! of the triangles array of cbf_result_triangles (C's 0-based index + 1).
  call cbf_result_field_counts(r, singularities, field_corners, chi)
  write (*, '(a,i0,a,i0,a,i0)') "  cross-field: ", singularities, " singularities, ", field_corners, &
      " corners, Euler characteristic ", chi
  do i = 1, singularities
    call cbf_result_singularity(r, i, k, x, y, triangle=triangle)
    write (*, '(a,i0,a,sp,i0,ss,a,i0,a,g0.4,a,g0.4,a,i0)') "  singularity ", i, ": k = ", k, " (", k + 4, &
        "-valent) at (", x, ", ", y, "), triangle ", triangle
  end do

  ! The layout: nodes (singular points, corners, where separatrices end) joined by arcs, and
  ! the blocks they bound, each with four corner nodes (1-based node numbers), counter-clockwise.
  ! (f7.3 rather than f0.3: Fortran 2008's f0.d leaves out the zero before the point.)
  call cbf_result_layout_counts(r, nodes, arcs, blocks, separatrices, t_junctions)
  write (*, '(a,i0,a,i0,a,i0,a,i0,a,i0,a)') "  layout: ", blocks, " blocks, ", nodes, " nodes, ", arcs, &
      " arcs, ", separatrices, " separatrices (", t_junctions, " T-junctions)"
  do i = 1, blocks
    call cbf_result_block(r, i, block_corners, area)
    do c = 1, 4
      call cbf_result_layout_node(r, block_corners(c), x=cx(c), y=cy(c))
    end do
    write (*, '(a,i0,a,g0.4,a,4(a,f7.3,a,f7.3,a))') "  block ", i, ": area ", area, ", corners", &
        (" (", cx(c), ", ", cy(c), ")", c = 1, 4)
  end do

  ! The divisions: a number of mesh intervals per arc (its target is the arc's length in
  ! target sizes), each block an m x n grid (opposite sides alike) or, where a chain of grids
  ! cannot close, a transition block (opposite sides differing by one). Sides are 1 to 4.
  call cbf_result_divisions_summary(r, division_status, objective, bound, &
                                    transition_blocks=transition_blocks, zero_segments=zero_segments)
  if (division_status == CB_DIVISIONS_OPTIMAL) then
    write (*, '(a)', advance="no") "  divisions: optimal"
  else
    write (*, '(a)', advance="no") "  divisions: feasible (a search limit stopped it)"
  end if
  write (*, '(a,g0.4,a,g0.4,a,i0,a,i0,a)') ", objective ", objective, " (bound ", bound, "), ", &
      transition_blocks, " transition blocks, ", zero_segments, " arcs collapsed"
  do i = 1, blocks
    call cbf_result_block_divisions(r, i, n_sides, transition)
    if (transition) then
      write (*, '(a,i0,a,4(1x,i0),a)') "  block ", i, ": sides divided", n_sides, " (transition block)"
    else
      write (*, '(a,i0,a,4(1x,i0))') "  block ", i, ": sides divided", n_sides
    end if
  end do

  ! The quad mesh: a structured grid of ni x nj quads per block (six per transition block),
  ! conforming across the blocks. cbf_result_quad_mesh gives all the quads at once (1-based
  ! vertex numbers), cbf_result_plot3d and cbf_result_connectivity the grids as files for a
  ! CFD code; cbf_result_grid's vertices= and xy= give a grid's points as (ni + 1, nj + 1).
  call cbf_result_mesh_summary(r, mesh_vertices, quads, grids, irregular, min_jacobian, mean_jacobian)
  write (*, '(a,i0,a,i0,a,i0,a,i0,a,f5.3,a,f5.3)') "  mesh: ", quads, " quads, ", mesh_vertices, " vertices, ", &
      grids, " grids, ", irregular, " irregular vertices, scaled Jacobian min ", min_jacobian, ", mean ", mean_jacobian
  do i = 1, grids
    call cbf_result_grid(r, i, block, patch, ni, nj)
    write (*, '(a,i0,a,i0,a,i0,a,i0,a,i0,a)') "  grid ", i, ": block ", block, " patch ", patch, ", ", ni, " x ", nj, &
        " quads"
  end do

  ! The JSON report (keys are added, never renamed), as a string of its own length.
  write (*, '(a)', advance="no") cbf_result_report(r)

  call cbf_context_destroy(ctx) ! everything made in the context goes at once
  deallocate(xy)                ! and the program's own copy of the last loop
end program decompose
