#include "analysis_options.hpp"

#include <stdexcept>

#include "session_input.hpp"

namespace imuwb::cli {

const std::set<std::string> kAnalysisOptions = {"max-n2",    "datasheet", "channels",
                                                "estimator", "taus",      "ci"};

pipeline::AnalyzeOptions analysis_options(const Args& args) {
    pipeline::AnalyzeOptions opt;
    auto& ao = opt.allan_options;
    if (auto g = args.value("taus")) ao.grid = parse_taus(*g);
    ao.grid.extend_to_n2 = args.flag("max-n2");
    if (auto e = args.value("estimator")) {
        if (!analysis::parse_estimator(*e, ao.estimator))
            throw std::invalid_argument(
                "--estimator expects oadev, adev, mdev, tdev, hdev, ohdev or totdev, got '" + *e +
                "'");
    }
    if (auto ci = args.value("ci")) ao.ci_level = parse_ci(*ci);
    opt.datasheet = args.value_or("datasheet", "");
    opt.auto_range = parse_range(args, opt.t_begin, opt.t_end);
    return opt;
}

std::vector<std::string> channels_for(const Args& args, const std::vector<std::string>& columns) {
    if (auto c = args.value("channels")) return parse_channels(*c);
    return columns;
}

}  // namespace imuwb::cli
