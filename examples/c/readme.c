/* The C usage example of README.md, kept compiling and running by `make test`. */
#include <crossblock.h>
#include <stdio.h>
#include <string.h>

static char arena[1 << 20]; /* every byte the library will use */

int main(void) {
    const char* text = "crossblock 1\nrect 0 0 2 1\ncircle 1 0.5 0.2\n";
    cb_context* ctx; cb_geometry* g; cb_result* r; cb_options opt; const char* json;
    cb_context_create_fixed(arena, sizeof arena, &ctx);
    if (cb_geometry_parse(ctx, text, strlen(text), "demo.cbg", CB_FORMAT_CBG, &g) != CB_OK) {
        fprintf(stderr, "%s\n", cb_context_errmsg(ctx)); /* demo.cbg:3:8: error: ... */
        return 2;
    }
    cb_options_init(&opt, sizeof opt); /* every stage, up to the quad mesh */
    if (cb_decompose(ctx, g, &opt, &r) != CB_OK || cb_result_report(r, &json, NULL) != CB_OK)
        return 3;
    puts(json);
    cb_context_destroy(ctx);
    return 0;
}
