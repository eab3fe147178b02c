// Per-entity properties: typed arrays created by name with an explicit default.
//
// Every per-entity array of a HexMesh — the connectivity, the vertex positions and user data —
// lives in one PropertyContainer per entity kind, so growth and compaction are written once and
// user properties follow every edit: a new entity gets the property's default, and
// `collect_garbage()` permutes every array alike.
//
// Element types must be copyable; use std::uint8_t rather than bool (std::vector<bool> has no
// element references).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "hexsheet/hex/handles.h"

namespace hexsheet {

namespace detail {

class PropertyArrayBase {
public:
    PropertyArrayBase(std::string name, bool builtin) : name_(std::move(name)), builtin_(builtin) {}
    virtual ~PropertyArrayBase() = default;
    virtual void resize(std::size_t n) = 0;
    virtual void reserve(std::size_t n) = 0;
    virtual void shrink_to_fit() = 0;
    /// Keeps the entries listed in `kept` (old indices, increasing), in that order.
    virtual void compact(const std::vector<std::int32_t>& kept) = 0;
    /// Copies entry `from` to entry `to`.
    virtual void copy_entry(std::size_t from, std::size_t to) = 0;
    virtual const std::type_info& type() const = 0;
    virtual std::unique_ptr<PropertyArrayBase> clone() const = 0;
    const std::string& name() const { return name_; }
    bool builtin() const { return builtin_; }

private:
    std::string name_;
    bool builtin_;
};

template <typename T>
class PropertyArray final : public PropertyArrayBase {
public:
    static_assert(!std::is_same_v<T, bool>, "use std::uint8_t for flags: std::vector<bool> has no element references");
    PropertyArray(std::string name, T default_value, std::size_t n, bool builtin)
        : PropertyArrayBase(std::move(name), builtin), default_(std::move(default_value)), data_(n, default_) {}
    void resize(std::size_t n) override { data_.resize(n, default_); }
    void reserve(std::size_t n) override { data_.reserve(n); }
    void shrink_to_fit() override { data_.shrink_to_fit(); }
    void compact(const std::vector<std::int32_t>& kept) override {
        std::size_t out = 0;
        for (std::int32_t old : kept) data_[out++] = data_[static_cast<std::size_t>(old)];
        data_.resize(out);
    }
    void copy_entry(std::size_t from, std::size_t to) override { data_[to] = data_[from]; }
    const std::type_info& type() const override { return typeid(T); }
    std::unique_ptr<PropertyArrayBase> clone() const override { return std::make_unique<PropertyArray<T>>(*this); }
    std::vector<T>& data() { return data_; }
    const T& default_value() const { return default_; }

private:
    T default_;
    std::vector<T> data_;
};

}  // namespace detail

/// Access to one property: `prop[h]`. Cheap to copy; stays valid while the property exists
/// (through growth and compaction of the mesh), like an OpenMesh property handle.
template <typename H, typename T>
class Property {
public:
    Property() = default;
    T& operator[](H h) const { return (*data_)[static_cast<std::size_t>(h.idx())]; }
    std::size_t size() const { return data_->size(); }
    std::vector<T>& raw() const { return *data_; }
    const std::string& name() const { return array_->name(); }
    bool is_valid() const { return data_ != nullptr; }

private:
    template <typename> friend class PropertyContainer;
    explicit Property(detail::PropertyArray<T>* array) : array_(array), data_(&array->data()) {}
    detail::PropertyArray<T>* array_ = nullptr;
    std::vector<T>* data_ = nullptr;
};

/// All property arrays of one entity kind (H), all of the same length.
template <typename H>
class PropertyContainer {
public:
    PropertyContainer() = default;
    PropertyContainer(const PropertyContainer& other) : size_(other.size_) {
        for (const auto& a : other.arrays_) arrays_.push_back(a->clone());
    }
    PropertyContainer& operator=(const PropertyContainer& other) {
        if (this != &other) { PropertyContainer copy(other); *this = std::move(copy); }
        return *this;
    }
    PropertyContainer(PropertyContainer&&) noexcept = default;
    PropertyContainer& operator=(PropertyContainer&&) noexcept = default;

    /// Creates a property; throws std::invalid_argument if the name is taken.
    template <typename T>
    Property<H, T> add(std::string name, T default_value, bool builtin = false) {
        if (name.empty()) throw std::invalid_argument("property name must not be empty");
        if (find_base(name)) throw std::invalid_argument("a property named '" + name + "' already exists");
        auto array = std::make_unique<detail::PropertyArray<T>>(std::move(name), std::move(default_value), size_, builtin);
        auto* raw = array.get();
        arrays_.push_back(std::move(array));
        return Property<H, T>(raw);
    }

    /// The property of that name and type, or nullopt (also when the type differs).
    template <typename T>
    std::optional<Property<H, T>> find(std::string_view name) const {
        auto* base = find_base(name);
        if (!base || base->type() != typeid(T)) return std::nullopt;
        return Property<H, T>(static_cast<detail::PropertyArray<T>*>(base));
    }

    /// Removes a user property; returns false if there is none of that name. Built-in arrays
    /// (connectivity, positions) cannot be removed: std::invalid_argument.
    bool remove(std::string_view name) {
        auto it = std::find_if(arrays_.begin(), arrays_.end(), [&](const auto& a) { return a->name() == name; });
        if (it == arrays_.end()) return false;
        if ((*it)->builtin()) throw std::invalid_argument("property '" + std::string(name) + "' is built in and cannot be removed");
        arrays_.erase(it);
        return true;
    }

    bool contains(std::string_view name) const { return find_base(name) != nullptr; }
    std::vector<std::string> names(bool include_builtin = false) const {
        std::vector<std::string> out;
        for (const auto& a : arrays_) if (include_builtin || !a->builtin()) out.push_back(a->name());
        return out;
    }
    /// The element type of a property (typeid), or nullptr.
    const std::type_info* type_of(std::string_view name) const {
        auto* b = find_base(name);
        return b ? &b->type() : nullptr;
    }

    /// Copies every user property's value from entity `from` to entity `to` (not the built-in
    /// connectivity): how an edit hands a cell's material and other data to the cell replacing it.
    void copy_user_values(H from, H to) {
        for (auto& a : arrays_)
            if (!a->builtin())
                a->copy_entry(static_cast<std::size_t>(from.idx()), static_cast<std::size_t>(to.idx()));
    }

    std::size_t size() const { return size_; }
    void resize(std::size_t n) { for (auto& a : arrays_) a->resize(n); size_ = n; }
    void reserve(std::size_t n) { for (auto& a : arrays_) a->reserve(n); }
    void shrink_to_fit() { for (auto& a : arrays_) a->shrink_to_fit(); }
    void compact(const std::vector<std::int32_t>& kept) { for (auto& a : arrays_) a->compact(kept); size_ = kept.size(); }

private:
    detail::PropertyArrayBase* find_base(std::string_view name) const {
        for (const auto& a : arrays_) if (a->name() == name) return a.get();
        return nullptr;
    }
    std::vector<std::unique_ptr<detail::PropertyArrayBase>> arrays_;
    std::size_t size_ = 0;
};

}  // namespace hexsheet
