// The crossblock command (design §7): a thin client of the public C API, nothing more.
#include <crossblock.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/stat.h>
#include <unistd.h>
#define CB_HAVE_POSIX 1
#endif

namespace {

// Exit codes, as documented in --help and the README.
constexpr int kExitOk = 0, kExitUsage = 1, kExitBadInput = 2, kExitStage = 3, kExitNoMem = 4;

const char kUsage[] =
    "usage: crossblock [options] INPUT\n"
    "  INPUT                 .cbg (crossblock format v1), .poly (Triangle), or a triangulated\n"
    "                        surface: .obj .off .ply .stl .msh (to the divisions stage for now)\n"
    "  -o DIR                output folder (default .), files named after INPUT\n"
    "  --size H              target size, overrides the input's\n"
    "  --w1 W  --w2 W        weights of the size gradient and anisotropy terms (Eq. 14)\n"
    "  --smooth N            cross-field smoothing iterations (default 3)\n"
    "  --weld TOL            a surface's points closer than TOL weld (default 0: equal ones)\n"
    "  --feature-angle DEG   a surface's edges sharper than DEG are features (default 60, 0: none)\n"
    "  --until STAGE         geometry|triangulate|field|layout|divisions|mesh (default mesh)\n"
    "  --svg --msh --vtk     write a picture, a Gmsh MSH 4.1 and a legacy VTK file of the last\n"
    "                        stage (after mesh: the quad mesh, its blocks as physical groups)\n"
    "  --plot3d              write the structured grids (PLOT3D multiblock, formatted, 2D:\n"
    "                        INPUT.xyz) and their block connectivity (INPUT.conn); needs mesh\n"
    "  --su2                 write the quad mesh as an SU2 mesh (INPUT.su2), a marker per loop\n"
    "                        and feature named as in the input; needs mesh\n"
    "  --report FILE         write the JSON report (- for stdout)\n"
    "  --quiet               no progress on stderr\n"
    "  --version  --help\n"
    "exit: 0 ok, 1 usage, 2 bad input, 3 a stage failed, 4 out of memory\n";

const char* const kStages[] = {"geometry", "triangulate", "field", "layout", "divisions", "mesh"};

struct Args {
    const char* input = nullptr;
    std::string out_dir = ".";
    std::string report;
    bool svg = false, msh = false, vtk = false, plot3d = false, su2 = false, quiet = false;
    cb_options options{};
    double weld_tolerance = 0, feature_angle_deg = 60;  // cb_context_set_surface_options
};

int usage_error(const char* format, const char* what) {
    std::fprintf(stderr, "crossblock: ");
    std::fprintf(stderr, format, what);
    std::fprintf(stderr, "\n%s", kUsage);
    return kExitUsage;
}

bool number(const char* text, double* value) {
    char* end = nullptr;
    errno = 0;
    *value = std::strtod(text, &end);
    return end != text && *end == '\0' && errno == 0;
}

// Returns -1 when the arguments are good, else the exit code.
int parse_args(int argc, char** argv, Args& a) {
    cb_options_init(&a.options, sizeof a.options);
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        auto value = [&](const char* name) -> const char* {
            if (i + 1 >= argc) return nullptr;
            (void)name;
            return argv[++i];
        };
        double v = 0;
        if (arg == "--help" || arg == "-h") {
            std::fputs(kUsage, stdout);
            return kExitOk;
        } else if (arg == "--version") {
            std::printf("crossblock %s\n", cb_version_string());
            return kExitOk;
        } else if (arg == "-o") {
            const char* s = value("-o");
            if (!s) return usage_error("%s needs a folder", "-o");
            a.out_dir = s;
        } else if (arg == "--size" || arg == "--w1" || arg == "--w2" || arg == "--smooth") {
            const char* s = value(arg.c_str());
            if (!s || !number(s, &v)) return usage_error("%s needs a number", arg.c_str());
            if (arg == "--size") {
                if (!(v > 0)) return usage_error("%s must be > 0", "--size");
                a.options.size = v;
            } else if (arg == "--smooth") {
                if (!(v >= 0 && v <= 1000 && v == double(int(v))))
                    return usage_error("%s needs a whole number 0..1000", "--smooth");
                a.options.smooth_iterations = int32_t(v);
            } else {
                if (!(v >= 0)) return usage_error("%s must be >= 0", arg.c_str());
                (arg == "--w1" ? a.options.w1 : a.options.w2) = v;
            }
        } else if (arg == "--weld" || arg == "--feature-angle") {
            const char* s = value(arg.c_str());
            if (!s || !number(s, &v)) return usage_error("%s needs a number", arg.c_str());
            if (arg == "--weld") {
                if (!(v >= 0 && v < 1e300)) return usage_error("%s must be >= 0", "--weld");
                a.weld_tolerance = v;
            } else {
                if (!(v >= 0 && v <= 180)) return usage_error("%s must be in [0, 180]", "--feature-angle");
                a.feature_angle_deg = v;
            }
        } else if (arg == "--until") {
            const char* s = value("--until");
            if (!s) return usage_error("%s needs a stage", "--until");
            int stage = -1;
            for (int k = 0; k < 6; ++k)
                if (std::strcmp(s, kStages[k]) == 0) stage = k;
            if (stage < 0) return usage_error("unknown stage '%s'", s);
            a.options.until = stage;
        } else if (arg == "--report") {
            const char* s = value("--report");
            if (!s) return usage_error("%s needs a file (or -)", "--report");
            a.report = s;
        } else if (arg == "--svg") {
            a.svg = true;
        } else if (arg == "--msh") {
            a.msh = true;
        } else if (arg == "--vtk") {
            a.vtk = true;
        } else if (arg == "--plot3d") {
            a.plot3d = true;
        } else if (arg == "--su2") {
            a.su2 = true;
        } else if (arg == "--quiet") {
            a.quiet = true;
        } else if (!arg.empty() && arg[0] == '-') {
            return usage_error("unknown option '%s'", arg.c_str());
        } else if (a.input) {
            return usage_error("only one INPUT, found also '%s'", arg.c_str());
        } else {
            a.input = argv[i];
        }
    }
    if (!a.input) return usage_error("%s", "no INPUT given");
    return -1;
}

int exit_code(cb_status s) {
    switch (s) {
    case CB_OK: return kExitOk;
    case CB_ERR_USAGE: return kExitUsage;
    case CB_ERR_PARSE:
    case CB_ERR_GEOMETRY:
    case CB_ERR_LIMIT:
    case CB_ERR_IO: return kExitBadInput;
    case CB_ERR_NOMEM: return kExitNoMem;
    default: return kExitStage;
    }
}

// The output file name: DIR/stem.ext, stem being INPUT without folder and extension.
std::string output_path(const Args& a, const char* ext) {
    std::string stem = a.input;
    std::size_t slash = stem.find_last_of("/\\");
    if (slash != std::string::npos) stem = stem.substr(slash + 1);
    std::size_t dot = stem.find_last_of('.');
    if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
    return a.out_dir + "/" + stem + ext;
}

// True when path is the input file itself (the same file by device and inode where the system
// tells, else the same name): no output may overwrite the input.
bool is_input(const Args& a, const std::string& path) {
#ifdef CB_HAVE_POSIX
    struct stat in, out;
    if (stat(a.input, &in) == 0) return stat(path.c_str(), &out) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino;
#endif
    return path == a.input;
}

// Refuses, before anything is read or written, a run whose output would be its input
// (crossblock wing.msh --msh -o .). Returns -1 when none is, else the exit code.
int check_outputs(const Args& a) {
    const struct {
        bool wanted;
        const char* ext;
    } files[] = {{a.svg, ".svg"}, {a.msh, ".msh"}, {a.vtk, ".vtk"}, {a.plot3d, ".xyz"}, {a.plot3d, ".conn"},
                 {a.su2, ".su2"}};
    for (const auto& f : files) {
        std::string path = output_path(a, f.ext);
        if (f.wanted && is_input(a, path))
            return usage_error("the output %s is the input: it is never overwritten (give another -o)", path.c_str());
    }
    if (!a.report.empty() && a.report != "-" && is_input(a, a.report))
        return usage_error("the report %s is the input: it is never overwritten", a.report.c_str());
    return -1;
}

bool write_file(const std::string& path, const char* data, size_t length) {
    std::FILE* f = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
    if (!f) {
        std::fprintf(stderr, "crossblock: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
        return false;
    }
    bool ok = std::fwrite(data, 1, length, f) == length;
    if (f != stdout) ok = std::fclose(f) == 0 && ok;
    if (!ok) std::fprintf(stderr, "crossblock: writing %s failed\n", path.c_str());
    return ok;
}

// A report for a run that failed: the keys that exist, status holding the message.
std::string failure_report(const char* input, const char* message) {
    auto quote = [](const char* s) {
        std::string q = "\"";
        for (; *s; ++s) {
            unsigned char c = static_cast<unsigned char>(*s);
            if (c == '"' || c == '\\') {
                q += '\\';
                q += char(c);
            } else if (c < 0x20) {
                char buffer[8];
                std::snprintf(buffer, sizeof buffer, "\\u%04x", unsigned(c));
                q += buffer;
            } else {
                q += char(c);
            }
        }
        return q + "\"";
    };
    return std::string("{\"crossblock_version\": ") + quote(cb_version_string()) +
           ", \"input\": " + quote(input) + ", \"status\": " + quote(message) + "}\n";
}

int32_t show_progress(void* user, int32_t stage, double fraction) {
    (void)user;
    if (stage >= 0 && stage < 6 && fraction >= 1.0) std::fprintf(stderr, "crossblock: %s done\n", kStages[stage]);
    return 0;
}

bool on_terminal() {
#ifdef CB_HAVE_POSIX
    return isatty(2) != 0;
#else
    return false;
#endif
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    int early = parse_args(argc, argv, a);
    if (early >= 0) return early;
    if (a.options.until == CB_STAGE_GEOMETRY && (a.msh || a.vtk))
        return usage_error("%s", "--msh and --vtk need a stage after geometry");
    if (a.options.until < CB_STAGE_MESH && a.plot3d)
        return usage_error("%s", "--plot3d writes the block-structured mesh: it needs --until mesh");
    if (a.options.until < CB_STAGE_MESH && a.su2)
        return usage_error("%s", "--su2 writes the quad mesh: it needs --until mesh");
    int overwrite = check_outputs(a);
    if (overwrite >= 0) return overwrite;
    if (!a.quiet && on_terminal()) a.options.progress = show_progress;

    cb_context* ctx = nullptr;
    if (cb_context_create(nullptr, nullptr, nullptr, &ctx) != CB_OK) {
        std::fprintf(stderr, "crossblock: out of memory\n");
        return kExitNoMem;
    }
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    cb_status s = cb_context_set_surface_options(ctx, a.weld_tolerance, a.feature_angle_deg);
    if (s == CB_OK) s = cb_geometry_load(ctx, a.input, &g);
    if (s == CB_OK) s = cb_decompose(ctx, g, &a.options, &r);
    if (s != CB_OK) {
        const char* message = cb_context_errmsg(ctx);
        std::fprintf(stderr, "%s\n", message);
        if (!a.report.empty()) {
            std::string json = failure_report(a.input, message);
            write_file(a.report, json.data(), json.size());
        }
        int code = exit_code(s);
        cb_context_destroy(ctx);
        return code;
    }

#ifdef CB_HAVE_POSIX
    if (a.out_dir != "." && mkdir(a.out_dir.c_str(), 0777) != 0 && errno != EEXIST) {
        std::fprintf(stderr, "crossblock: cannot create %s: %s\n", a.out_dir.c_str(), std::strerror(errno));
        cb_context_destroy(ctx);
        return kExitUsage;
    }
#endif
    bool ok = true;
    const char* text = nullptr;
    size_t length = 0;
    // Each file the options asked for, from the C API's text views.
    auto export_file = [&](bool wanted, const char* ext, cb_status (*view)(cb_result*, const char**, size_t*)) {
        if (!wanted || !ok) return;
        std::string path = output_path(a, ext);
        ok = view(r, &text, &length) == CB_OK && write_file(path, text, length);
        if (!ok && text == nullptr) std::fprintf(stderr, "%s\n", cb_context_errmsg(ctx));
        if (ok && !a.quiet) std::fprintf(stderr, "crossblock: wrote %s\n", path.c_str());
    };
    export_file(a.svg, ".svg", cb_result_svg);
    export_file(a.msh, ".msh", cb_result_msh);
    export_file(a.vtk, ".vtk", cb_result_vtk);
    export_file(a.plot3d, ".xyz", cb_result_plot3d);
    export_file(a.plot3d, ".conn", cb_result_connectivity);
    export_file(a.su2, ".su2", cb_result_su2);
    if (!a.report.empty()) {
        ok = cb_result_report(r, &text, &length) == CB_OK && write_file(a.report, text, length) && ok;
        if (ok && !a.quiet && a.report != "-") std::fprintf(stderr, "crossblock: wrote %s\n", a.report.c_str());
    }
    cb_context_destroy(ctx);
    return ok ? kExitOk : kExitStage;
}
