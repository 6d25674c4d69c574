// Replays fuzz inputs (files, or folders searched recursively) through LLVMFuzzerTestOneInput without libFuzzer; run by `make test`.
//
// Usage: fuzz_replay [--verbose] PATH...   Files named README* are skipped. Inputs run in
// sorted path order so that a run is reproducible. A broken invariant aborts inside the
// target, so a failing input shows as a crash: a fatal signal prints the input's path;
// for a sanitizer report, --verbose (or FUZZ_REPLAY_VERBOSE set) prints each path before
// it runs. A clean run ends with "fuzz_replay: N inputs, N passed, 0 failed", exit 0.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

namespace {

// The input being run, for the crash message; set before each run, read only by on_crash.
const char* volatile g_current = nullptr;

extern "C" void on_crash(int sig) {
    const char* name = g_current;
    static const char head[] = "\nfuzz_replay: crashed on ";
    if (write(2, head, sizeof head - 1) < 0) {}
    if (name) {
        std::size_t n = 0;
        while (name[n]) ++n;
        if (write(2, name, n) < 0) {}
    }
    if (write(2, "\n", 1) < 0) {}
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

bool skipped(const fs::path& p) { return p.filename().string().rfind("README", 0) == 0; }

// Collects the regular files under path; false when path does not exist.
bool collect(const fs::path& path, std::vector<fs::path>& files) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        for (fs::recursive_directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
            if (it->is_regular_file(ec) && !skipped(it->path())) files.push_back(it->path());
        if (ec) {
            std::fprintf(stderr, "fuzz_replay: cannot read %s: %s\n", path.string().c_str(), ec.message().c_str());
            return false;
        }
        return true;
    }
    if (fs::is_regular_file(path, ec)) {
        if (!skipped(path)) files.push_back(path);
        return true;
    }
    std::fprintf(stderr, "fuzz_replay: no such file or folder: %s\n", path.string().c_str());
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<fs::path> files;
    bool verbose = std::getenv("FUZZ_REPLAY_VERBOSE") != nullptr;
    bool paths_ok = true;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--verbose" || arg == "-v") {
            verbose = true;
            continue;
        }
        paths_ok = collect(arg, files) && paths_ok;
    }
    if (!paths_ok) return 1;
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());

    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, on_crash);
    std::size_t passed = 0, failed = 0;
    for (const fs::path& file : files) {
        const std::string name = file.string();
        std::ifstream in(file, std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!in.good() && !in.eof()) {
            std::fprintf(stderr, "fuzz_replay: cannot read %s\n", name.c_str());
            ++failed;
            continue;
        }
        if (verbose) {
            std::fprintf(stderr, "fuzz_replay: running %s (%zu bytes)\n", name.c_str(), bytes.size());
            std::fflush(stderr);
        }
        // Copied into an exact-size buffer, as libFuzzer does, so that a read one past the
        // end is caught by AddressSanitizer when the replay is built with it.
        std::vector<uint8_t> data(bytes.begin(), bytes.end());
        g_current = name.c_str();
        LLVMFuzzerTestOneInput(data.data(), data.size());
        g_current = nullptr;
        ++passed;
    }
    std::printf("fuzz_replay: %zu inputs, %zu passed, %zu failed\n", files.size(), passed, failed);
    return failed == 0 ? 0 : 1;
}
