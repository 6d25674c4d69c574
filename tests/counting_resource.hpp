// Test and bench helper: a memory resource that counts what a run takes, and a guard that makes the default resource refuse everything meanwhile.
#pragma once
#include <algorithm>
#include <cstddef>
#include <memory_resource>

namespace cbtest {

// Passes through to the heap; the peak of live bytes is the memory a run needs.
class CountingResource final : public std::pmr::memory_resource {
public:
    std::size_t calls = 0, live = 0, peak = 0;
    void reset_peak() { peak = live; }  // measure one stage on top of what it was given

private:
    void* do_allocate(std::size_t bytes, std::size_t align) override {
        ++calls;
        live += bytes;
        peak = std::max(peak, live);
        return std::pmr::new_delete_resource()->allocate(bytes, align);
    }
    void do_deallocate(void* p, std::size_t bytes, std::size_t align) override {
        live -= bytes;
        std::pmr::new_delete_resource()->deallocate(p, bytes, align);
    }
    bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

// While alive, a container that forgot its allocator throws instead of using the heap.
struct DefaultResourceGuard {
    std::pmr::memory_resource* previous;
    DefaultResourceGuard() : previous(std::pmr::set_default_resource(std::pmr::null_memory_resource())) {}
    ~DefaultResourceGuard() { std::pmr::set_default_resource(previous); }
};

}  // namespace cbtest
