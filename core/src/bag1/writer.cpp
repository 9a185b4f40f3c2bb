// write_bag: a Session to a ROS 1 bag with sensor_msgs/Imu + sensor_msgs/MagneticField.
#include "imuwb/bag1/writer.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include "bag_handle.hpp"
#include "imuwb/protocol/sample.hpp"
#include "sensor_defs.hpp"

#include "raw_message.hpp"

#include <rosbag/bag.h>

namespace imuwb::bag1 {

namespace {

using detail::RawMessage;

// ROS 1 wire format: little-endian, no padding.
class Out {
  public:
    explicit Out(std::vector<std::uint8_t>& b) : b_(b) { b_.clear(); }
    template <typename T>
    void put(T v) {
        const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
        b_.insert(b_.end(), p, p + sizeof(T));
    }
    void str(const std::string& s) {
        put(static_cast<std::uint32_t>(s.size()));
        b_.insert(b_.end(), s.begin(), s.end());
    }
    void header(std::uint32_t seq, std::int64_t stamp_ns, const std::string& frame) {
        put(seq);
        put(static_cast<std::uint32_t>(stamp_ns / 1000000000));
        put(static_cast<std::uint32_t>(stamp_ns % 1000000000));
        str(frame);
    }
    void vec(const Eigen::Vector3d& v) {
        put(v.x());
        put(v.y());
        put(v.z());
    }
    void covariance(double first) {
        put(first);
        for (int k = 1; k < 9; ++k)
            put(0.0);
    }

  private:
    std::vector<std::uint8_t>& b_;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kDefaultStartNs = 1000000000ll * 1000000000ll;  // 1e9 s

struct Columns {
    const session::Column* c[3] = {nullptr, nullptr, nullptr};
    bool any() const { return c[0] || c[1] || c[2]; }
    double at(int k, std::size_t i) const {
        const auto* v = c[k];
        return v && i < v->size() ? (*v)[i] : kNaN;
    }
};

Columns columns(const session::Session& s, const char* a, const char* b, const char* c) {
    Columns out;
    const char* names[3] = {a, b, c};
    for (int k = 0; k < 3; ++k)
        if (const auto* ch = s.find(names[k])) out.c[k] = &ch->values;
    return out;
}

std::int64_t start_ns(const session::Session& s, const WriteOptions& o) {
    if (std::isfinite(o.start_time_unix_s)) return std::llround(o.start_time_unix_s * 1e9);
    const auto it = s.metadata.find("start_time_ns");
    if (it != s.metadata.end() && it->is_number_integer()) return it->get<std::int64_t>();
    return kDefaultStartNs;
}

ros::Time to_ros(std::int64_t ns) {
    ros::Time t;
    t.fromNSec(static_cast<std::uint64_t>(ns));
    return t;
}

}  // namespace

WriteResult write_bag(const session::Session& s, const std::filesystem::path& path,
                      const WriteOptions& o, const ProgressFn& progress) {
    WriteResult r;
    const std::string file = path.string();
    if (s.time_s.empty()) {
        r.status = Status::Error;
        r.error = file + ": the session has no samples to write";
        return r;
    }
    const std::int64_t base = start_ns(s, o);
    const Columns gyro = columns(s, "gyro_x", "gyro_y", "gyro_z");
    const Columns accel = columns(s, "accel_x", "accel_y", "accel_z");
    const Columns mag = columns(s, "mag_x", "mag_y", "mag_z");
    const Columns ypr = columns(s, "yaw", "pitch", "roll");
    try {
        detail::BagHandle handle(file, rosbag::bagmode::Write);
        rosbag::Bag& bag = handle.bag();
        switch (o.compression) {
            case Compression::None:
                bag.setCompression(rosbag::compression::Uncompressed);
                break;
            case Compression::Bz2:
                bag.setCompression(rosbag::compression::BZ2);
                break;
            case Compression::Lz4:
                bag.setCompression(rosbag::compression::LZ4);
                break;
        }
        RawMessage imu{&detail::kImu, {}};
        RawMessage mf{&detail::kMagneticField, {}};
        const double gyro_cov = gyro.any() ? 0.0 : -1.0;
        const double accel_cov = accel.any() ? 0.0 : -1.0;
        for (std::size_t i = 0; i < s.time_s.size(); ++i) {
            const double t = s.time_s[i];
            if (!std::isfinite(t))
                throw std::runtime_error("time of sample " + std::to_string(i) + " is not finite");
            const std::int64_t ns = base + std::llround(t * 1e9);
            if (ns < 1 || ns / 1000000000 > 0xffffffffll)
                throw std::runtime_error("time of sample " + std::to_string(i) +
                                         " is outside the range of ROS time");
            const ros::Time stamp = to_ros(ns);
            Out w(imu.bytes);
            w.header(static_cast<std::uint32_t>(i), ns, o.frame_id);
            const Eigen::Vector3d e(ypr.at(0, i), ypr.at(1, i), ypr.at(2, i));
            if (e.allFinite()) {
                const Eigen::Quaterniond q = protocol::quat_from_ypr(e);
                w.put(q.x());
                w.put(q.y());
                w.put(q.z());
                w.put(q.w());
                w.covariance(0.0);
            } else {
                for (int k = 0; k < 4; ++k)
                    w.put(0.0);
                w.covariance(-1.0);
            }
            w.vec({gyro.at(0, i), gyro.at(1, i), gyro.at(2, i)});
            w.covariance(gyro_cov);
            w.vec({accel.at(0, i), accel.at(1, i), accel.at(2, i)});
            w.covariance(accel_cov);
            bag.write(o.imu_topic, stamp, imu);
            ++r.imu_messages;
            const Eigen::Vector3d b(mag.at(0, i), mag.at(1, i), mag.at(2, i));
            if (mag.any() && b.allFinite()) {
                Out m(mf.bytes);
                m.header(static_cast<std::uint32_t>(r.mag_messages), ns, o.frame_id);
                m.vec(b);
                m.covariance(0.0);
                bag.write(o.mag_topic, stamp, mf);
                ++r.mag_messages;
            }
            if (i % 1024 == 0 &&
                !report_progress(progress,
                                 static_cast<double>(i) / static_cast<double>(s.time_s.size()))) {
                handle.close();
                std::filesystem::remove(path);
                r = WriteResult{};
                r.status = Status::Cancelled;
                r.error = "cancelled";
                return r;
            }
        }
        handle.close();
    } catch (const std::exception& e) {
        r.status = Status::Error;
        r.error = file + ": cannot write the bag: " + e.what();
    }
    report_progress(progress, 1.0);
    return r;
}

}  // namespace imuwb::bag1
