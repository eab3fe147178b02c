// Ranges over mesh entities: the live entities of a kind (skipping deleted ones), and the
// incidence lists that the kernel keeps as intrusive linked lists (vertex → cells, vertex → edges,
// edge → faces). Both are forward ranges of handles; `to_vector` materialises one.
#pragma once

#include <array>
#include <cstdint>
#include <iterator>
#include <vector>

#include "hexsheet/hex/handles.h"

namespace hexsheet {

/// The live entities of one kind: indices 0..n-1 whose deleted flag is 0.
template <typename H>
class EntityRange {
public:
    class iterator {
    public:
        using value_type = H;
        using difference_type = std::ptrdiff_t;
        using iterator_category = std::forward_iterator_tag;
        iterator() = default;
        iterator(const std::uint8_t* deleted, std::int32_t i, std::int32_t n) : deleted_(deleted), i_(i), n_(n) { skip(); }
        H operator*() const { return H(i_); }
        iterator& operator++() { ++i_; skip(); return *this; }
        iterator operator++(int) { iterator t = *this; ++*this; return t; }
        friend bool operator==(const iterator& a, const iterator& b) { return a.i_ == b.i_; }

    private:
        void skip() { while (i_ < n_ && deleted_[i_]) ++i_; }
        const std::uint8_t* deleted_ = nullptr;
        std::int32_t i_ = 0, n_ = 0;
    };
    EntityRange(const std::vector<std::uint8_t>& deleted) : deleted_(deleted.data()), n_(static_cast<std::int32_t>(deleted.size())) {}
    iterator begin() const { return iterator(deleted_, 0, n_); }
    iterator end() const { return iterator(deleted_, n_, n_); }

private:
    const std::uint8_t* deleted_;
    std::int32_t n_;
};

/// An intrusive incidence list. Slots are `entity * N + k`; `next[entity][k]` is the next slot
/// (-1 ends the list); the item of a slot is `Item(slot / N)`.
template <typename Item, std::size_t N>
class IncidenceRange {
public:
    using NextArray = std::vector<std::array<std::int32_t, N>>;
    class iterator {
    public:
        using value_type = Item;
        using difference_type = std::ptrdiff_t;
        using iterator_category = std::forward_iterator_tag;
        iterator() = default;
        iterator(const NextArray* next, std::int32_t slot) : next_(next), slot_(slot) {}
        Item operator*() const { return Item(slot_ / static_cast<std::int32_t>(N)); }
        /// The position of the list's entity within the item (e.g. which corner of the cell).
        int local_index() const { return slot_ % static_cast<std::int32_t>(N); }
        iterator& operator++() { slot_ = (*next_)[static_cast<std::size_t>(slot_) / N][static_cast<std::size_t>(slot_) % N]; return *this; }
        iterator operator++(int) { iterator t = *this; ++*this; return t; }
        friend bool operator==(const iterator& a, const iterator& b) { return a.slot_ == b.slot_; }

    private:
        const NextArray* next_ = nullptr;
        std::int32_t slot_ = -1;
    };
    IncidenceRange(const NextArray& next, std::int32_t first) : next_(&next), first_(first) {}
    iterator begin() const { return iterator(next_, first_); }
    iterator end() const { return iterator(next_, -1); }
    bool empty() const { return first_ < 0; }
    std::size_t size() const { std::size_t n = 0; for (auto it = begin(); it != end(); ++it) ++n; return n; }

private:
    const NextArray* next_;
    std::int32_t first_;
};

/// Copies any range into a vector.
template <typename Range>
auto to_vector(const Range& range) {
    std::vector<std::decay_t<decltype(*std::begin(range))>> out;
    for (auto x : range) out.push_back(x);
    return out;
}

}  // namespace hexsheet
