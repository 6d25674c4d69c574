/*
 * decompose.c - crossblock from C, start to finish: load a geometry file, decompose it,
 * print what was found (corners, the cross-field's singularities, the blocks of the layout,
 * the divisions of their sides and the quad mesh's structured grids) and the JSON report.
 * Read this first; the header crossblock.h is the manual for each call.
 *
 *   cc -std=c99 decompose.c $(pkg-config --cflags --libs crossblock) -o decompose
 *   ./decompose [FILE]     FILE: .cbg (format v1) or .poly; default examples/geometries/naca0012.cbg
 *
 * Exit status as the crossblock command: 0 ok, 2 bad input (the message says where),
 * 3 a stage failed, 4 out of memory.
 */
#include <crossblock.h>
#include <stdio.h>

int main(int argc, char** argv) {
    const char* path = argc > 1 ? argv[1] : "examples/geometries/naca0012.cbg";
    cb_context* ctx = NULL;
    cb_geometry* g = NULL;
    cb_result* r = NULL;
    cb_options options;
    int32_t loops = 0, features = 0, corners = 0, samples = 0, i;
    int32_t singularities = 0, field_corners = 0, chi = 0, n_vertices = 0, n_triangles = 0;
    int32_t nodes = 0, arcs = 0, blocks = 0, separatrices = 0, t_junctions = 0;
    int32_t division_status = 0, transition_blocks = 0, zero_segments = 0;
    int32_t mesh_vertices = 0, quads = 0, grids = 0, irregular = 0;
    double min_jacobian = 0, mean_jacobian = 0;
    double objective = 0, bound = 0;
    double area = 0, size = 0;
    const char* json = NULL;
    cb_status status;

    /* A context owns everything made in it (geometries, results, the arrays they hand out)
       until cb_context_destroy. This one grows on the heap; cb_context_create_fixed(buffer,
       sizeof buffer, &ctx) would use only a buffer of yours instead. */
    if (cb_context_create(NULL, NULL, NULL, &ctx) != CB_OK) {
        fprintf(stderr, "decompose: out of memory\n");
        return 4;
    }

    /* Parsed and validated at once. On bad input nothing is made and the message reads
       "file:line:column: error: ..." (cb_context_error_location gives the numbers). */
    status = cb_geometry_load(ctx, path, &g);
    if (status != CB_OK) {
        fprintf(stderr, "%s\n", cb_context_errmsg(ctx));
        cb_context_destroy(ctx);
        return status == CB_ERR_NOMEM ? 4 : 2;
    }

    /* What the geometry stage found. Indices are 0-based; loop 0 is the outer loop. */
    cb_geometry_counts(g, &loops, &features, &corners, &samples);
    cb_geometry_measures(g, &area, &size);
    printf("%s: loops %d (holes %d), features %d, corners %d, metric samples %d\n", path,
           (int)loops, (int)(loops - 1), (int)features, (int)corners, (int)samples);
    printf("  area %g, target size %g\n", area, size);
    for (i = 0; i < loops; ++i) {
        const double* xy; /* n x 2 doubles: x0, y0, x1, y1, ... valid while the context is */
        int32_t n;
        cb_geometry_loop(g, i, &xy, &n);
        printf("  loop %d: %d points from (%g, %g)%s\n", (int)i, (int)n, xy[0], xy[1],
               i == 0 ? ", the outer loop, counter-clockwise" : ", a hole, clockwise");
    }
    for (i = 0; i < corners; ++i) {
        int32_t loop, vertex, n_c;
        double angle;
        cb_geometry_corner(g, i, &loop, &vertex, &angle, &n_c);
        printf("  corner %d: loop %d vertex %d, %.1f degrees, n_c = %d\n", (int)i, (int)loop,
               (int)vertex, angle, (int)n_c);
    }

    /* The pipeline, up to options.until: by default every stage, the quad mesh last. A layout
       that is not all four-sided blocks, blocks no division numbers fit, or a mesh that would
       keep an inverted quad is CB_ERR_STAGE, never a result. */
    cb_options_init(&options, sizeof options);
    status = cb_decompose(ctx, g, &options, &r);
    if (status != CB_OK) {
        fprintf(stderr, "%s\n", cb_context_errmsg(ctx));
        cb_context_destroy(ctx);
        return status == CB_ERR_NOMEM ? 4 : 3;
    }

    /* The triangulation, and the cross-field on it: a cross per vertex, singular triangles
       (k = valence - 4: -1 is a 3-valent node of the block layout, +1 a 5-valent one) and
       the boundary fans where separatrices start. */
    cb_result_triangles(r, NULL, &n_vertices, NULL, &n_triangles);
    cb_result_field_counts(r, &singularities, &field_corners, &chi);
    printf("  triangulation: %d vertices, %d triangles\n", (int)n_vertices, (int)n_triangles);
    printf("  cross-field: %d singularities, %d corners, Euler characteristic %d\n",
           (int)singularities, (int)field_corners, (int)chi);
    for (i = 0; i < singularities; ++i) {
        int32_t k, triangle;
        double x, y;
        cb_result_singularity(r, i, &k, &x, &y, NULL, &triangle);
        printf("  singularity %d: k = %+d (%d-valent) at (%.4f, %.4f), triangle %d\n", (int)i,
               (int)k, (int)(k + 4), x, y, (int)triangle);
    }

    /* The layout: nodes (singular points, corners, where separatrices end) joined by arcs,
       and the blocks they bound, each with four corner nodes, counter-clockwise. */
    cb_result_layout_counts(r, &nodes, &arcs, &blocks, &separatrices, &t_junctions);
    printf("  layout: %d blocks, %d nodes, %d arcs, %d separatrices (%d T-junctions)\n", (int)blocks,
           (int)nodes, (int)arcs, (int)separatrices, (int)t_junctions);
    for (i = 0; i < blocks; ++i) {
        int32_t corners[4], c;
        double area;
        cb_result_block(r, i, corners, &area);
        printf("  block %d: area %.4g, corners", (int)i, area);
        for (c = 0; c < 4; ++c) {
            double x, y;
            cb_result_layout_node(r, corners[c], NULL, &x, &y, NULL, NULL);
            printf(" (%.3f, %.3f)", x, y);
        }
        printf("\n");
    }

    /* The divisions: a number of mesh intervals per arc (its target is the arc's length in
       target sizes), each block an m x n grid (opposite sides alike) or, where a chain of
       grids cannot close, a transition block (opposite sides differing by one). */
    cb_result_divisions_summary(r, &division_status, &objective, &bound, NULL, &transition_blocks,
                                &zero_segments);
    printf("  divisions: %s, objective %.4g (bound %.4g), %d transition blocks, %d arcs collapsed\n",
           division_status == CB_DIVISIONS_OPTIMAL ? "optimal" : "feasible (a search limit stopped it)",
           objective, bound, (int)transition_blocks, (int)zero_segments);
    for (i = 0; i < blocks; ++i) {
        int32_t n_sides[4], transition;
        cb_result_block_divisions(r, i, n_sides, &transition);
        printf("  block %d: sides divided %d %d %d %d%s\n", (int)i, (int)n_sides[0], (int)n_sides[1],
               (int)n_sides[2], (int)n_sides[3], transition ? " (transition block)" : "");
    }

    /* The quad mesh: a structured grid of ni x nj quads per block (six per transition block),
       conforming across the blocks. cb_result_quad_mesh gives all the quads at once,
       cb_result_plot3d and cb_result_connectivity the grids as files for a CFD code. */
    cb_result_mesh_summary(r, &mesh_vertices, &quads, &grids, &irregular, &min_jacobian, &mean_jacobian);
    printf("  mesh: %d quads, %d vertices, %d grids, %d irregular vertices, scaled Jacobian min %.3f, mean %.3f\n",
           (int)quads, (int)mesh_vertices, (int)grids, (int)irregular, min_jacobian, mean_jacobian);
    for (i = 0; i < grids; ++i) {
        int32_t block, patch, ni, nj;
        const double* xy; /* (ni + 1) x (nj + 1) points, point (a, b) at xy[2 * (b * (ni + 1) + a)] */
        cb_result_grid(r, i, &block, &patch, &ni, &nj, NULL, &xy);
        printf("  grid %d: block %d patch %d, %d x %d quads from (%.3f, %.3f)\n", (int)i, (int)block, (int)patch,
               (int)ni, (int)nj, xy[0], xy[1]);
    }

    /* The JSON report (keys are added, never renamed), NUL-terminated, in the arena. */
    cb_result_report(r, &json, NULL);
    fputs(json, stdout);

    cb_context_destroy(ctx); /* frees everything at once */
    return 0;
}
