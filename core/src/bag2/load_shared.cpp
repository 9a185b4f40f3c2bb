// What the ROS 2 loaders share (load_shared.hpp).
#include "load_shared.hpp"

#include <algorithm>
#include <fstream>

namespace imuwb::bag2::detail {

bool read_bytes(const std::filesystem::path& p, std::string& out, std::size_t limit) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(p, ec);
    if (ec) return false;
    std::ifstream in(p, std::ios::binary);
    if (!in) return false;
    out.resize(static_cast<std::size_t>(std::min<std::uintmax_t>(size, limit)));
    in.read(out.data(), static_cast<std::streamsize>(out.size()));
    out.resize(static_cast<std::size_t>(in.gcount()));
    return !in.bad();
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::string describe(const TopicInfo& t) {
    return t.name + " (" + (t.type.empty() ? "no type" : t.type) + ", " +
           std::to_string(t.message_count) + " messages" + (t.note.empty() ? "" : ": " + t.note) +
           ")";
}

const TopicInfo* choose_topic(const TopicList& list, const std::string& wanted,
                              const std::string& file, std::string& error) {
    if (!wanted.empty()) {
        for (const auto& t : list.topics)
            if (t.name == wanted || t.name == "/" + wanted) return &t;
        error = file + ": no topic named \"" + wanted + "\"; topics:";
        for (const auto& t : list.topics)
            error += "\n  " + describe(t);
        return nullptr;
    }
    std::vector<const TopicInfo*> cand;
    for (const auto& t : list.topics)
        if (t.candidate) cand.push_back(&t);
    if (cand.size() == 1) return cand.front();
    if (cand.empty()) {
        error = file + ": no topic holds IMU data this loader can decode; topics:";
        for (const auto& t : list.topics)
            error += "\n  " + describe(t);
        if (list.topics.empty()) error += " none";
    } else {
        error = file + ": several topics hold IMU data; choose one (topic option):";
        for (const auto* t : cand)
            error += "\n  " + describe(*t);
    }
    return nullptr;
}

void describe_candidate(const Converted& c, TopicInfo& t) {
    t.candidate = detail::is_imu_sample(c);
    if (t.candidate)
        t.note = "decodes as " + c.layout;
    else
        t.note = c.error.empty() ? "no IMU quantity" : c.error;
}

LoadResult fail(Status s, std::string e) {
    LoadResult r;
    r.status = s;
    r.error = std::move(e);
    return r;
}

}  // namespace imuwb::bag2::detail
