// Properties of the bump arena (design §4): alignment, exhaustion, reset, callbacks, pmr use.
#include "core/arena.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <memory_resource>
#include <new>
#include <random>
#include <string>
#include <string_view>
#include <vector>

using crossblock::Arena;

namespace {

constexpr std::size_t kAlignments[] = {1, 2, 4, 8, 16, 32, 64};

bool aligned(const void* p, std::size_t alignment) {
    return reinterpret_cast<std::uintptr_t>(p) % alignment == 0;
}

// A caller allocator that records every chunk, so the tests can see what the arena takes.
struct CountingAllocator {
    std::size_t allocs = 0, frees = 0;
    std::size_t live_bytes = 0, total_bytes = 0;
    std::size_t fail_after = std::numeric_limits<std::size_t>::max();  // allocs before NULL
    bool bad_free = false;  // a free of an unknown pointer or with the wrong size
    bool bad_align = false; // an alignment that is not a power of two
    std::map<void*, std::size_t> live;

    static void* allocate(void* user, std::size_t size, std::size_t align) {
        auto* self = static_cast<CountingAllocator*>(user);
        if (align == 0 || (align & (align - 1)) != 0) self->bad_align = true;
        if (self->allocs >= self->fail_after) return nullptr;
        // Absurd sizes fail here, as they would in malloc (AddressSanitizer would abort instead).
        if (size > (std::size_t(1) << 40)) return nullptr;
        // Round up as aligned_alloc wants; the size recorded is the one asked for.
        void* p = std::aligned_alloc(align, (size + align - 1) / align * align);
        if (!p) return nullptr;
        ++self->allocs;
        self->live_bytes += size;
        self->total_bytes += size;
        self->live[p] = size;
        return p;
    }

    static void release(void* user, void* p, std::size_t size) {
        auto* self = static_cast<CountingAllocator*>(user);
        auto it = self->live.find(p);
        if (it == self->live.end() || it->second != size) {
            self->bad_free = true;
        } else {
            self->live_bytes -= size;
            self->live.erase(it);
        }
        ++self->frees;
        std::free(p);
    }
};

// Fills [p, p + n) with a pattern derived from tag, and checks it later: overlapping
// allocations would overwrite each other's pattern.
void paint(void* p, std::size_t n, unsigned tag) {
    auto* b = static_cast<unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(tag * 31 + i);
}

bool painted(const void* p, std::size_t n, unsigned tag) {
    auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i)
        if (b[i] != static_cast<unsigned char>(tag * 31 + i)) return false;
    return true;
}

struct Block {
    void* p;
    std::size_t size;
    unsigned tag;
};

// Random allocations of random alignment; each must be aligned, inside [lo, hi) when given,
// and keep its contents while the others are written.
void check_random_allocations(Arena& arena, std::mt19937& rng, int count, const unsigned char* lo,
                              const unsigned char* hi) {
    std::vector<Block> blocks;
    std::uniform_int_distribution<std::size_t> size_of(0, 300);
    std::uniform_int_distribution<std::size_t> align_of(0, std::size(kAlignments) - 1);
    for (int i = 0; i < count; ++i) {
        std::size_t size = size_of(rng), alignment = kAlignments[align_of(rng)];
        void* p = arena.allocate(size, alignment);
        REQUIRE(p != nullptr);
        CHECK(aligned(p, alignment));
        if (lo) {
            auto* b = static_cast<unsigned char*>(p);
            CHECK(b >= lo);
            CHECK(b + size <= hi);
        }
        paint(p, size, unsigned(i));
        blocks.push_back({p, size, unsigned(i)});
    }
    for (const Block& b : blocks) CHECK(painted(b.p, b.size, b.tag));
}

}  // namespace

TEST_CASE("arena: every allocation is aligned, for every alignment 1..64") {
    std::mt19937 rng(12345);
    SUBCASE("fixed buffer, at every misalignment of the buffer") {
        // The buffer itself starts at each of 64 offsets, so the arena cannot rely on luck.
        std::vector<unsigned char> storage(256 * 1024 + 64);
        for (std::size_t offset = 0; offset < 64; ++offset) {
            unsigned char* buffer = storage.data() + offset;
            std::size_t size = 256 * 1024;
            Arena arena(buffer, size);
            for (std::size_t alignment : kAlignments) {
                for (std::size_t bytes : {std::size_t(0), std::size_t(1), std::size_t(3), std::size_t(64)}) {
                    void* p = arena.allocate(bytes, alignment);
                    CHECK(aligned(p, alignment));
                }
            }
            check_random_allocations(arena, rng, 200, buffer, buffer + size);
        }
    }
    SUBCASE("callback chunks") {
        CountingAllocator counter;
        {
            Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
            // Enough to span several chunks (the first is 64 KiB).
            check_random_allocations(arena, rng, 5000, nullptr, nullptr);
            CHECK(counter.allocs > 1);
        }
        CHECK_FALSE(counter.bad_align);
    }
    SUBCASE("default allocator (malloc)") {
        Arena arena(nullptr, nullptr, nullptr, 0);
        check_random_allocations(arena, rng, 3000, nullptr, nullptr);
    }
}

TEST_CASE("arena: a fixed buffer throws bad_alloc when exhausted, and records the request") {
    alignas(64) static unsigned char buffer[4096];
    Arena arena(buffer, sizeof buffer);
    CHECK(arena.reserved() == sizeof buffer);
    CHECK(arena.failed_request() == 0);

    // Fill it with 100-byte blocks; the one that does not fit must throw, naming 100 bytes.
    std::size_t handed = 0;
    bool threw = false;
    for (int i = 0; i < 1000 && !threw; ++i) {
        try {
            void* p = arena.allocate(100, 4);
            auto* b = static_cast<unsigned char*>(p);
            CHECK(b >= buffer);
            CHECK(b + 100 <= buffer + sizeof buffer);
            handed += 100;
        } catch (const std::bad_alloc&) {
            threw = true;
        }
    }
    REQUIRE(threw);
    CHECK(handed == sizeof buffer / 100 * 100);
    CHECK(arena.failed_request() == 100);
    CHECK(arena.used() <= sizeof buffer);

    // A failed request leaves the arena as it was: what still fits is still handed out.
    std::size_t used = arena.used();
    std::size_t left = sizeof buffer - used;
    CHECK_THROWS_AS((void)arena.allocate(left + 1, 1), std::bad_alloc);
    CHECK(arena.failed_request() == left + 1);
    CHECK(arena.used() == used);
    if (left > 0) CHECK_NOTHROW((void)arena.allocate(left, 1));

    // Requests far beyond the buffer, up to the largest size_t, throw and do not wrap.
    for (std::size_t huge : {sizeof buffer + 1, std::size_t(1) << 40,
                             std::numeric_limits<std::size_t>::max() - 2,
                             std::numeric_limits<std::size_t>::max()}) {
        CHECK_THROWS_AS((void)arena.allocate(huge, 8), std::bad_alloc);
        CHECK(arena.failed_request() == huge);
    }
}

TEST_CASE("arena: reset makes the whole fixed buffer usable again") {
    alignas(64) static unsigned char buffer[8192];
    Arena arena(buffer, sizeof buffer);
    for (int round = 0; round < 5; ++round) {
        // The whole buffer in one request: only possible if nothing is left over.
        void* p = arena.allocate(sizeof buffer, 1);
        CHECK(p == buffer);
        CHECK(arena.used() == sizeof buffer);
        CHECK_THROWS_AS((void)arena.allocate(1, 1), std::bad_alloc);
        CHECK(arena.failed_request() == 1);
        CHECK(arena.peak() == sizeof buffer);
        arena.reset();
        CHECK(arena.used() == 0);
        CHECK(arena.peak() == 0);
        CHECK(arena.failed_request() == 0);
        CHECK(arena.reserved() == sizeof buffer);
        // Fragment it differently each round before the next whole-buffer request.
        for (int i = 0; i <= round; ++i) (void)arena.allocate(100 + std::size_t(i) * 7, 16);
        arena.reset();
    }
}

TEST_CASE("arena: callback chunks are counted, limited, and all given back") {
    SUBCASE("chunks come from the callbacks and the destructor returns every one") {
        CountingAllocator counter;
        {
            Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
            // Lazy: nothing is taken before the first request.
            CHECK(counter.allocs == 0);
            CHECK(arena.reserved() == 0);
            std::size_t asked = 0;
            for (int i = 0; i < 2000; ++i) {
                std::size_t n = 1 + std::size_t(i % 500);
                (void)arena.allocate(n, 8);
                asked += n;
                // What the arena says it holds is exactly what the callbacks lent it.
                CHECK(arena.reserved() == counter.live_bytes);
            }
            CHECK(counter.allocs >= 2);
            CHECK(counter.live_bytes >= asked);
            CHECK(arena.used() >= asked);
            CHECK(counter.frees == 0);
        }
        CHECK(counter.frees == counter.allocs);
        CHECK(counter.live_bytes == 0);
        CHECK(counter.live.empty());
        CHECK_FALSE(counter.bad_free);
    }
    SUBCASE("a request larger than any chunk gets a chunk of its own") {
        CountingAllocator counter;
        {
            Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
            std::size_t big = 1u << 20;  // far beyond the first chunk
            void* p = arena.allocate(big, 64);
            CHECK(aligned(p, 64));
            std::memset(p, 0x5a, big);  // all of it must be writable (ASan checks)
            CHECK(counter.live_bytes >= big);
        }
        CHECK(counter.live_bytes == 0);
        CHECK_FALSE(counter.bad_free);
    }
    SUBCASE("the limit is respected, and a refused request is recorded") {
        for (std::size_t limit : {std::size_t(1000), std::size_t(5000), std::size_t(70000),
                                  std::size_t(300000)}) {
            CAPTURE(limit);
            CountingAllocator counter;
            {
                Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, limit);
                bool threw = false;
                std::size_t asked = 0;
                for (int i = 0; i < 100000 && !threw; ++i) {
                    try {
                        (void)arena.allocate(333, 8);
                        asked += 333;
                    } catch (const std::bad_alloc&) {
                        threw = true;
                    }
                    CHECK(arena.reserved() <= limit);
                    CHECK(counter.live_bytes <= limit);
                }
                CHECK(threw);
                CHECK(arena.failed_request() == 333);
                CHECK(asked <= limit);
                // A cap is not a reason to waste: a limit well above one block must be mostly used.
                if (limit >= 5000) CHECK(asked * 2 >= limit);
            }
            CHECK(counter.live_bytes == 0);
            CHECK(counter.allocs == counter.frees);
        }
    }
    SUBCASE("a limit lowered below what is held refuses further chunks") {
        CountingAllocator counter;
        Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
        (void)arena.allocate(100, 8);
        std::size_t held = arena.reserved();
        arena.set_limit(held / 2);
        CHECK_THROWS_AS((void)arena.allocate(held * 2, 8), std::bad_alloc);
        CHECK(arena.reserved() == held);
        arena.set_limit(0);
        CHECK_NOTHROW((void)arena.allocate(held * 2, 8));
    }
    SUBCASE("a callback that returns NULL becomes bad_alloc") {
        CountingAllocator counter;
        counter.fail_after = 1;  // the first chunk only
        Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
        (void)arena.allocate(10, 8);
        CHECK_THROWS_AS((void)arena.allocate(1u << 20, 8), std::bad_alloc);
        CHECK(arena.failed_request() == (1u << 20));
        // What is left of the first chunk is still handed out.
        CHECK_NOTHROW((void)arena.allocate(10, 8));
    }
    SUBCASE("requests near SIZE_MAX throw instead of wrapping round") {
        CountingAllocator counter;
        Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
        (void)arena.allocate(10, 8);
        std::size_t used = arena.used();
        std::size_t max = std::numeric_limits<std::size_t>::max();
        for (std::size_t huge : {max, max - 1, max - 2, max - 63, max / 2 + 1}) {
            for (std::size_t alignment : {std::size_t(1), std::size_t(8), std::size_t(64)}) {
                CAPTURE(huge);
                CAPTURE(alignment);
                CHECK_THROWS_AS((void)arena.allocate(huge, alignment), std::bad_alloc);
                CHECK(arena.failed_request() == huge);
                CHECK(arena.used() == used);
            }
        }
        CHECK_FALSE(counter.bad_align);
    }
}

TEST_CASE("arena: reset keeps one chunk, the largest, and gives back the rest") {
    SUBCASE("growing chunks") {
        CountingAllocator counter;
        {
            Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
            for (int i = 0; i < 4000; ++i) (void)arena.allocate(256, 8);
            REQUIRE(counter.live.size() >= 3);
            std::size_t largest = 0;
            for (const auto& chunk : counter.live) largest = std::max(largest, chunk.second);

            arena.reset();
            CHECK(counter.live.size() == 1);
            CHECK(counter.live.begin()->second == largest);
            CHECK(arena.reserved() == largest);
            CHECK(arena.used() == 0);

            // Whatever fits in the kept chunk is served without asking the callbacks.
            std::size_t allocs = counter.allocs;
            std::size_t served = 0;
            while (served + 1024 < largest / 2) {
                (void)arena.allocate(1024, 8);
                served += 1024;
            }
            CHECK(counter.allocs == allocs);
        }
        CHECK(counter.live_bytes == 0);
        CHECK_FALSE(counter.bad_free);
    }
    SUBCASE("a huge chunk followed by a smaller one: the huge one is kept") {
        // Chunks stop growing at a cap, so a request beyond the cap makes a chunk larger than
        // the next one; "keeps its largest chunk" (crossblock.h) must still hold.
        CountingAllocator counter;
        {
            Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
            std::size_t huge = std::size_t(80) << 20;
            (void)arena.allocate(huge, 8);
            (void)arena.allocate(std::size_t(1) << 20, 8);
            REQUIRE(counter.live.size() == 2);
            std::size_t largest = 0;
            for (const auto& chunk : counter.live) largest = std::max(largest, chunk.second);
            arena.reset();
            CHECK(counter.live.size() == 1);
            CHECK(arena.reserved() == largest);
            std::size_t allocs = counter.allocs;
            (void)arena.allocate(huge, 8);
            CHECK(counter.allocs == allocs);
        }
        CHECK(counter.live_bytes == 0);
    }
    SUBCASE("reset of an unused arena takes nothing") {
        CountingAllocator counter;
        Arena arena(&CountingAllocator::allocate, &CountingAllocator::release, &counter, 0);
        arena.reset();
        CHECK(counter.allocs == 0);
        CHECK(arena.reserved() == 0);
        CHECK_NOTHROW((void)arena.allocate(8, 8));
    }
}

TEST_CASE("arena: used follows the blocks, peak never goes down within a run") {
    std::mt19937 rng(7);
    for (int kind = 0; kind < 2; ++kind) {
        CAPTURE(kind);
        alignas(64) static unsigned char buffer[1 << 16];
        CountingAllocator counter;
        std::unique_ptr<Arena> arena =
            kind == 0 ? std::make_unique<Arena>(buffer, sizeof buffer)
                      : std::make_unique<Arena>(&CountingAllocator::allocate,
                                                &CountingAllocator::release, &counter, 0);
        for (int round = 0; round < 3; ++round) {
            std::size_t last_peak = 0;
            std::size_t previous_used = arena->used();
            for (int i = 0; i < 200; ++i) {
                std::size_t n = std::uniform_int_distribution<std::size_t>(1, 200)(rng);
                std::size_t alignment = kAlignments[std::size_t(i) % std::size(kAlignments)];
                (void)arena->allocate(n, alignment);
                // At least the bytes asked, at most that plus the alignment padding.
                CHECK(arena->used() >= previous_used + n);
                CHECK(arena->used() <= previous_used + n + alignment - 1);
                CHECK(arena->peak() >= arena->used());
                CHECK(arena->peak() >= last_peak);
                CHECK(arena->reserved() >= arena->used());
                previous_used = arena->used();
                last_peak = arena->peak();
            }
            arena->reset();
            CHECK(last_peak > 0);
            CHECK(arena->used() == 0);
            CHECK(arena->peak() == 0);  // peak is per run: a reused context reports its own
        }
    }
}

TEST_CASE("arena: as a std::pmr resource, vectors grow inside it") {
    alignas(64) static unsigned char buffer[1 << 20];
    Arena arena(buffer, sizeof buffer);
    auto inside = [&](const void* p) {
        auto* b = static_cast<const unsigned char*>(p);
        return b >= buffer && b < buffer + sizeof buffer;
    };
    std::pmr::vector<int64_t> numbers(&arena);
    for (int64_t i = 0; i < 20000; ++i) {
        numbers.push_back(i * i);
        if ((i & (i - 1)) == 0) CHECK(inside(numbers.data()));
    }
    CHECK(inside(numbers.data()));
    bool intact = true;
    for (int64_t i = 0; i < 20000; ++i) intact = intact && numbers[std::size_t(i)] == i * i;
    CHECK(intact);
    CHECK(arena.used() >= 20000 * sizeof(int64_t));

    // The allocator propagates to the elements: strings of a pmr vector live in the arena too.
    std::pmr::vector<std::pmr::string> words(&arena);
    for (int i = 0; i < 100; ++i) words.emplace_back(std::string(50 + std::size_t(i), char('a' + i % 26)));
    for (const auto& w : words) CHECK(inside(w.data()));
    CHECK(std::string_view(words[99]) == std::string(149, char('a' + 99 % 26)));

    // Growing past the buffer is bad_alloc, which the vector passes on unchanged.
    std::pmr::vector<char> hog(&arena);
    CHECK_THROWS_AS(hog.resize(sizeof buffer), std::bad_alloc);
    CHECK(arena.failed_request() >= sizeof buffer);
}

TEST_CASE("arena: the newest block can be given back, older ones cannot") {
    alignas(64) static unsigned char buffer[4096];
    Arena arena(buffer, sizeof buffer);
    // Multiples of 8 at alignment 8: no padding, so used() moves by exactly the sizes.
    void* a = arena.allocate(104, 8);
    std::size_t after_a = arena.used();
    void* b = arena.allocate(200, 8);
    CHECK(arena.used() == after_a + 200);
    arena.deallocate(b, 200, 8);
    CHECK(arena.used() == after_a);
    // The same request lands on the same bytes: they really came back.
    void* b2 = arena.allocate(200, 8);
    CHECK(b2 == b);

    // a is no longer the newest: giving it back changes nothing and its bytes stay in use.
    std::size_t used = arena.used();
    arena.deallocate(a, 104, 8);
    CHECK(arena.used() == used);
    void* c = arena.allocate(104, 8);
    CHECK(c != a);
    CHECK(static_cast<unsigned char*>(c) >= static_cast<unsigned char*>(b2) + 200);

    // A vector that grows repeatedly at the top reuses its own space: pop, then grow in place.
    std::size_t before = arena.used();
    void* top = arena.allocate(64, 8);
    arena.deallocate(top, 64, 8);
    void* bigger = arena.allocate(128, 8);
    CHECK(bigger == top);
    CHECK(arena.used() == before + 128);

    // Zero-byte blocks are blocks too: allocate and pop them like the others.
    std::size_t u = arena.used();
    void* z = arena.allocate(0, 1);
    arena.deallocate(z, 0, 1);
    CHECK(arena.used() == u);

    // Equality is identity: two arenas never free into each other.
    alignas(64) static unsigned char other_buffer[256];
    Arena other(other_buffer, sizeof other_buffer);
    CHECK(arena.is_equal(arena));
    CHECK_FALSE(arena.is_equal(other));
}
