// An indexed binary min-heap with decrease-key: the narrow band of fast marching (paper §4.6, Alg. 2).
#pragma once
#include <cstdint>
#include <limits>
#include <memory_resource>
#include <vector>

namespace crossblock {

// Items are 0..n-1, each at most once. Ties in key go to the lower item, so the order in
// which items leave is a function of the keys alone.
class IndexedMinHeap {
public:
    IndexedMinHeap(int32_t n, std::pmr::memory_resource* memory)
        : heap_(memory), position_(std::size_t(n), -1, memory), key_(std::size_t(n), 0.0, memory) {}

    bool empty() const { return heap_.empty(); }
    bool contains(int32_t item) const { return position_[std::size_t(item)] >= 0; }

    // Inserts item, or lowers its key; a higher key than it has is ignored.
    void push_or_decrease(int32_t item, double key) {
        int32_t at = position_[std::size_t(item)];
        if (at < 0) {
            at = int32_t(heap_.size());
            heap_.push_back(item);
            position_[std::size_t(item)] = at;
        } else if (!(key < key_[std::size_t(item)])) {
            return;
        }
        key_[std::size_t(item)] = key;
        sift_up(at);
    }

    int32_t pop() {
        int32_t top = heap_.front();
        position_[std::size_t(top)] = -1;
        int32_t last = heap_.back();
        heap_.pop_back();
        if (!heap_.empty()) {
            heap_[0] = last;
            position_[std::size_t(last)] = 0;
            sift_down(0);
        }
        return top;
    }

private:
    bool less(int32_t a, int32_t b) const {
        double ka = key_[std::size_t(a)], kb = key_[std::size_t(b)];
        return ka < kb || (ka == kb && a < b);
    }
    void place(int32_t at, int32_t item) {
        heap_[std::size_t(at)] = item;
        position_[std::size_t(item)] = at;
    }
    void sift_up(int32_t at) {
        int32_t item = heap_[std::size_t(at)];
        while (at > 0) {
            int32_t parent = (at - 1) / 2;
            if (!less(item, heap_[std::size_t(parent)])) break;
            place(at, heap_[std::size_t(parent)]);
            at = parent;
        }
        place(at, item);
    }
    void sift_down(int32_t at) {
        const int32_t n = int32_t(heap_.size());
        int32_t item = heap_[std::size_t(at)];
        for (;;) {
            int32_t child = 2 * at + 1;
            if (child >= n) break;
            if (child + 1 < n && less(heap_[std::size_t(child) + 1], heap_[std::size_t(child)])) ++child;
            if (!less(heap_[std::size_t(child)], item)) break;
            place(at, heap_[std::size_t(child)]);
            at = child;
        }
        place(at, item);
    }

    std::pmr::vector<int32_t> heap_;
    std::pmr::vector<int32_t> position_;  // index in heap_, -1 when absent
    std::pmr::vector<double> key_;
};

}  // namespace crossblock
