// Column and DoubleView (column.hpp).
#include "imuwb/session/column.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

namespace imuwb::session {

ColumnMapping::~ColumnMapping() {
    if (data && bytes) munmap(const_cast<void*>(data), bytes);
}

Column Column::mapped(std::shared_ptr<const ColumnMapping> map, Storage s, std::size_t n) {
    Column c(s);
    c.map_ = std::move(map);
    c.map_n_ = n;
    return c;
}

void Column::drop_resident() const noexcept {
    if (!map_ || !map_->data) return;
    // Whole pages only (the mapping starts on one); the kernel refills them from the file.
    madvise(const_cast<void*>(map_->data), map_->bytes, MADV_DONTNEED);
}

void Column::materialize() {
    if (!map_) return;
    if (is_f32())
        f_.assign(fdata(), fdata() + map_n_);
    else
        d_.assign(ddata(), ddata() + map_n_);
    map_.reset();
    map_n_ = 0;
}

void Column::set_storage(Storage s) {
    if (s == storage_) return;
    materialize();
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
    materialize();
    if (is_f32())
        f_.reserve(n);
    else
        d_.reserve(n);
}

void Column::resize(std::size_t n, double fill) {
    materialize();
    if (is_f32())
        f_.resize(n, static_cast<float>(fill));
    else
        d_.resize(n, fill);
}

void Column::assign(std::size_t n, double v) {
    map_.reset();  // replaced whole
    map_n_ = 0;
    if (is_f32())
        f_.assign(n, static_cast<float>(v));
    else
        d_.assign(n, v);
}

void Column::clear() noexcept {
    map_.reset();
    map_n_ = 0;
    d_.clear();
    f_.clear();
}

void Column::release() noexcept {
    map_.reset();
    map_n_ = 0;
    std::vector<double>().swap(d_);
    std::vector<float>().swap(f_);
}

void Column::append(const Column& other) {
    materialize();
    if (is_f32()) {
        if (other.is_f32())
            f_.insert(f_.end(), other.fdata(), other.fdata() + other.size());
        else
            f_.insert(f_.end(), other.ddata(), other.ddata() + other.size());  // rounds to float
    } else {
        if (other.is_f32())
            d_.insert(d_.end(), other.fdata(), other.fdata() + other.size());
        else
            d_.insert(d_.end(), other.ddata(), other.ddata() + other.size());
    }
}

void Column::copy_to(std::size_t first, std::size_t n, double* out) const noexcept {
    if (is_f32())
        std::copy_n(fdata() + first, n, out);
    else
        std::copy_n(ddata() + first, n, out);
}

std::vector<double> Column::to_vector() const {
    if (!is_f32()) return std::vector<double>(ddata(), ddata() + size());
    return std::vector<double>(fdata(), fdata() + size());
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
