#pragma once
// A 5-hour 40 Hz VN-100-like session in memory (720k samples x 9 channels: white noise plus a
// little rate random walk, so that every noise term has something to fit). Shared by the
// analysis and report benchmarks, whose targets are stated for exactly this session.
#include <cmath>
#include <random>

#include "imuwb/session/session.hpp"

namespace imuwb::bench {

inline session::Session make_five_hour_session() {
    using session::Quantity;
    constexpr double kRate = 40.0;
    constexpr std::size_t kN = 5 * 3600 * 40;
    session::Session s;
    s.source_path = "five_hours.imuwb";
    s.rate_hz = kRate;
    s.report.loader = "imuwb-session";
    s.report.clock = "host-monotonic";
    s.time_s.resize(kN);
    for (std::size_t i = 0; i < kN; ++i)
        s.time_s[i] = static_cast<double>(i) / kRate;
    std::mt19937_64 rng(42);
    struct Spec {
        const char* name;
        Quantity q;
        double mean, sigma;
    };
    const Spec specs[] = {{"gyro_x", Quantity::AngularRate, 1e-4, 4e-4},
                          {"gyro_y", Quantity::AngularRate, -2e-4, 4e-4},
                          {"gyro_z", Quantity::AngularRate, 3e-4, 4e-4},
                          {"accel_x", Quantity::SpecificForce, 0.1, 9e-3},
                          {"accel_y", Quantity::SpecificForce, -0.2, 9e-3},
                          {"accel_z", Quantity::SpecificForce, -9.8, 9e-3},
                          {"mag_x", Quantity::MagneticField, 2e-5, 1e-7},
                          {"mag_y", Quantity::MagneticField, -5e-6, 1e-7},
                          {"mag_z", Quantity::MagneticField, 4e-5, 1e-7}};
    for (const auto& sp : specs) {
        session::Channel c{sp.name, sp.q, session::si_unit(sp.q), {}};
        std::vector<double> vals(kN);
        std::normal_distribution<double> d(sp.mean, sp.sigma);
        double walk = 0;
        for (auto& v : vals) {
            walk += sp.sigma * 1e-3 * d(rng) / (std::abs(sp.mean) + sp.sigma);
            v = d(rng) + walk;
        }
        c.values = std::move(vals);
        s.channels.push_back(std::move(c));
    }
    return s;
}

}  // namespace imuwb::bench
