// read_bag: one IMU topic of a ROS 1 bag into a Session (bag1/reader.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include <rosbag/view.h>

#include "bag_handle.hpp"
#include "clock.hpp"
#include "imuwb/session/builder.hpp"
#include "inspect.hpp"
#include "mapping.hpp"
#include "recover.hpp"

namespace imuwb::bag1 {

namespace {

using detail::Extracted;
using detail::MessageMapper;
using detail::TopicPlan;

constexpr std::size_t kMaxListedBad = 5;  // bad messages named one by one in warnings

struct TopicData {
    std::vector<Extracted> samples;
    std::vector<std::int64_t> bag_ns;
    std::vector<std::int64_t> header_ns;  // empty when some message had no stamp
    std::vector<std::string> extra_names;
    std::uint64_t total = 0, bad = 0, raw_bad = 0;
    std::vector<std::string> warnings;
};

struct Cancelled {};

// Reads every message of `topic`, decoding each with the mapper of its connection's type.
TopicData read_topic(rosbag::Bag& bag, const std::string& topic, double p0, double p1,
                     std::uint64_t expected, const ProgressFn& progress) {
    TopicData d;
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    std::map<std::string, std::unique_ptr<MessageMapper>> mappers;  // by md5sum
    std::vector<std::uint8_t> bytes;
    bool all_stamped = true;
    const MessageMapper* first_mapper = nullptr;
    for (const rosbag::MessageInstance& m : view) {
        ++d.total;
        if (d.total % 256 == 0 && expected > 0 &&
            !report_progress(progress, p0 + (p1 - p0) * static_cast<double>(d.total) /
                                                static_cast<double>(expected)))
            throw Cancelled{};
        auto& mapper = mappers[m.getDataType() + "/" + m.getMD5Sum()];
        if (!mapper) {
            SchemaResult sr = parse_definition(m.getDataType(), m.getMessageDefinition());
            mapper = std::make_unique<MessageMapper>(sr.schema);
            if (!sr.schema)
                d.warnings.push_back("topic " + topic + ": definition of " + m.getDataType() +
                                     " does not parse (" + sr.error + ")");
            if (!first_mapper) first_mapper = mapper.get();
        }
        detail::message_bytes(m, bytes);
        Extracted e;
        std::string err;
        const bool ok = mapper->extract(bytes, e, &err);
        if (e.raw_failed && !e.from_raw) {
            if (++d.raw_bad <= kMaxListedBad)
                d.warnings.push_back("topic " + topic + " message " + std::to_string(d.total - 1) +
                                     ": raw line rejected (" + e.raw_error +
                                     "), derived fields used");
        }
        if (!ok || e.sample.fields == 0) {
            if (++d.bad <= kMaxListedBad)
                d.warnings.push_back("topic " + topic + " message " + std::to_string(d.total - 1) +
                                     " (bag time " + std::to_string(m.getTime().toSec()) +
                                     "): " + (ok ? "no IMU values in it" : err));
            continue;
        }
        if (mapper.get() != first_mapper) e.extras.clear();  // extras follow the first type only
        all_stamped = all_stamped && e.has_stamp;
        d.bag_ns.push_back(static_cast<std::int64_t>(m.getTime().toNSec()));
        d.header_ns.push_back(e.stamp_ns);
        d.samples.push_back(std::move(e));
    }
    if (!all_stamped) d.header_ns.clear();
    if (first_mapper) d.extra_names = first_mapper->extra_names();
    if (d.bad > kMaxListedBad)
        d.warnings.push_back("topic " + topic + ": " + std::to_string(d.bad) +
                             " messages could not be decoded in all");
    if (d.raw_bad > kMaxListedBad)
        d.warnings.push_back("topic " + topic + ": " + std::to_string(d.raw_bad) +
                             " raw lines rejected in all");
    return d;
}

detail::ClockRequest to_request(BagClock c) {
    switch (c) {
        case BagClock::HeaderStamp:
            return detail::ClockRequest::Header;
        case BagClock::BagTime:
            return detail::ClockRequest::Bag;
        case BagClock::Auto:
            break;
    }
    return detail::ClockRequest::Auto;
}

// Median |B| of the derived (not raw-line) magnetic values.
double median_derived_field(const std::vector<Extracted>& samples) {
    std::vector<double> n;
    for (const auto& e : samples)
        if (e.mag_derived && e.sample.has(protocol::field::Mag) && e.sample.mag_T.allFinite())
            n.push_back(e.sample.mag_T.norm());
    if (n.empty()) return 0.0;
    auto mid = n.begin() + static_cast<std::ptrdiff_t>(n.size() / 2);
    std::nth_element(n.begin(), mid, n.end());
    return *mid;
}

// Copies each magnetic sample onto the nearest main sample within half a period.
void merge_mag(TopicData& main, const std::vector<std::int64_t>& main_t, const TopicData& mag,
               const std::vector<std::int64_t>& mag_t, const std::string& mag_topic,
               std::vector<std::string>& warnings) {
    const double period = detail::clock_stats(main_t).median_dt_s;
    const auto tol = static_cast<std::int64_t>(0.5 * period * 1e9);
    std::uint64_t matched = 0;
    std::vector<bool> taken(main_t.size(), false);
    for (std::size_t j = 0; j < mag.samples.size(); ++j) {
        if (!mag.samples[j].sample.has(protocol::field::Mag)) continue;
        const auto it = std::lower_bound(main_t.begin(), main_t.end(), mag_t[j]);
        std::size_t best = main_t.size();
        std::int64_t best_d = std::numeric_limits<std::int64_t>::max();
        for (auto c : {it, it == main_t.begin() ? it : it - 1}) {
            if (c == main_t.end()) continue;
            const std::int64_t dd = std::llabs(*c - mag_t[j]);
            if (dd < best_d) {
                best_d = dd;
                best = static_cast<std::size_t>(c - main_t.begin());
            }
        }
        if (best == main_t.size() || best_d > tol || taken[best]) continue;
        taken[best] = true;
        auto& s = main.samples[best];
        s.sample.mag_T = mag.samples[j].sample.mag_T;
        s.sample.fields |= protocol::field::Mag;
        s.mag_derived = true;
        ++matched;
    }
    const auto with_mag = static_cast<std::uint64_t>(
        std::count_if(mag.samples.begin(), mag.samples.end(),
                      [](const Extracted& e) { return e.sample.has(protocol::field::Mag); }));
    if (matched < with_mag)
        warnings.push_back("topic " + mag_topic + ": " + std::to_string(with_mag - matched) +
                           " of " + std::to_string(with_mag) +
                           " magnetic messages had no IMU message within half a period and are "
                           "not in the session");
}

void push_sample(std::vector<session::NamedValue>& row, const Extracted& e) {
    const auto& s = e.sample;
    using namespace protocol::field;
    if (s.has(Gyro)) {
        row.push_back({"gyro_x", s.gyro.x()});
        row.push_back({"gyro_y", s.gyro.y()});
        row.push_back({"gyro_z", s.gyro.z()});
    }
    if (s.has(Accel)) {
        row.push_back({"accel_x", s.accel.x()});
        row.push_back({"accel_y", s.accel.y()});
        row.push_back({"accel_z", s.accel.z()});
    }
    if (s.has(Mag)) {
        row.push_back({"mag_x", s.mag_T.x()});
        row.push_back({"mag_y", s.mag_T.y()});
        row.push_back({"mag_z", s.mag_T.z()});
    }
    if (s.has(Ypr)) {
        row.push_back({"yaw", s.ypr_rad.x()});
        row.push_back({"pitch", s.ypr_rad.y()});
        row.push_back({"roll", s.ypr_rad.z()});
    }
    if (s.has(Quaternion) && !s.has(QuaternionDerived) && e.from_raw) {  // sent, not computed
        row.push_back({"quat_w", s.quat.w()});
        row.push_back({"quat_x", s.quat.x()});
        row.push_back({"quat_y", s.quat.y()});
        row.push_back({"quat_z", s.quat.z()});
    }
    if (s.has(Temperature)) row.push_back({"temperature", s.temperature_C});
    if (s.has(Pressure)) row.push_back({"pressure", s.pressure_Pa});
}

ReadResult fail(const std::string& msg) {
    ReadResult r;
    r.status = Status::Error;
    r.error = msg;
    return r;
}

ReadResult read_checked(const std::filesystem::path& path, const detail::BagScan& scan,
                        const ReadOptions& options, const ProgressFn& progress) {
    const std::string file = path.string();
    detail::BagHandle handle(file, rosbag::bagmode::Read);
    rosbag::Bag& bag = handle.bag();
    std::vector<TopicPlan> plans = detail::inspect_topics(scan, bag);
    const auto find = [&](const std::string& t) -> const TopicPlan* {
        for (const auto& p : plans)
            if (p.info.topic == t) return &p;
        return nullptr;
    };

    const TopicPlan* main = nullptr;
    if (!options.topic.empty()) {
        main = find(options.topic);
        if (!main)
            return fail(file + ": no topic \"" + options.topic +
                        "\"; topics in the bag:" + detail::describe_topics(plans, false));
        if (!main->info.candidate && !main->info.magnetic)
            return fail(file + ": topic " + main->info.topic + " (" + main->info.type +
                        ") holds no IMU data: " + main->info.detail);
    } else {
        std::vector<const TopicPlan*> cands, mags;
        for (const auto& p : plans) {
            if (p.info.candidate) cands.push_back(&p);
            if (p.info.magnetic) mags.push_back(&p);
        }
        if (cands.size() == 1)
            main = cands.front();
        else if (cands.empty() && mags.size() == 1)
            main = mags.front();
        else if (cands.empty())
            return fail(file + ": no IMU-like topic; topics in the bag:" +
                        detail::describe_topics(plans, false));
        else
            return fail(file + ": " + std::to_string(cands.size()) +
                        " IMU-like topics, choose one:" + detail::describe_topics(plans, true));
    }

    const TopicPlan* mag = nullptr;
    if (options.mag_topic == "-") {
    } else if (!options.mag_topic.empty()) {
        mag = find(options.mag_topic);
        if (!mag) return fail(file + ": no magnetic topic \"" + options.mag_topic + "\"");
    } else if (!main->info.magnetic) {
        std::vector<const TopicPlan*> mags;
        for (const auto& p : plans)
            if (p.info.magnetic && &p != main) mags.push_back(&p);
        if (mags.size() == 1) mag = mags.front();
    }

    const double p1 = mag ? 0.85 : 1.0;
    TopicData d = read_topic(bag, main->info.topic, 0.3, p1, main->info.count, progress);
    session::LoadReport report;
    report.loader = "ros1-bag";
    report.warnings = d.warnings;
    report.lines_total = d.total;
    report.lines_good = d.samples.size();
    report.lines_bad = d.bad;
    if (d.samples.empty())
        return fail(file + ": topic " + main->info.topic + " (" + main->info.type + ", " +
                    std::to_string(d.total) + " messages) gave no samples" +
                    (d.warnings.empty() ? std::string() : ": " + d.warnings.front()));

    const detail::ClockDecision clock =
        detail::choose_clock(d.header_ns, d.bag_ns, to_request(options.clock));
    const std::vector<std::int64_t>& t_ns = clock.use_header ? d.header_ns : d.bag_ns;
    report.clock = clock.use_header ? "header-stamp" : "bag-time";

    bool any_mag = std::any_of(d.samples.begin(), d.samples.end(), [](const Extracted& e) {
        return e.sample.has(protocol::field::Mag);
    });
    std::string mag_topic_used;
    if (mag && (!any_mag || !options.mag_topic.empty())) {
        TopicData m = read_topic(bag, mag->info.topic, p1, 1.0, mag->info.count, progress);
        for (auto& w : m.warnings)
            report.warnings.push_back(std::move(w));
        const bool mag_header =
            clock.use_header &&
            detail::choose_clock(m.header_ns, m.bag_ns, to_request(options.clock)).use_header;
        const bool sorted = std::is_sorted(t_ns.begin(), t_ns.end());
        if (mag_header != clock.use_header || !sorted) {
            report.warnings.push_back("topic " + mag->info.topic +
                                      ": clocks of the IMU and magnetic topics differ; "
                                      "magnetic field not merged");
        } else {
            merge_mag(d, t_ns, m, mag_header ? m.header_ns : m.bag_ns, mag->info.topic,
                      report.warnings);
            mag_topic_used = mag->info.topic;
            any_mag = true;
        }
    }

    std::string mag_unit = "tesla";
    const double med_b = median_derived_field(d.samples);
    if (med_b > kGaussThresholdT) {
        mag_unit = "gauss-converted";
        report.warnings.push_back(
            "topic " + (mag_topic_used.empty() ? main->info.topic : mag_topic_used) +
            ": magnetic field values look like Gauss, not tesla (median |B| = " +
            std::to_string(med_b) +
            "; Earth's field is 2.5e-5..6.5e-5 T): converted with 1 G = 1e-4 T");
        for (auto& e : d.samples)
            if (e.mag_derived) e.sample.mag_T *= 1e-4;
    }

    session::SessionBuilder b;
    b.reserve(d.samples.size());
    std::vector<std::string> extra_names = d.extra_names;
    std::vector<session::NamedValue> row;
    const std::int64_t t0 = t_ns.front();
    for (std::size_t i = 0; i < d.samples.size(); ++i) {
        row.clear();
        push_sample(row, d.samples[i]);
        const auto& ex = d.samples[i].extras;
        for (std::size_t k = 0; k < ex.size() && k < extra_names.size(); ++k)
            row.push_back({extra_names[k], ex[k]});
        b.add_row(static_cast<double>(t_ns[i] - t0) * 1e-9, row);
    }
    std::size_t from_raw = 0;
    for (const auto& e : d.samples)
        from_raw += e.from_raw ? 1 : 0;

    ReadResult r;
    r.session = b.finish(report);
    auto& s = r.session;
    s.source_path = file;
    s.report.clock = clock.use_header ? "header-stamp" : "bag-time";
    s.metadata["bag_version"] = scan.version;
    s.metadata["topic"] = main->info.topic;
    s.metadata["type"] = main->info.type;
    s.metadata["md5sum"] = main->info.md5sum;
    s.metadata["fields"] = main->info.detail;
    s.metadata["clock_reason"] = clock.reason;
    s.metadata["start_time_ns"] = t0;
    s.metadata["start_time_unix_s"] = static_cast<double>(t0) * 1e-9;
    s.metadata["samples_from_raw_lines"] = from_raw;
    if (any_mag) s.metadata["mag_unit"] = mag_unit;
    if (!mag_topic_used.empty()) s.metadata["mag_topic"] = mag_topic_used;
    nlohmann::json comp = nlohmann::json::object();
    for (const auto& [k, v] : scan.compression)
        comp[k] = v;
    s.metadata["chunk_compression"] = comp;
    report_progress(progress, 1.0);
    return r;
}

}  // namespace

ReadResult read_bag(const std::filesystem::path& path, const ReadOptions& options,
                    const ProgressFn& progress) {
    const ProgressFn scan_progress = [&](double f) { return report_progress(progress, 0.3 * f); };
    detail::BagScan scan = detail::scan_bag(path, scan_progress);
    std::unique_ptr<detail::Repair> repair;
    if (scan.status == Status::Error && scan.truncated) {
        // A bag that ends early: what it holds, through a repaired copy (recover.hpp).
        repair = detail::open_cut_bag(path, scan, scan_progress);
        if (!repair) {
            ReadResult r;
            r.status = scan.status;
            r.error = scan.error;
            return r;
        }
    }
    if (scan.status != Status::Ok) {
        ReadResult r;
        r.status = scan.status;
        r.error = scan.error;
        return r;
    }
    try {
        if (!repair) return read_checked(path, scan, options, progress);
        ReadResult r = read_checked(repair->repaired, scan, options, progress);
        detail::name_original(r.error, *repair, path);
        if (r.status != Status::Ok) return r;
        auto& s = r.session;
        s.source_path = path.string();
        s.report.warnings.insert(s.report.warnings.begin(), repair->warning);
        s.metadata["recovered"] = {{"messages", repair->messages},
                                   {"complete_chunks", repair->chunks},
                                   {"cut_chunk_messages", repair->partial_messages},
                                   {"end_offset", repair->end_offset},
                                   {"file_size", repair->file_size}};
        return r;
    } catch (const Cancelled&) {
        ReadResult r;
        r.status = Status::Cancelled;
        r.error = "cancelled";
        return r;
    } catch (const std::exception& e) {
        return fail(path.string() + ": " + e.what());
    } catch (...) {
        return fail(path.string() + ": unknown error while reading the bag");
    }
}

}  // namespace imuwb::bag1
