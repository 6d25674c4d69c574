// Items grouped by an integer key by a counting sort, for the writers (std::stable_sort would take its buffer from the global heap).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

namespace crossblock {

// Items in [0, items) grouped by key_of(item) in [0, keys) (a negative key: left out), in
// their order within a group: start[k] .. start[k + 1] index the items of key k in `order`.
struct Groups {
    std::pmr::vector<int32_t> start, order;
    explicit Groups(std::pmr::memory_resource* r) : start(r), order(r) {}
    int32_t size(int32_t key) const { return start[std::size_t(key) + 1] - start[std::size_t(key)]; }
};

template <class KeyOf>
Groups group_by(int32_t items, int32_t keys, KeyOf&& key_of, std::pmr::memory_resource* r) {
    Groups g(r);
    g.start.assign(std::size_t(keys) + 1, 0);
    for (int32_t i = 0; i < items; ++i)
        if (int32_t k = key_of(i); k >= 0) ++g.start[std::size_t(k) + 1];
    for (std::size_t k = 1; k < g.start.size(); ++k) g.start[k] += g.start[k - 1];
    std::pmr::vector<int32_t> next(g.start.begin(), g.start.end() - 1, r);
    g.order.assign(std::size_t(g.start.back()), -1);
    for (int32_t i = 0; i < items; ++i)
        if (int32_t k = key_of(i); k >= 0) g.order[std::size_t(next[std::size_t(k)]++)] = i;
    return g;
}

}  // namespace crossblock
