// HandleVector<H, T>: a std::vector that can only be indexed by handles of type H.
#pragma once

#include <cstddef>
#include <vector>

#include "hexsheet/hex/handles.h"

namespace hexsheet {

template <typename H, typename T>
class HandleVector {
public:
    HandleVector() = default;
    explicit HandleVector(std::size_t n, const T& value = T()) : data_(n, value) {}

    T& operator[](H h) { return data_[static_cast<std::size_t>(h.idx())]; }
    const T& operator[](H h) const { return data_[static_cast<std::size_t>(h.idx())]; }

    std::size_t size() const { return data_.size(); }
    bool empty() const { return data_.empty(); }
    void resize(std::size_t n, const T& value = T()) { data_.resize(n, value); }
    void reserve(std::size_t n) { data_.reserve(n); }
    void push_back(const T& value) { data_.push_back(value); }
    void clear() { data_.clear(); }

    auto begin() { return data_.begin(); }
    auto end() { return data_.end(); }
    auto begin() const { return data_.begin(); }
    auto end() const { return data_.end(); }
    std::vector<T>& raw() { return data_; }
    const std::vector<T>& raw() const { return data_; }

private:
    std::vector<T> data_;
};

}  // namespace hexsheet
