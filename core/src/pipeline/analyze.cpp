#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/quantity.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

namespace imuwb::pipeline {
namespace {

bool is_sensor_channel(const session::Channel& c) {
    const std::string& name = c.name;
    return name.rfind("gyro_", 0) == 0 || name.rfind("accel_", 0) == 0 ||
           name.rfind("mag_", 0) == 0 || c.quantity == session::Quantity::AngularRate ||
           c.quantity == session::Quantity::SpecificForce ||
           c.quantity == session::Quantity::MagneticField;
}

// Progress shared by the channel workers: the fraction is the mean over channels; the user's
// callback is only called from the thread that called analyze().
class SharedProgress {
  public:
    SharedProgress(std::size_t channels, const ProgressFn& fn) : done_(channels), fn_(fn) {}
    ProgressFn for_channel(std::size_t i) {
        return [this, i](double f) {
            {
                std::lock_guard lock(mutex_);
                done_[i] = f;
            }
            return !cancelled_.load();
        };
    }
    // Called periodically from the caller's thread; false once the user cancelled.
    bool poll() {
        double sum = 0;
        {
            std::lock_guard lock(mutex_);
            for (double d : done_)
                sum += d;
        }
        const double f = done_.empty() ? 1.0 : sum / static_cast<double>(done_.size());
        if (!report_progress(fn_, f)) cancelled_ = true;
        return !cancelled_;
    }
    bool cancelled() const { return cancelled_; }

  private:
    std::mutex mutex_;
    std::vector<double> done_;
    const ProgressFn& fn_;
    std::atomic<bool> cancelled_{false};
};

void channel_names(const session::Channel& ch, ChannelAnalysis& out) {
    out.name = ch.name;
    out.quantity = ch.quantity;
    out.unit = ch.unit;
}

// A channel's statistics and histogram (one task; its Allan deviation is another).
void channel_stats(const session::Channel& ch, std::size_t first, std::size_t count,
                   const AnalyzeOptions& opt, ChannelAnalysis& out) {
    // The kernels read the column where it lies (float32 or double), in double (column.hpp).
    const Samples data = ch.values.samples().subspan(first, count);
    if (opt.histogram || (opt.statistics && opt.stats.sorted)) {  // sort once for both
        // Float samples sort as floats: half the memory, and each reads back exactly.
        std::vector<float> sorted_f;
        std::vector<double> sorted_d;
        Samples sorted;
        if (data.is_f32()) {
            sorted_f = analysis::sorted_finite_f32(data.f32());
            sorted = std::span<const float>(sorted_f);
        } else {
            sorted_d = analysis::sorted_finite(data);
            sorted = sorted_d;
        }
        if (opt.statistics) out.stats = analysis::compute_stats(data, sorted, opt.stats);
        if (opt.histogram) out.histogram = analysis::make_histogram_sorted(sorted, opt.hist);
    } else if (opt.statistics) {
        out.stats = analysis::compute_stats(data, opt.stats);
    }
}

// A channel's Allan deviation, noise parameters and datasheet comparison.
void channel_allan(const session::Channel& ch, std::size_t first, std::size_t count, double tau0,
                   const AnalyzeOptions& opt, const noise::SensorSpec* spec,
                   const ProgressFn& progress, ChannelAnalysis& out) {
    const Samples data = ch.values.samples().subspan(first, count);
    analysis::AllanOptions ao = opt.allan_options;
    ao.tau0 = tau0;
    ao.threads = 1;  // parallelism is across tasks
    out.allan = analysis::compute_allan(data, ao, progress);
    if (out.allan.status != Status::Ok || !opt.noise) return;
    const auto q = sensor_quantity(ch.quantity);
    if (!q || ao.input != analysis::InputKind::Rate) return;
    out.noise = noise::estimate_noise(out.allan, *q, opt.noise_options);
    out.noise->channel = ch.name;
    noise::check_periodic_in_spectrum(*out.noise, data, tau0);  // the same peak in the spectrum?
    if (spec) out.comparison = noise::compare(*out.noise, *spec);
}

}  // namespace

analysis::Stationarity stationarity_of(const session::Session& s) {
    std::vector<Samples> chans;
    for (const auto& c : s.channels)
        if ((c.quantity == session::Quantity::AngularRate ||
             c.quantity == session::Quantity::SpecificForce) &&
            c.values.size() == s.time_s.size())
            chans.push_back(c.values.samples());
    auto out = analysis::find_stationary_range(s.time_s, chans);
    for (const auto& c : s.channels)
        c.values.drop_resident();  // a spilled session's columns back to their files
    return out;
}

std::optional<noise::SensorQuantity> sensor_quantity(session::Quantity q) noexcept {
    switch (q) {
        case session::Quantity::AngularRate:
            return noise::SensorQuantity::AngularRate;
        case session::Quantity::SpecificForce:
            return noise::SensorQuantity::SpecificForce;
        case session::Quantity::MagneticField:
            return noise::SensorQuantity::MagneticField;
        default:
            return std::nullopt;
    }
}

AnalysisReport analyze(const session::Session& s, const AnalyzeOptions& opt,
                       const ProgressFn& progress) {
    AnalysisReport r;
    r.source = s.source_path;
    auto fail = [&r](std::string msg) {
        r.status = Status::Error;
        r.message = std::move(msg);
        r.channels.clear();
        return r;
    };
    if (s.rate_hz <= 0 || !std::isfinite(s.rate_hz))
        return fail("the session has no sample rate: give one (e.g. --rate 40)");
    r.rate_hz = s.rate_hz;
    r.tau0 = 1.0 / s.rate_hz;

    // The selected range.
    const auto& t = s.time_s;
    std::size_t lo = 0, hi = s.size();
    r.stationarity = stationarity_of(s);
    std::optional<double> t_begin = opt.t_begin, t_end = opt.t_end;
    if (opt.auto_range) {
        t_begin = r.stationarity.proposed.begin;
        t_end = r.stationarity.proposed.end;
        r.notes.push_back("range auto: " + r.stationarity.text);
    }
    if (t_begin)
        lo = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), *t_begin) - t.begin());
    if (t_end)
        hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), *t_end) - t.begin());
    if (hi <= lo || hi - lo < 2) return fail("the selected time range holds fewer than 2 samples");
    r.first_sample = lo;
    r.samples = hi - lo;
    r.t_begin = t[lo];
    r.t_end = t[hi - 1];

    // Channels.
    std::vector<const session::Channel*> chans;
    if (opt.channels.empty()) {
        for (const auto& c : s.channels)
            if (is_sensor_channel(c)) chans.push_back(&c);
        if (chans.empty())
            return fail("the session has no gyro, accelerometer or magnetometer channel (it has: " +
                        channel_list(s) +
                        "); name the channels and say what they measure (imuwb: --channels C "
                        "--quantity gyro|accel|mag [--unit U]; the workstation: the open "
                        "dialog)");
    } else {
        for (const auto& name : opt.channels) {
            const auto* c = s.find(name);
            if (!c) {
                return fail("no channel '" + name + "' in the session (it has: " + channel_list(s) +
                            ")");
            }
            chans.push_back(c);
        }
    }

    // Datasheet.
    noise::DatasheetLibrary lib;
    const noise::Datasheet* sheet = nullptr;
    if (!opt.datasheet.empty()) {
        lib = noise::load_datasheets(opt.datasheet_dirs.empty() ? noise::default_datasheet_dirs()
                                                                : opt.datasheet_dirs);
        sheet = lib.find(opt.datasheet);
        if (!sheet) {
            std::string have;
            for (const auto& d : lib.sheets)
                have += (have.empty() ? "" : ", ") + d.model;
            return fail("no datasheet profile '" + opt.datasheet +
                        "' (available: " + (have.empty() ? std::string("none") : have) + ")");
        }
        r.datasheet_model = sheet->model;
        for (const auto& e : lib.errors)
            r.notes.push_back("datasheet file skipped: " + e);
    }

    // Per channel, spread over the workers.
    r.channels.resize(chans.size());
    for (std::size_t i = 0; i < chans.size(); ++i) {
        if (chans[i]->values.size() < hi)
            return fail("channel '" + chans[i]->name + "' is shorter than the time base");
        channel_names(*chans[i], r.channels[i]);
    }
    // Stationary summary from the standard channels, over the same range. Alone: it reads six
    // columns at once (1.7 GB of a day at 800 Hz), then gives a spilled session's pages back.
    auto span_of = [&](const char* name) -> Samples {
        const auto* c = s.find(name);
        if (!c || c->values.size() < hi) return {};
        return c->values.samples().subspan(lo, hi - lo);
    };
    const auto ax = span_of("accel_x"), ay = span_of("accel_y"), az = span_of("accel_z");
    const auto mx = span_of("mag_x"), my = span_of("mag_y"), mz = span_of("mag_z");
    if (!ax.empty() || !mx.empty())
        r.stationary = analysis::stationary_summary(ax, ay, az, mx, my, mz);
    for (const char* name : {"accel_x", "accel_y", "accel_z", "mag_x", "mag_y", "mag_z"})
        if (const auto* c = s.find(name)) c->values.drop_resident();
    // The tasks: each channel's Allan deviation and its statistics (two tasks, so that the last
    // channel is not left to one core while the other idles).
    enum class Kind { Allan, Stats };
    struct Task {
        Kind kind;
        std::size_t channel;
    };
    std::vector<Task> tasks;
    for (std::size_t i = 0; i < chans.size(); ++i) {
        if (opt.allan) tasks.push_back({Kind::Allan, i});
        if (opt.statistics || opt.histogram) tasks.push_back({Kind::Stats, i});
    }
    std::vector<std::atomic<int>> left(chans.size());  // a channel's tasks not yet done
    for (const Task& task : tasks)
        ++left[task.channel];
    SharedProgress shared(chans.size(), progress);
    std::atomic<std::size_t> next{0};
    std::atomic<unsigned> finished{0};
    auto worker = [&] {
        for (std::size_t k = next++; k < tasks.size() && !shared.cancelled(); k = next++) {
            const Task& job = tasks[k];
            const session::Channel& ch = *chans[job.channel];
            if (job.kind == Kind::Allan) {
                const noise::SensorSpec* spec =
                    sheet ? sheet->sensor_for_channel(ch.name) : nullptr;
                channel_allan(ch, lo, hi - lo, r.tau0, opt, spec, shared.for_channel(job.channel),
                              r.channels[job.channel]);
            } else {
                channel_stats(ch, lo, hi - lo, opt, r.channels[job.channel]);
            }
            // A spilled column's pages go back to its file once its last task is done: memory
            // holds the columns being analysed, not every one read so far (a day at 800 Hz is
            // 3 GB of them).
            if (--left[job.channel] == 0) ch.values.drop_resident();
        }
        ++finished;
    };
    const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t wanted =
        opt.threads > 0 ? static_cast<std::size_t>(opt.threads) : std::min<std::size_t>(2, hw);
    const unsigned n_threads = static_cast<unsigned>(
        std::clamp<std::size_t>(wanted, 1, std::max<std::size_t>(1, tasks.size())));
    {
        // Workers compute; this thread only relays progress (so the callback runs here).
        std::vector<std::jthread> pool;
        for (unsigned k = 0; k < n_threads; ++k)
            pool.emplace_back(worker);
        while (finished.load() < n_threads) {
            shared.poll();
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    }
    for (const auto& d : r.stationarity.disturbed)
        if (d.end >= r.t_begin && d.begin <= r.t_end) {
            r.notes.push_back("the analysed range is not stationary: " + r.stationarity.text +
                              " (imuwb: --range auto; the workstation: Stationary part)");
            break;
        }
    if (!shared.poll() || shared.cancelled()) {
        r.status = Status::Cancelled;
        r.message = "cancelled";
        r.channels.clear();
        return r;
    }
    for (const auto& c : r.channels) {
        if (opt.allan && c.allan.status == Status::Error)
            r.notes.push_back("Allan deviation of " + c.name + ": " + c.allan.message);
    }
    return r;
}

}  // namespace imuwb::pipeline
