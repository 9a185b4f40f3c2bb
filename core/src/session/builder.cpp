#include "imuwb/session/builder.hpp"

#include "session/time_floor.hpp"

#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "imuwb/common/huge_pages.hpp"

namespace imuwb::session {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Once spilling, the rows held in memory are written out every 64 MiB of columns.
constexpr std::size_t kSpillChunkBytes = std::size_t{64} << 20;

struct StdName {
    std::string_view name;
    Quantity q;
};

constexpr StdName kStandard[] = {
    {"gyro_x", Quantity::AngularRate},
    {"gyro_y", Quantity::AngularRate},
    {"gyro_z", Quantity::AngularRate},
    {"accel_x", Quantity::SpecificForce},
    {"accel_y", Quantity::SpecificForce},
    {"accel_z", Quantity::SpecificForce},
    {"mag_x", Quantity::MagneticField},
    {"mag_y", Quantity::MagneticField},
    {"mag_z", Quantity::MagneticField},
    {"yaw", Quantity::Angle},
    {"pitch", Quantity::Angle},
    {"roll", Quantity::Angle},
    {"temperature", Quantity::Temperature},
    {"pressure", Quantity::Pressure},
    {"lin_accel_x", Quantity::LinearAccel},
    {"lin_accel_y", Quantity::LinearAccel},
    {"lin_accel_z", Quantity::LinearAccel},
    {"delta_theta_x", Quantity::Other},
    {"delta_theta_y", Quantity::Other},
    {"delta_theta_z", Quantity::Other},
    {"delta_vel_x", Quantity::Other},
    {"delta_vel_y", Quantity::Other},
    {"delta_vel_z", Quantity::Other},
};

std::string default_unit(std::string_view name, Quantity q) {
    if (q != Quantity::Other) return si_unit(q);
    if (name.starts_with("delta_theta_")) return "rad";
    if (name.starts_with("delta_vel_")) return "m/s";
    if (name == "dt") return "s";
    return "";
}

void list_indices(std::ostringstream& os, const std::vector<std::size_t>& idx,
                  std::uint64_t total) {
    for (std::size_t i = 0; i < idx.size(); ++i)
        os << (i ? ", " : "") << idx[i];
    if (total > idx.size()) os << ", ...";
}

}  // namespace

Quantity quantity_of(std::string_view channel_name) noexcept {
    for (const auto& s : kStandard)
        if (s.name == channel_name) return s.q;
    return Quantity::Other;
}

void SessionBuilder::reserve(std::size_t samples) {
    reserve_ = samples;
    time_.reserve(samples);
    advise_huge_pages(time_.data(), time_.capacity() * sizeof(double));
    for (auto& c : channels_) {
        c.values.reserve(samples);
        advise_huge_pages(c.values.raw_data(), c.values.capacity() * c.values.element_size());
    }
}

std::size_t SessionBuilder::column(std::string_view name, bool fill, Column::Storage storage) {
    auto it = index_.find(std::string(name));
    if (it != index_.end()) return it->second;
    Channel c;
    c.name = std::string(name);
    c.quantity = quantity_of(name);
    auto u = units_.find(c.name);
    c.unit = u != units_.end() ? u->second : default_unit(name, c.quantity);
    c.values = Column(storage);
    if (fill) {
        c.values.reserve(std::max(reserve_, time_.capacity()));
        advise_huge_pages(c.values.raw_data(), c.values.capacity() * c.values.element_size());
        // Earlier rows lack this channel; the current row (already begun) too until set().
        c.values.assign(memory_rows(), kNaN);
    }
    channels_.push_back(std::move(c));
    index_.emplace(std::string(name), channels_.size() - 1);
    if (spilled_rows_ > 0) open_spill(channels_.size() - 1);
    return channels_.size() - 1;
}

void SessionBuilder::set_times(std::vector<double>&& time_s) {
    if (!time_.empty() || !channels_.empty())
        throw std::logic_error("SessionBuilder::set_times on a builder that holds rows");
    time_ = std::move(time_s);
}

void SessionBuilder::add_column(std::string_view name, std::vector<double>&& values) {
    if (values.size() != time_.size())
        throw std::logic_error("SessionBuilder::add_column: " + std::to_string(values.size()) +
                               " values for " + std::to_string(time_.size()) + " rows");
    channels_[column(name, false)].values = std::move(values);
}

void SessionBuilder::append(SessionBuilder&& other) {
    const std::size_t n0 = time_.size(), n1 = other.time_.size();
    for (const auto& [name, unit] : other.units_)
        units_.emplace(name, unit);
    if (other.spilled_rows_ > 0)
        throw std::logic_error("SessionBuilder::append of a builder that spilled");
    std::vector<char> filled(channels_.size() + other.channels_.size(), 0);
    for (auto& oc : other.channels_) {
        // A new column starts with n0 NaNs, stored as the other side's.
        const std::size_t col = column(oc.name, true, oc.values.storage());
        auto& v = channels_[col].values;
        if (v.empty() && n0 == 0 && v.capacity() < oc.values.size() &&
            v.storage() == oc.values.storage()) {
            v = std::move(oc.values);
        } else {
            v.append(oc.values);
        }
        filled[col] = 1;
    }
    for (std::size_t c = 0; c < channels_.size(); ++c)
        if (!filled[c]) channels_[c].values.resize(n0 + n1 - spilled_rows_, kNaN);
    time_.insert(time_.end(), other.time_.begin(), other.time_.end());
    other = SessionBuilder{};
    if (spill_bytes_ > 0 && memory_bytes() > (spilled_rows_ > 0 ? kSpillChunkBytes : spill_bytes_))
        spill_rows();
}

void SessionBuilder::set(std::size_t col, double v) {
    auto& vals = channels_[col].values;
    // The row was begun by begin_row(): every column has time_.size() entries.
    vals.set(vals.size() - 1, v);
}

void SessionBuilder::begin_row(double time_s) {
    time_.push_back(time_s);
    for (auto& c : channels_)
        c.values.push_back(kNaN);
}

void SessionBuilder::add(double time_s, const protocol::Sample& s) {
    namespace f = protocol::field;
    begin_row(time_s);
    // Column lookups by name are cached per call site: a sample sets up to ~30 channels.
    auto col = [&](Slot slot, const char* name) {
        auto& c = slots_[static_cast<std::size_t>(slot)];
        if (c == kNoColumn) {
            const bool exact = slot == Slot::Dt || slot == Slot::Status || slot == Slot::Count;
            c = column(name, true, exact ? Column::Storage::F64 : sample_storage_);
        }
        return c;
    };
    auto put3 = [&](Slot first, const char* x, const char* y, const char* z,
                    const Eigen::Vector3d& v) {
        set(col(first, x), v.x());
        set(col(static_cast<Slot>(static_cast<int>(first) + 1), y), v.y());
        set(col(static_cast<Slot>(static_cast<int>(first) + 2), z), v.z());
    };
    if (s.has(f::Gyro)) put3(Slot::GyroX, "gyro_x", "gyro_y", "gyro_z", s.gyro);
    if (s.has(f::Accel)) put3(Slot::AccelX, "accel_x", "accel_y", "accel_z", s.accel);
    if (s.has(f::Mag)) put3(Slot::MagX, "mag_x", "mag_y", "mag_z", s.mag_T);
    if (s.has(f::Ypr)) {
        put3(Slot::Yaw, "yaw", "pitch", "roll", s.ypr_rad);
    } else if (s.has(f::Quaternion)) {
        put3(Slot::Yaw, "yaw", "pitch", "roll", protocol::ypr_from_quat(s.quat));
    }
    // A quaternion the unit sent is a column; one computed from yaw/pitch/roll is not (it says
    // nothing the angles do not, and would be 4 more columns of a day's session).
    if (s.has(f::Quaternion) && !s.has(f::QuaternionDerived)) {
        set(col(Slot::QW, "quat_w"), s.quat.w());
        set(col(Slot::QX, "quat_x"), s.quat.x());
        set(col(Slot::QY, "quat_y"), s.quat.y());
        set(col(Slot::QZ, "quat_z"), s.quat.z());
    }
    if (s.has(f::LinearAccelBody) || s.has(f::LinearAccelNed))
        put3(Slot::LinX, "lin_accel_x", "lin_accel_y", "lin_accel_z", s.lin_accel);
    if (s.has(f::Temperature)) set(col(Slot::Temp, "temperature"), s.temperature_C);
    if (s.has(f::Pressure)) set(col(Slot::Pres, "pressure"), s.pressure_Pa);
    if (s.has(f::DeltaTheta)) {
        put3(Slot::DthX, "delta_theta_x", "delta_theta_y", "delta_theta_z", s.delta_theta);
        set(col(Slot::Dt, "dt"), s.dt);
    }
    if (s.has(f::DeltaVelocity))
        put3(Slot::DvX, "delta_vel_x", "delta_vel_y", "delta_vel_z", s.delta_vel);
    if (s.has(f::Status)) set(col(Slot::Status, "status"), static_cast<double>(s.status));
    if (s.has(f::Count)) set(col(Slot::Count, "count"), static_cast<double>(s.count));
}

void SessionBuilder::add_row(double time_s, std::initializer_list<NamedValue> values) {
    begin_row(time_s);
    for (const auto& nv : values)
        set(column(nv.name), nv.value);
}

void SessionBuilder::add_row(double time_s, const std::vector<NamedValue>& values) {
    begin_row(time_s);
    for (const auto& nv : values)
        set(column(nv.name), nv.value);
}

void SessionBuilder::set_unit(std::string_view channel_name, std::string unit) {
    auto it = index_.find(std::string(channel_name));
    if (it != index_.end()) channels_[it->second].unit = unit;
    units_[std::string(channel_name)] = std::move(unit);
}

static double counted_rate(const std::vector<double>& t) {
    double span = 0.0;
    std::size_t steps = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        const double d = t[i] - t[i - 1];
        if (!(d >= 0) || !std::isfinite(d) || d > 1.0) continue;
        span += d;
        ++steps;
    }
    return span > 0 ? static_cast<double>(steps) / span : 0.0;
}

namespace {

// One step of a kind (a gap, a duplicate, a step back): counted, its index kept while few.
void tally(std::uint64_t& count, std::vector<std::size_t>& first, std::size_t i) {
    if (count++ < SessionBuilder::kMaxListedIndices) first.push_back(i);
}

// "<n><what><the first indices>" as a warning, when there were any.
void warn_steps(LoadReport& report, std::uint64_t n, const std::string& what,
                const std::vector<std::size_t>& first) {
    if (!n) return;
    std::ostringstream os;
    os << n << what;
    list_indices(os, first, n);
    report.warnings.push_back(os.str());
}

// check_time_base with the sensor's counter (see builder.hpp).
void check_counter(const std::vector<double>& t, const Column& c, double nominal,
                   LoadReport& report) {
    std::vector<std::size_t> gap_i, dup_i, back_i;
    std::uint64_t missing = 0, pauses = 0;
    for (std::size_t i = 1; i < c.size(); ++i) {
        const double d = c[i] - c[i - 1];
        if (d == 0) {
            tally(report.duplicates, dup_i, i);
        } else if (d < 0) {
            tally(report.non_monotonic, back_i, i);
        } else if (d > 1) {
            tally(report.gaps, gap_i, i);
            missing += static_cast<std::uint64_t>(d - 1);
        }
        if (nominal > 0 && t[i] - t[i - 1] > 1.5 * nominal) ++pauses;
    }
    report.missing_samples = missing;
    warn_steps(report, report.gaps,
               " gap(s) in the sensor's own sample count (" + std::to_string(missing) +
                   " sample(s) missing) before sample(s) ",
               gap_i);
    warn_steps(report, report.duplicates, " repeated sample count(s) at sample(s) ", dup_i);
    warn_steps(report, report.non_monotonic, " step(s) back in the sample count at sample(s) ",
               back_i);
    if (pauses > report.gaps) {
        std::ostringstream os;
        os << "the receive times pause longer than 1.5 periods " << pauses
           << " time(s), the sensor's count " << report.gaps
           << " time(s): the other pauses are the host receiving in bursts, not lost samples";
        report.warnings.push_back(os.str());
    }
}

}  // namespace

double check_time_base(const std::vector<double>& t, double given_hz, LoadReport& report,
                       const Column* counts) {
    const std::size_t n = t.size();
    double rate = given_hz > 0 ? given_hz : 0.0;
    if (rate <= 0 && n >= 2) {
        std::vector<double> dts;
        dts.reserve(n - 1);
        for (std::size_t i = 1; i < n; ++i) {
            const double d = t[i] - t[i - 1];
            if (d > 0 && std::isfinite(d)) dts.push_back(d);
        }
        if (!dts.empty()) {
            auto mid = dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2);
            std::nth_element(dts.begin(), mid, dts.end());
            if (*mid > 0) rate = 1.0 / *mid;
        }
        // Samples that arrive in bursts (a USB serial adapter hands over several lines per
        // read, all with one receive time) make many steps zero, and the positive steps are
        // then the burst intervals, not the sample period: count samples over the span instead,
        // leaving out pauses longer than a second (regression: a 200 Hz stream whose host read
        // two lines at a time came out at 187 Hz).
        const std::size_t zero = (n - 1) - dts.size();
        if (zero * 20 >= n - 1) {
            if (const double counted = counted_rate(t); counted > 0) {
                rate = counted;
                std::ostringstream os;
                os << zero << " of " << (n - 1)
                   << " time steps are zero (samples received in bursts): the rate is counted "
                      "over the span ("
                   << rate << " Hz)";
                report.warnings.push_back(os.str());
            }
        }
    }
    report.gaps = report.duplicates = report.non_monotonic = 0;
    std::vector<std::size_t> gap_i, dup_i, back_i;
    const double nominal = rate > 0 ? 1.0 / rate : 0.0;
    if (counts && counts->size() == n && n >= 2) {
        check_counter(t, *counts, nominal, report);
        // The sensor's rate: its counts over the span (lost samples included), not the rate
        // at which lines happened to arrive.
        const double span = t.back() - t.front(), counted = counts->back() - counts->front();
        if (given_hz <= 0 && span > 0 && counted > 0) rate = counted / span;
        return rate;
    }
    // The arrival floor needs every time, monotonic (a receive clock), and windows to fill.
    bool steady = n >= 2 * detail::kFloorWindow;
    for (std::size_t i = 0; steady && i < n; ++i)
        steady = std::isfinite(t[i]) && (i == 0 || t[i] >= t[i - 1]);
    if (!steady) {
        // Short, with holes or steps back: the plain steps.
        for (std::size_t i = 1; i < n; ++i) {
            const double d = t[i] - t[i - 1];
            if (d == 0)
                tally(report.duplicates, dup_i, i);
            else if (d < 0)
                tally(report.non_monotonic, back_i, i);
            else if (nominal > 0 && d > 1.5 * nominal)
                tally(report.gaps, gap_i, i);
        }
        std::ostringstream gap_what;
        gap_what << " gap(s) longer than 1.5 nominal periods (" << nominal
                 << " s) before sample(s) ";
        warn_steps(report, report.gaps, gap_what.str(), gap_i);
        warn_steps(report, report.duplicates, " duplicate timestamp(s) (dt == 0) at sample(s) ",
                   dup_i);
        warn_steps(report, report.non_monotonic,
                   " non-monotonic timestamp(s) (dt < 0) at sample(s) ", back_i);
        return rate;
    }
    // Gaps and repeats from the arrival floor (time_floor.hpp): a pause that later samples make
    // up for is a receive burst, not a lost sample.
    // Not given: start from the samples over the span (a paced sender's steps alternate, say
    // 4.2 and 6.3 ms for 5 ms, and their median is no period); the floor refines it.
    const double start = given_hz > 0 ? rate : counted_rate(t);
    const detail::FloorSteps f = detail::floor_steps(t, start > 0 ? start : rate, given_hz <= 0);
    if (f.rate > 0) rate = f.rate;
    for (std::size_t i : f.gap_at)
        tally(report.gaps, gap_i, i);
    report.duplicates = f.extra;
    for (std::size_t k = 0; k < f.extra_at.size() && k < SessionBuilder::kMaxListedIndices; ++k)
        dup_i.push_back(f.extra_at[k]);
    std::ostringstream gap_what;
    gap_what << " gap(s) (" << f.missing << " sample(s) missing at " << rate
             << " Hz: the arrival floor steps by whole periods) before sample(s) ";
    warn_steps(report, report.gaps, gap_what.str(), gap_i);
    warn_steps(report, report.duplicates,
               " repeated sample(s) (the arrival floor steps back a period) at sample(s) ", dup_i);
    if (f.pauses > report.gaps) {
        std::ostringstream os;
        os << "the times pause longer than 1.5 periods " << f.pauses << " time(s), " << report.gaps
           << " of them lost samples: the others are the host receiving in bursts (the "
              "samples after them make up for them)";
        report.warnings.push_back(os.str());
    }
    report.missing_samples = f.missing;
    return rate;
}

Session SessionBuilder::finish(LoadReport report) {
    Session s;
    if (spilled_rows_ > 0) {
        spill_rows();
        map_spilled();
    }
    if (made_time_base_ && given_rate_hz_ > 0) {
        report.gaps = report.duplicates = report.non_monotonic = 0;
        s.rate_hz = given_rate_hz_;
    } else {
        s.rate_hz = check_time_base(time_, given_rate_hz_, report, sensor_counts());
    }
    if (!time_.empty()) {
        const double t0 = time_.front();
        for (auto& v : time_)
            v -= t0;
    }
    s.time_s = std::move(time_);
    s.channels = std::move(channels_);
    s.report = std::move(report);
    time_.clear();
    channels_.clear();
    index_.clear();
    slots_.fill(kNoColumn);
    given_rate_hz_ = 0.0;
    made_time_base_ = false;
    reserve_ = 0;
    spilled_rows_ = 0;
    spill_.clear();
    return s;
}

const Column* SessionBuilder::sensor_counts() const noexcept {
    auto it = index_.find("count");
    if (it == index_.end()) return nullptr;
    const auto& v = channels_[it->second].values;
    if (v.size() != time_.size() || v.size() < 2 ||
        !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
        return nullptr;
    return &v;
}

double SessionBuilder::counted_rate_hz() const noexcept {
    if (const auto* c = sensor_counts()) {
        const double span = time_.back() - time_.front(), counted = c->back() - c->front();
        if (span > 0 && counted > 0) return counted / span;
    }
    return counted_rate(time_);
}

}  // namespace imuwb::session
