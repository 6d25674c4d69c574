// Bump arena over caller callbacks or a fixed buffer (design §4).
#include "core/arena.hpp"

#include <cstdlib>
#include <new>

namespace crossblock {

namespace {

constexpr std::size_t kFirstChunk = 64 * 1024;
constexpr std::size_t kMaxChunkGrowth = 64 * 1024 * 1024;
constexpr std::size_t kChunkAlign = alignof(std::max_align_t);

void* default_allocate(void*, std::size_t size, std::size_t align) {
    // aligned_alloc wants a multiple of the alignment.
    return std::aligned_alloc(align, (size + align - 1) / align * align);
}

void default_release(void*, void* p, std::size_t) { std::free(p); }

unsigned char* align_up(unsigned char* p, std::size_t alignment) {
    auto v = reinterpret_cast<std::uintptr_t>(p);
    return reinterpret_cast<unsigned char*>((v + alignment - 1) & ~(std::uintptr_t(alignment) - 1));
}

}  // namespace

Arena::Arena(AllocateFn allocate, ReleaseFn release, void* user, std::size_t limit)
    : allocate_(allocate ? allocate : default_allocate),
      release_(allocate ? release : default_release),
      user_(user),
      limit_(limit) {}

Arena::Arena(void* buffer, std::size_t size) : fixed_(true) {
    top_ = static_cast<unsigned char*>(buffer);
    end_ = top_ + size;
    reserved_ = size;
}

Arena::~Arena() {
    while (chunk_) {
        Chunk* previous = chunk_->previous;
        if (release_) release_(user_, chunk_, chunk_->size);
        chunk_ = previous;
    }
}

void Arena::reset() {
    if (fixed_) {
        top_ = end_ - reserved_;
    } else if (chunk_) {
        // Keep the largest chunk, give back the rest. It is not always the newest: growth
        // stops at kMaxChunkGrowth and a limit trims the last chunk, while one request
        // beyond those gets a chunk of its own size.
        Chunk* keep = chunk_;
        for (Chunk* c = chunk_->previous; c; c = c->previous)
            if (c->size > keep->size) keep = c;
        Chunk* c = chunk_;
        while (c) {
            Chunk* previous = c->previous;
            if (c != keep) {
                reserved_ -= c->size;
                if (release_) release_(user_, c, c->size);
            }
            c = previous;
        }
        chunk_ = keep;
        keep->previous = nullptr;
        top_ = reinterpret_cast<unsigned char*>(keep) + sizeof(Chunk);
        end_ = reinterpret_cast<unsigned char*>(keep) + keep->size;
    }
    used_ = 0;
    peak_ = 0;  // a reused context reports the peak of its current run
    failed_request_ = 0;
}

bool Arena::add_chunk(std::size_t at_least) {
    std::size_t grow = reserved_ < kFirstChunk ? kFirstChunk : reserved_;
    if (grow > kMaxChunkGrowth) grow = kMaxChunkGrowth;
    std::size_t size = at_least + sizeof(Chunk) + kChunkAlign;
    if (size < at_least) return false;  // overflow
    if (size < grow) size = grow;
    if (limit_ != 0 && (reserved_ + size > limit_ || reserved_ + size < reserved_)) {
        if (reserved_ + at_least + sizeof(Chunk) + kChunkAlign > limit_) return false;
        size = limit_ - reserved_;
    }
    void* memory = allocate_(user_, size, kChunkAlign);
    if (!memory) return false;
    auto* chunk = static_cast<Chunk*>(memory);
    chunk->previous = chunk_;
    chunk->size = size;
    chunk_ = chunk;
    top_ = static_cast<unsigned char*>(memory) + sizeof(Chunk);
    end_ = static_cast<unsigned char*>(memory) + size;
    reserved_ += size;
    return true;
}

void Arena::out_of_memory(std::size_t bytes) {
    failed_request_ = bytes;
    throw std::bad_alloc();
}

void* Arena::do_allocate(std::size_t bytes, std::size_t alignment) {
    if (bytes == 0) bytes = 1;
    unsigned char* p = top_ ? align_up(top_, alignment) : nullptr;
    if (!p || p > end_ || std::size_t(end_ - p) < bytes) {
        // bytes + alignment must not wrap round, or a tiny chunk would pass for a huge one.
        if (fixed_ || bytes > SIZE_MAX - alignment || !add_chunk(bytes + alignment))
            out_of_memory(bytes);
        p = align_up(top_, alignment);
    }
    used_ += std::size_t(p - top_) + bytes;
    if (used_ > peak_) peak_ = used_;
    top_ = p + bytes;
    return p;
}

void Arena::do_deallocate(void* p, std::size_t bytes, std::size_t) {
    // Only the newest block can be taken back; a vector that grows frees exactly that.
    if (bytes == 0) bytes = 1;
    if (static_cast<unsigned char*>(p) + bytes == top_) {
        top_ = static_cast<unsigned char*>(p);
        used_ -= bytes;
    }
}

bool Arena::do_is_equal(const std::pmr::memory_resource& other) const noexcept {
    return this == &other;
}

}  // namespace crossblock
