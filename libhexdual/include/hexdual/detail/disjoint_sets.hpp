// Union-find with union by rank and path halving, for the dual's and classify's partitions.
// label() numbers the classes in order of their smallest element, so ids do not depend on how
// the trees were built.
#pragma once

#include "hexdual/detail/buffer.hpp"

#include <cstdint>
#include <numeric>
#include <utility>

namespace hexdual::detail {

class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : parent_(n), rank_(n, 0) {
        std::iota(parent_.begin(), parent_.end(), std::int32_t{0});
    }
    std::int32_t find(std::int32_t x) {
        while (parent_[x] != x)
            x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    void unite(std::int32_t a, std::int32_t b) {
        a = find(a), b = find(b);
        if (a == b)
            return;
        if (rank_[a] < rank_[b])
            std::swap(a, b);
        parent_[b] = a;
        rank_[a] += rank_[a] == rank_[b];
    }
    template <class Labels>
    std::int32_t label(Labels& out) {
        out.resize(parent_.size());
        Buffer<std::int32_t> root_label(parent_.size(), -1);
        std::int32_t k = 0;
        for (std::int32_t i = 0; i < static_cast<std::int32_t>(parent_.size()); ++i) {
            std::int32_t& l = root_label[find(i)];
            if (l < 0)
                l = k++;
            out[i] = l;
        }
        return k;
    }

private:
    Buffer<std::int32_t> parent_;
    Buffer<std::uint8_t> rank_;
};

} // namespace hexdual::detail
