// estimate_noise_from_rate: compute_allan + estimate_noise.
#include "imuwb/noise/noise_params.hpp"

namespace imuwb::noise {

NoiseParams estimate_noise_from_rate(std::span<const double> rate, double tau0,
                                     SensorQuantity quantity, const NoiseOptions& options,
                                     const ProgressFn& progress) {
    analysis::AllanOptions ao;
    ao.estimator = analysis::Estimator::OADEV;
    ao.input = analysis::InputKind::Rate;
    ao.tau0 = tau0;
    ao.grid.kind = analysis::TauGrid::Kind::Dense;
    ao.confidence = true;
    const auto allan = analysis::compute_allan(rate, ao, progress);
    NoiseParams p = estimate_noise(allan, quantity, options);
    check_periodic_in_spectrum(p, rate, tau0);
    return p;
}

void check_periodic_in_spectrum(NoiseParams& params, Samples rate, double tau0) {
    auto& per = params.fit.periodic;
    if (per.found && tau0 > 0)
        per.spectrum = analysis::check_sinusoid_in_spectrum(rate, 1.0 / tau0, per.frequency_hz);
}

}  // namespace imuwb::noise
