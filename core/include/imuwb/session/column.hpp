#pragma once
// Column: one channel's samples, held once and compactly (issue 15, item 2).
//
// Storage is float32 where the source carries no more than 7 significant digits (VectorNav ASCII
// fields, the unit's binary floats: SessionBuilder::add) and double everywhere else. Every read is
// a double: sums and deviations are computed in double whatever the storage (a float converts to
// double exactly). Code that needs contiguous doubles takes a DoubleView: the column's own memory
// when it is double, a copy of the asked range when it is float.
//
// A column may also be held in a file mapping (a session too large for memory spills its columns
// to unnamed files as it is built: SessionBuilder::spill_above). Reads see the mapping; any change
// copies the samples back into memory first. drop_resident() gives a mapped column's pages back
// to the page cache once a pass over it is done, so that a process holds in memory only the
// columns it is reading.
#include <compare>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "imuwb/common/samples.hpp"

namespace imuwb::session {

// A read-only mapping of a spilled column's file (unmapped when the last column sharing it goes).
struct ColumnMapping {
    const void* data = nullptr;
    std::size_t bytes = 0;
    ColumnMapping(const void* d, std::size_t n) : data(d), bytes(n) {}
    ColumnMapping(const ColumnMapping&) = delete;
    ColumnMapping& operator=(const ColumnMapping&) = delete;
    ~ColumnMapping();
};

class Column {
  public:
    enum class Storage { F64, F32 };

    // `n` samples of storage `s` at the start of `map` (which must hold them).
    static Column mapped(std::shared_ptr<const ColumnMapping> map, Storage s, std::size_t n);
    bool is_mapped() const noexcept { return map_ != nullptr; }
    // A mapped column's resident pages given back (madvise): its samples stay in the file and
    // the page cache, and come back on the next read. Nothing for a column in memory.
    void drop_resident() const noexcept;

    Column() = default;
    explicit Column(Storage s) : storage_(s) {}
    Column(std::vector<double> v) : d_(std::move(v)) {}                         // NOLINT: implicit
    Column(std::vector<float> v) : storage_(Storage::F32), f_(std::move(v)) {}  // NOLINT
    Column(std::initializer_list<double> v) : d_(v) {}                          // NOLINT

    Storage storage() const noexcept { return storage_; }
    bool is_f32() const noexcept { return storage_ == Storage::F32; }
    // Converts the samples held to `s` (a no-op when they are already so stored).
    void set_storage(Storage s);

    std::size_t size() const noexcept { return map_ ? map_n_ : is_f32() ? f_.size() : d_.size(); }
    bool empty() const noexcept { return size() == 0; }
    std::size_t capacity() const noexcept {
        return map_ ? map_n_ : is_f32() ? f_.capacity() : d_.capacity();
    }
    std::size_t element_size() const noexcept { return is_f32() ? sizeof(float) : sizeof(double); }
    // Bytes of the samples held (capacity not counted).
    std::size_t bytes() const noexcept { return size() * element_size(); }

    double operator[](std::size_t i) const noexcept {
        return is_f32() ? static_cast<double>(fdata()[i]) : ddata()[i];
    }
    double front() const noexcept { return (*this)[0]; }
    double back() const noexcept { return (*this)[size() - 1]; }

    void set(std::size_t i, double v) {
        if (map_) [[unlikely]]
            materialize();
        if (is_f32())
            f_[i] = static_cast<float>(v);
        else
            d_[i] = v;
    }
    void push_back(double v) {
        if (map_) [[unlikely]]
            materialize();
        if (is_f32())
            f_.push_back(static_cast<float>(v));
        else
            d_.push_back(v);
    }
    void reserve(std::size_t n);
    void resize(std::size_t n, double fill = std::numeric_limits<double>::quiet_NaN());
    void assign(std::size_t n, double v);
    void clear() noexcept;
    // Gives the memory back (clear() keeps it).
    void release() noexcept;
    // Appends every sample of `other` (converted to this column's storage).
    void append(const Column& other);
    // v = f(v) for every sample, in place (unit conversions).
    template <class F>
    void transform(F f) {
        materialize();
        if (is_f32())
            for (auto& v : f_)
                v = static_cast<float>(f(static_cast<double>(v)));
        else
            for (auto& v : d_)
                v = f(v);
    }

    // The storage itself. f64() is empty for a float column and f32() for a double one.
    std::span<const double> f64() const noexcept {
        return is_f32() ? std::span<const double>() : std::span<const double>(ddata(), size());
    }
    std::span<const float> f32() const noexcept {
        return is_f32() ? std::span<const float>(fdata(), size()) : std::span<const float>();
    }
    // A view of the samples held, read as double.
    Samples samples() const noexcept { return is_f32() ? Samples(f32()) : Samples(f64()); }
    // The first byte of the storage in memory (for madvise and the like; a mapped column is
    // copied into memory first).
    void* raw_data() {
        materialize();
        return is_f32() ? static_cast<void*>(f_.data()) : static_cast<void*>(d_.data());
    }

    // Samples [first, first + n) as doubles into `out`.
    void copy_to(std::size_t first, std::size_t n, double* out) const noexcept;
    std::vector<double> to_vector() const;

    class const_iterator {
      public:
        using iterator_category = std::random_access_iterator_tag;
        using value_type = double;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = double;
        const_iterator() = default;
        const_iterator(const Column* c, std::size_t i) : c_(c), i_(i) {}
        double operator*() const noexcept { return (*c_)[i_]; }
        double operator[](difference_type k) const noexcept {
            return (*c_)[static_cast<std::size_t>(static_cast<difference_type>(i_) + k)];
        }
        const_iterator& operator++() noexcept { return ++i_, *this; }
        const_iterator operator++(int) noexcept { return {c_, i_++}; }
        const_iterator& operator--() noexcept { return --i_, *this; }
        const_iterator operator--(int) noexcept { return {c_, i_--}; }
        const_iterator& operator+=(difference_type k) noexcept {
            i_ = static_cast<std::size_t>(static_cast<difference_type>(i_) + k);
            return *this;
        }
        const_iterator& operator-=(difference_type k) noexcept { return *this += -k; }
        friend const_iterator operator+(const_iterator a, difference_type k) noexcept {
            return a += k;
        }
        friend const_iterator operator+(difference_type k, const_iterator a) noexcept {
            return a += k;
        }
        friend const_iterator operator-(const_iterator a, difference_type k) noexcept {
            return a -= k;
        }
        friend difference_type operator-(const_iterator a, const_iterator b) noexcept {
            return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
        }
        friend bool operator==(const_iterator a, const_iterator b) noexcept { return a.i_ == b.i_; }
        friend auto operator<=>(const_iterator a, const_iterator b) noexcept {
            return a.i_ <=> b.i_;
        }

      private:
        const Column* c_ = nullptr;
        std::size_t i_ = 0;
    };
    const_iterator begin() const noexcept { return {this, 0}; }
    const_iterator end() const noexcept { return {this, size()}; }

    // Equal values in order (NaN equals nothing, as for doubles), whatever the storage.
    friend bool operator==(const Column& a, const Column& b) noexcept;
    friend bool operator==(const Column& a, const std::vector<double>& b) noexcept;

  private:
    const float* fdata() const noexcept {
        return map_ ? static_cast<const float*>(map_->data) : f_.data();
    }
    const double* ddata() const noexcept {
        return map_ ? static_cast<const double*>(map_->data) : d_.data();
    }
    // A mapped column's samples copied into memory and the mapping let go (before any change).
    void materialize();

    Storage storage_ = Storage::F64;
    std::vector<double> d_;
    std::vector<float> f_;
    std::shared_ptr<const ColumnMapping> map_;
    std::size_t map_n_ = 0;
};

// Contiguous doubles of a column's samples [first, first + n): the column's own memory when it
// is stored as double, otherwise a copy (so a float column costs 8 bytes a sample only while a
// view of it lives).
class DoubleView {
  public:
    explicit DoubleView(const Column& c, std::size_t first = 0,
                        std::size_t n = static_cast<std::size_t>(-1));
    std::span<const double> span() const noexcept { return span_; }
    operator std::span<const double>() const noexcept { return span_; }  // NOLINT: implicit
    std::size_t size() const noexcept { return span_.size(); }
    double operator[](std::size_t i) const noexcept { return span_[i]; }

  private:
    std::vector<double> copy_;
    std::span<const double> span_;
};

}  // namespace imuwb::session
