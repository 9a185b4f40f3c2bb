#pragma once
// SessionBuilder: turns a stream of timed samples into Session columns with the standard channel
// names of session.hpp, and checks the time base when done.
//
//   SessionBuilder b;
//   b.add(t_s, sample);                        // decoded VectorNav samples, or
//   b.add_row(t_s, {{"gyro_x", 0.1}, ...});    // loaders that have named values only
//   Session s = b.finish(report);              // nominal rate + gaps/duplicates/non-monotonic
//
// Channels (created on first use, NaN for earlier and missing samples):
//   gyro_x..z rad/s, accel_x..z m/s^2, mag_x..z T, yaw/pitch/roll rad, temperature degC,
//   pressure Pa; from add(): also lin_accel_x..z m/s^2, quat_w/x/y/z (a quaternion the unit
//   sent, not one computed from yaw/pitch/roll), delta_theta_x..z rad,
//   delta_vel_x..z m/s, dt s, status, count (Quantity::Other) when the sample carries them.
// Columns are double unless store_samples_as(Column::Storage::F32) was called: then what add()
// sets is float32 (for the VectorNav loaders: an ASCII field has at most 7 significant digits, a
// binary packet's floats are float32), except dt, status and count (a 32-bit counter does not fit
// a float). add_row() and add_column() channels are always double (column.hpp).
// add_row() names outside the standard set become Quantity::Other columns with the unit given by
// set_unit() (or "").
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "imuwb/protocol/sample.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::session {

// The Quantity of a standard channel name (Other for anything else).
Quantity quantity_of(std::string_view channel_name) noexcept;

struct NamedValue {
    std::string_view name;
    double value = 0.0;
};

class SessionBuilder {
  public:
    SessionBuilder() = default;

    // Capacity hint for all columns.
    void reserve(std::size_t samples);
    // How add() stores the measurements it creates columns for (before the first add()).
    void store_samples_as(Column::Storage s) noexcept { sample_storage_ = s; }

    // One decoded sample at `time_s` (any origin; finish() shifts to the first sample).
    void add(double time_s, const protocol::Sample& sample);
    // One row of named values; unknown names become Quantity::Other columns.
    void add_row(double time_s, std::initializer_list<NamedValue> values);
    void add_row(double time_s, const std::vector<NamedValue>& values);
    // Unit of a non-standard column created by add_row (before or after its first use).
    void set_unit(std::string_view channel_name, std::string unit);

    std::size_t size() const noexcept { return time_.size(); }

    // Column-wise building, for loaders that hold whole columns: the times of every row (only
    // on an empty builder), then whole channels of size() values each, moved in (a name given
    // twice keeps the last). Throws std::logic_error on a size mismatch.
    void set_times(std::vector<double>&& time_s);
    void add_column(std::string_view name, std::vector<double>&& values);

    // Appends the rows of `other` after these (channels matched by name; a channel one side
    // lacks is NaN on that side's rows). `other` is empty afterwards. For loaders that decode
    // parts of a file in parallel and put them back together in file order.
    void append(SessionBuilder&& other);

    // Spilling, for sessions too large for memory (issue 15: a day at 800 Hz is 3 GB of
    // columns): once the columns held exceed `bytes`, every append() writes the rows so far to
    // one unnamed file per channel in `dir` (O_TMPFILE: nothing is left behind) and keeps only
    // what follows; finish() maps the files, and the session's columns read from the mappings
    // (Column::mapped). 0: never (the default). Throws std::runtime_error naming the folder when
    // a file cannot be made or written.
    void spill_above(std::size_t bytes, std::filesystem::path dir);
    // Rows written to the spill files so far.
    std::size_t spilled_rows() const noexcept { return spilled_rows_; }

    // Fixes the nominal rate instead of measuring it (e.g. an assumed 40 Hz).
    void set_nominal_rate(double hz) noexcept { given_rate_hz_ = hz; }
    // The times were made here from a rate (no time in the source): the rate is `hz` and there
    // are no gaps or repeats to look for (the arrival-floor check is skipped: on 1e7 samples it
    // took 120 MB and a tenth of the load).
    void set_made_time_base(double hz) noexcept {
        given_rate_hz_ = hz;
        made_time_base_ = true;
    }
    // Samples per second over the span of the times so far: the sensor's counts over it when
    // every sample has one (lost samples included), else the samples, leaving out pauses
    // longer than a second (0 with fewer than two samples).
    double counted_rate_hz() const noexcept;

    // Moves the columns into a Session: time_s starts at 0 (first sample), rate_hz is the given
    // rate or 1 / median(dt > 0); counts gaps (dt > 1.5 nominal), duplicates (dt == 0) and
    // non-monotonic steps (dt < 0) into `report`, with a warning listing the first few sample
    // indices of each kind. The builder is empty afterwards.
    Session finish(LoadReport report = {});

    // How many offending indices each warning lists.
    static constexpr std::size_t kMaxListedIndices = 5;

  private:
    // The channel of that name, created when new (filled with NaN for the rows so far unless
    // `fill` is false: then it is left empty for add_column()), stored as `storage`.
    std::size_t column(std::string_view name, bool fill = true,
                       Column::Storage storage = Column::Storage::F64);
    // The "count" channel (the sensor's ",T" counter) when every row has one, else nullptr.
    const Column* sensor_counts() const noexcept;
    void set(std::size_t col, double v);
    void begin_row(double time_s);
    // Rows of the channels held in memory (the rest are in the spill files).
    std::size_t memory_rows() const noexcept { return time_.size() - spilled_rows_; }
    std::size_t memory_bytes() const noexcept;
    // Writes every channel's rows held in memory to its spill file and clears them.
    void spill_rows();
    // A new channel's spill file, with NaN for the rows already spilled.
    void open_spill(std::size_t col);
    // The session's columns from the spill files (after the last spill_rows()).
    void map_spilled();

    enum class Slot : int {
        GyroX,
        GyroY,
        GyroZ,
        AccelX,
        AccelY,
        AccelZ,
        MagX,
        MagY,
        MagZ,
        Yaw,
        Pitch,
        Roll,
        LinX,
        LinY,
        LinZ,
        DthX,
        DthY,
        DthZ,
        DvX,
        DvY,
        DvZ,
        QW,
        QX,
        QY,
        QZ,
        Temp,
        Pres,
        Dt,
        Status,
        Count,
        N_
    };
    static constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);
    std::array<std::size_t, static_cast<std::size_t>(Slot::N_)> slots_ = make_slots();
    static constexpr std::array<std::size_t, static_cast<std::size_t>(Slot::N_)> make_slots() {
        std::array<std::size_t, static_cast<std::size_t>(Slot::N_)> a{};
        for (auto& v : a)
            v = kNoColumn;
        return a;
    }

    std::vector<double> time_;
    std::vector<Channel> channels_;
    std::unordered_map<std::string, std::size_t> index_;
    std::unordered_map<std::string, std::string> units_;
    std::size_t reserve_ = 0;
    double given_rate_hz_ = 0.0;
    bool made_time_base_ = false;
    Column::Storage sample_storage_ = Column::Storage::F64;
    // Spilling (spill_above).
    struct SpillFile {
        int fd = -1;
        SpillFile() = default;
        explicit SpillFile(int f) : fd(f) {}
        SpillFile(SpillFile&& o) noexcept : fd(o.fd) { o.fd = -1; }
        SpillFile& operator=(SpillFile&& o) noexcept;
        SpillFile(const SpillFile&) = delete;
        SpillFile& operator=(const SpillFile&) = delete;
        ~SpillFile();
    };
    std::size_t spill_bytes_ = 0;
    std::filesystem::path spill_dir_;
    std::size_t spilled_rows_ = 0;
    std::vector<SpillFile> spill_;  // per channel while spilling
};

// The checks finish() runs, usable on any time column (seconds). Fills rate (if `given_hz` <= 0,
// 1 / median positive dt, or counted over the span for burst reads, then refined by the samples
// found missing; 0 when there is none), gaps, missing_samples, duplicates, non_monotonic and
// warnings. Without a counter, gaps and repeats come from the arrival floor
// (session/time_floor.hpp): a pause that the following samples make up for is a receive burst.
// With `counts` (the sensor's own sample counter, register 30's SerialCount, one per sample),
// gaps, duplicates and steps back are the counter's: a host's receive bursts are no gaps, and
// the samples missing are counted exactly; the pauses in the receive times are said apart; the
// rate (when not given) is the counts over the time span.
// The arrival floor looks for no step this close (in samples) to either end of the record.
inline constexpr std::size_t kArrivalFloorEdge = 8;
double check_time_base(const std::vector<double>& time_s, double given_hz, LoadReport& report,
                       const Column* counts = nullptr);

}  // namespace imuwb::session
