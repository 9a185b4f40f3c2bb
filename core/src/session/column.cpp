// Column and DoubleView (column.hpp).
#include "imuwb/session/column.hpp"

#include <algorithm>

namespace imuwb::session {

void Column::set_storage(Storage s) {
    if (s == storage_) return;
    if (s == Storage::F32) {
        f_.assign(d_.begin(), d_.end());  // rounds each to the nearest float
        std::vector<double>().swap(d_);
    } else {
        d_.assign(f_.begin(), f_.end());  // exact
        std::vector<float>().swap(f_);
    }
    storage_ = s;
}

void Column::reserve(std::size_t n) {
    if (is_f32())
        f_.reserve(n);
    else
        d_.reserve(n);
}

void Column::resize(std::size_t n, double fill) {
    if (is_f32())
        f_.resize(n, static_cast<float>(fill));
    else
        d_.resize(n, fill);
}

void Column::assign(std::size_t n, double v) {
    if (is_f32())
        f_.assign(n, static_cast<float>(v));
    else
        d_.assign(n, v);
}

void Column::clear() noexcept {
    d_.clear();
    f_.clear();
}

void Column::release() noexcept {
    std::vector<double>().swap(d_);
    std::vector<float>().swap(f_);
}

void Column::append(const Column& other) {
    if (is_f32()) {
        if (other.is_f32())
            f_.insert(f_.end(), other.f_.begin(), other.f_.end());
        else
            f_.insert(f_.end(), other.d_.begin(), other.d_.end());  // rounds to float
    } else {
        if (other.is_f32())
            d_.insert(d_.end(), other.f_.begin(), other.f_.end());
        else
            d_.insert(d_.end(), other.d_.begin(), other.d_.end());
    }
}

void Column::copy_to(std::size_t first, std::size_t n, double* out) const noexcept {
    if (is_f32())
        std::copy_n(f_.data() + first, n, out);
    else
        std::copy_n(d_.data() + first, n, out);
}

std::vector<double> Column::to_vector() const {
    if (!is_f32()) return d_;
    return std::vector<double>(f_.begin(), f_.end());
}

bool operator==(const Column& a, const Column& b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(a[i] == b[i])) return false;
    return true;
}

bool operator==(const Column& a, const std::vector<double>& b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < b.size(); ++i)
        if (!(a[i] == b[i])) return false;
    return true;
}

DoubleView::DoubleView(const Column& c, std::size_t first, std::size_t n) {
    first = std::min(first, c.size());
    n = std::min(n, c.size() - first);
    if (!c.is_f32()) {
        span_ = c.f64().subspan(first, n);
    } else {
        copy_.resize(n);
        c.copy_to(first, n, copy_.data());
        span_ = copy_;
    }
}

}  // namespace imuwb::session
