#pragma once
// SpscRing<T>: a fixed-capacity, lock-free single-producer / single-consumer ring.
//
// The producer (the link thread) calls push(); it never blocks and never allocates: when the
// ring is full the new element is dropped and counted in overflows(). The consumer (the GUI's
// timer, the CLI's status line) calls pop_all() or drain() from one other thread.
// Elements are moved in and out of pre-constructed slots, so a T that owns heap memory
// (a Sample's raw line) keeps its capacity between laps.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

namespace imuwb::link {

template <class T>
class SpscRing {
  public:
    // `capacity` is rounded up to a power of two (at least 2).
    explicit SpscRing(std::size_t capacity = 8192) : slots_(round_up(capacity)) {
        mask_ = slots_.size() - 1;
    }
    SpscRing(const SpscRing&) = delete;
    SpscRing& operator=(const SpscRing&) = delete;

    std::size_t capacity() const noexcept { return slots_.size(); }

    // Producer only. False (and one overflow counted) when the ring is full.
    bool push(T value) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        const std::size_t tail = tail_.load(std::memory_order_acquire);
        if (head - tail == slots_.size()) {
            overflows_.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        slots_[head & mask_] = std::move(value);
        head_.store(head + 1, std::memory_order_release);
        return true;
    }

    // Consumer only: moves every available element to the end of `out`; returns how many.
    std::size_t pop_all(std::vector<T>& out) {
        return drain([&out](T&& v) { out.push_back(std::move(v)); });
    }

    // Consumer only: calls fn(T&&) for each available element, oldest first; returns how many.
    template <class F>
    std::size_t drain(F&& fn) {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        const std::size_t head = head_.load(std::memory_order_acquire);
        for (std::size_t i = tail; i != head; ++i)
            fn(std::move(slots_[i & mask_]));
        tail_.store(head, std::memory_order_release);
        return head - tail;
    }

    // Either side: elements waiting (a snapshot).
    std::size_t size() const noexcept {
        return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
    }
    // Elements dropped because the ring was full.
    std::uint64_t overflows() const noexcept { return overflows_.load(std::memory_order_relaxed); }

  private:
    static std::size_t round_up(std::size_t n) {
        std::size_t c = 2;
        while (c < n)
            c <<= 1;
        return c;
    }

    std::vector<T> slots_;
    std::size_t mask_ = 0;
    alignas(64) std::atomic<std::size_t> head_{0};  // next slot the producer writes
    alignas(64) std::atomic<std::size_t> tail_{0};  // next slot the consumer reads
    alignas(64) std::atomic<std::uint64_t> overflows_{0};
};

}  // namespace imuwb::link
