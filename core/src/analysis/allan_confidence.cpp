// Noise identification for the taus of one compute_allan run (allan_kernels.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "allan_kernels.hpp"
#include "imuwb/analysis/uncertainty.hpp"

namespace imuwb::analysis::detail {
namespace {

// Pyramid level j (blocks of 2^j samples) used at averaging factor m: 0 below m = 128, else
// floor(log2(m / 64)), so that the level series keeps at least 64 points per block of m.
int level_of(std::int64_t m) {
    int j = 0;
    while ((std::int64_t{64} << (j + 1)) <= m)
        ++j;
    return j;
}

}  // namespace

void NoiseIdentifier::prepare(std::int64_t max_m) {
    if (input_ != InputKind::Rate) return;
    const int top = level_of(max_m);
    Samples prev = data_;
    for (int j = static_cast<int>(levels_.size()) + 1; j <= top; ++j) {
        if (j > 1) prev = std::span<const double>(std::as_const(levels_.back()).span());
        BigBuffer next(prev.size() / 2);
        double* out = next.data();
        for (std::size_t i = 0; i < next.size(); ++i)
            out[i] = 0.5 * (prev[2 * i] + prev[2 * i + 1]);
        levels_.push_back(std::move(next));
    }
}

Samples NoiseIdentifier::level_for(std::int64_t m, std::int64_t& m_eff) const {
    const int j = input_ == InputKind::Rate
                      ? std::min<int>(level_of(m), static_cast<int>(levels_.size()))
                      : 0;
    const std::int64_t b = std::int64_t{1} << j;
    m_eff = std::max<std::int64_t>(1, (m + b / 2) / b);  // m / b rounded
    Samples s = j == 0 ? data_
                       : Samples(std::span<const double>(
                             std::as_const(levels_[static_cast<std::size_t>(j - 1)]).span()));
    // At most kIdBlocks blocks (rate) or points (phase): the central part of the record.
    const auto um = static_cast<std::size_t>(m_eff);
    const std::size_t keep = input_ == InputKind::Rate
                                 ? static_cast<std::size_t>(kIdBlocks) * um
                                 : static_cast<std::size_t>(kIdBlocks - 1) * um + 1;
    if (s.size() > keep) s = s.subspan((s.size() - keep) / 2, keep);
    return s;
}

NoiseId NoiseIdentifier::identify(std::int64_t m) const {
    std::int64_t m_eff = 1;
    const Samples s = level_for(m, m_eff);
    return identify_noise_lag1(s, input_, m_eff, dmax_);
}

std::int64_t NoiseIdentifier::cost(std::int64_t m) const {
    // As level_for() after prepare(), from the sizes alone (callable before prepare()).
    const int j = input_ == InputKind::Rate ? level_of(m) : 0;
    const std::int64_t b = std::int64_t{1} << j;
    const std::int64_t m_eff = std::max<std::int64_t>(1, (m + b / 2) / b);
    const auto size = static_cast<std::int64_t>(data_.size() >> j);
    if (input_ == InputKind::Rate) return std::min(size, kIdBlocks * m_eff);
    return std::min(size, (kIdBlocks - 1) * m_eff + 1) / m_eff + 1;
}

}  // namespace imuwb::analysis::detail
