// The hexes at one node of an EditableMesh, in the order they were linked. A regular node of a
// hex mesh has eight, so up to eight are kept in place: building the lists of a region's
// 30,000 nodes then allocates nothing, and every visit of a node's hexes (the smoother's, the
// operators') reads them next to the list itself. An irregular node with more moves its list to
// the heap, and keeps it there.
#pragma once

#include "hexdual/mesh.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>

namespace hexdual::detail {

class HexList {
public:
    static constexpr std::uint32_t in_place = 8;

    HexList() = default;
    HexList(const HexList& o) { *this = o; }
    HexList(HexList&& o) noexcept { *this = std::move(o); }
    HexList& operator=(const HexList& o) {
        if (this != &o) {
            size_ = 0;
            for (Index h : o.view())
                push_back(h);
        }
        return *this;
    }
    HexList& operator=(HexList&& o) noexcept {
        if (this != &o) {
            heap_ = std::move(o.heap_);
            capacity_ = o.capacity_;
            size_ = o.size_;
            local_ = o.local_;
            o.capacity_ = in_place;
            o.size_ = 0;
        }
        return *this;
    }
    ~HexList() = default;

    std::span<const Index> view() const { return {data(), size_}; }
    const Index* begin() const { return data(); }
    const Index* end() const { return data() + size_; }
    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    bool contains(Index h) const {
        const auto v = view();
        return std::find(v.begin(), v.end(), h) != v.end();
    }

    void push_back(Index h) {
        if (size_ == capacity_)
            grow();
        data()[size_++] = h;
    }
    // Removes every occurrence of h; the others keep their order.
    void remove(Index h) {
        Index* d = data();
        size_ = static_cast<std::uint32_t>(std::remove(d, d + size_, h) - d);
    }

private:
    const Index* data() const { return heap_ ? heap_.get() : local_.data(); }
    Index* data() { return heap_ ? heap_.get() : local_.data(); }
    void grow() {
        const std::uint32_t capacity = 2 * capacity_;
        auto bigger = std::make_unique<Index[]>(capacity);
        std::copy(data(), data() + size_, bigger.get());
        heap_ = std::move(bigger);
        capacity_ = capacity;
    }

    std::array<Index, in_place> local_{};
    std::unique_ptr<Index[]> heap_;
    std::uint32_t size_ = 0, capacity_ = in_place;
};

} // namespace hexdual::detail
