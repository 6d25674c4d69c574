// Bump arena: all memory of a context, from caller callbacks or one caller-owned buffer (design §4).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>

namespace crossblock {

using AllocateFn = void* (*)(void* user, std::size_t size, std::size_t align);
using ReleaseFn = void (*)(void* user, void* ptr, std::size_t size);

// A monotonic resource: deallocation only gives back the most recent block (which is
// what a growing vector frees), everything else is reclaimed by reset(). Out of memory
// throws std::bad_alloc after recording the size of the request in failed_request().
class Arena final : public std::pmr::memory_resource {
public:
    // Chunks come from allocate/release (NULL: malloc/free); limit 0 means no limit.
    Arena(AllocateFn allocate, ReleaseFn release, void* user, std::size_t limit);
    // Everything lives in [buffer, buffer + size); the arena never touches the heap.
    Arena(void* buffer, std::size_t size);
    ~Arena() override;
    Arena(const Arena&) = delete;
    Arena& operator=(const Arena&) = delete;

    // Forgets every allocation and the peak; keeps the largest chunk for the next run.
    void reset();
    void set_limit(std::size_t limit) { limit_ = limit; }

    std::size_t used() const { return used_; }
    std::size_t peak() const { return peak_; }
    std::size_t reserved() const { return reserved_; }  // bytes held from the allocator or buffer
    std::size_t failed_request() const { return failed_request_; }

private:
    struct Chunk {
        Chunk* previous;
        std::size_t size;  // whole chunk, header included
    };

    void* do_allocate(std::size_t bytes, std::size_t alignment) override;
    void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override;
    bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override;

    bool add_chunk(std::size_t at_least);
    [[noreturn]] void out_of_memory(std::size_t bytes);

    AllocateFn allocate_ = nullptr;
    ReleaseFn release_ = nullptr;
    void* user_ = nullptr;
    bool fixed_ = false;
    Chunk* chunk_ = nullptr;       // current chunk, newest first
    unsigned char* top_ = nullptr; // next free byte in the current chunk
    unsigned char* end_ = nullptr;
    std::size_t limit_ = 0;
    std::size_t used_ = 0;         // bytes handed out, alignment padding included
    std::size_t peak_ = 0;
    std::size_t reserved_ = 0;
    std::size_t failed_request_ = 0;
};

}  // namespace crossblock
