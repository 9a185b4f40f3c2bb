#pragma once
// Transparent huge pages for large, freshly allocated arrays. On this project's VMs a first-touch
// 4 KiB page fault costs ~15-25 us (more than sorting the 512 doubles on the page); a 2 MiB page
// takes one fault. Advisory only: where THP is off or unsupported nothing changes but speed.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <span>
#include <utility>

namespace imuwb {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Asks for huge pages on the 2 MiB-aligned interior of [p, p + bytes).
inline void advise_huge_pages(const void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (!p || bytes < kHugePage) return;
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHugePage - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

// An uninitialised array of trivially copyable T; from 2 MiB up, 2 MiB aligned and advised for
// huge pages. Move-only; throws std::bad_alloc.
template <class T>
class HugeArray {
  public:
    HugeArray() = default;
    explicit HugeArray(std::size_t n) : n_(n) {
        if (n == 0) return;
        if (n > (std::size_t{1} << 60) / sizeof(T)) throw std::bad_alloc();
        if (n * sizeof(T) < kHugePage) {  // small: a plain allocation, no 2 MiB padding
            p_ = static_cast<T*>(std::malloc(n * sizeof(T)));
        } else {
            const std::size_t bytes = (n * sizeof(T) + kHugePage - 1) / kHugePage * kHugePage;
            p_ = static_cast<T*>(std::aligned_alloc(kHugePage, bytes));
            advise_huge_pages(p_, bytes);
        }
        if (!p_) throw std::bad_alloc();
    }
    HugeArray(HugeArray&& o) noexcept
        : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)) {}
    HugeArray& operator=(HugeArray&& o) noexcept {
        if (this != &o) {
            std::free(p_);
            p_ = std::exchange(o.p_, nullptr);
            n_ = std::exchange(o.n_, 0);
        }
        return *this;
    }
    HugeArray(const HugeArray&) = delete;
    HugeArray& operator=(const HugeArray&) = delete;
    ~HugeArray() { std::free(p_); }

    T* data() noexcept { return p_; }
    const T* data() const noexcept { return p_; }
    std::size_t size() const noexcept { return n_; }
    T& operator[](std::size_t i) noexcept { return p_[i]; }
    const T& operator[](std::size_t i) const noexcept { return p_[i]; }
    std::span<T> span() noexcept { return {p_, n_}; }
    std::span<const T> span() const noexcept { return {p_, n_}; }

  private:
    T* p_ = nullptr;
    std::size_t n_ = 0;
};

}  // namespace imuwb
