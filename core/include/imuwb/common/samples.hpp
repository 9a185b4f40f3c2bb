#pragma once
// Samples: a read-only view of samples stored as double or as float32 (session::Column), read as
// double. For kernels that walk several channels at once (stationarity, the stationary summary),
// so that a float column is read where it lies instead of copied.
#include <cstddef>
#include <iterator>
#include <span>
#include <vector>

namespace imuwb {

class Samples {
  public:
    Samples() = default;
    Samples(std::span<const double> d) noexcept : d_(d.data()), n_(d.size()) {}     // NOLINT
    Samples(std::span<const float> f) noexcept : f_(f.data()), n_(f.size()) {}      // NOLINT
    Samples(const std::vector<double>& v) noexcept : d_(v.data()), n_(v.size()) {}  // NOLINT

    std::size_t size() const noexcept { return n_; }
    bool empty() const noexcept { return n_ == 0; }
    bool is_f32() const noexcept { return f_ != nullptr; }
    double operator[](std::size_t i) const noexcept {
        return f_ ? static_cast<double>(f_[i]) : d_[i];
    }
    double front() const noexcept { return (*this)[0]; }
    double back() const noexcept { return (*this)[n_ - 1]; }
    // The storage: f32() is empty for double samples, f64() for float ones.
    std::span<const float> f32() const noexcept {
        return f_ ? std::span<const float>(f_, n_) : std::span<const float>();
    }
    std::span<const double> f64() const noexcept {
        return f_ ? std::span<const double>() : std::span<const double>(d_, n_);
    }
    Samples subspan(std::size_t first, std::size_t n) const noexcept {
        Samples s;
        if (first > n_) first = n_;
        if (n > n_ - first) n = n_ - first;
        s.n_ = n;
        if (f_)
            s.f_ = f_ + first;
        else
            s.d_ = d_ + first;
        return s;
    }

    // f(std::span<const float>) or f(std::span<const double>): hot loops run on the storage's
    // own type (no branch per sample).
    template <class F>
    decltype(auto) visit(F&& f) const {
        if (f_) return f(std::span<const float>(f_, n_));
        return f(std::span<const double>(d_, n_));
    }

    class iterator {
      public:
        using iterator_category = std::random_access_iterator_tag;
        using value_type = double;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = double;
        iterator() = default;
        iterator(const Samples* s, std::size_t i) : s_(s), i_(i) {}
        double operator*() const noexcept { return (*s_)[i_]; }
        iterator& operator++() noexcept { return ++i_, *this; }
        iterator operator++(int) noexcept { return {s_, i_++}; }
        friend bool operator==(iterator a, iterator b) noexcept { return a.i_ == b.i_; }
        friend difference_type operator-(iterator a, iterator b) noexcept {
            return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
        }

      private:
        const Samples* s_ = nullptr;
        std::size_t i_ = 0;
    };
    iterator begin() const noexcept { return {this, 0}; }
    iterator end() const noexcept { return {this, n_}; }

  private:
    const double* d_ = nullptr;
    const float* f_ = nullptr;
    std::size_t n_ = 0;
};

}  // namespace imuwb
