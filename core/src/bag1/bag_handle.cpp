// Every rosbag::Bag under one lock while it is made, opened, closed and destroyed (bag_handle.hpp).
#include "bag_handle.hpp"

#include <mutex>

namespace imuwb::bag1::detail {
namespace {

std::mutex& plugin_mutex() {
    static std::mutex m;
    return m;
}

}  // namespace

BagHandle::BagHandle(const std::string& file, rosbag::bagmode::BagMode mode) {
    const std::lock_guard<std::mutex> lock(plugin_mutex());
    auto bag = std::make_unique<rosbag::Bag>();
    bag->open(file, mode);  // a throw destroys `bag` here, still under the lock
    bag_ = std::move(bag);
}

void BagHandle::close() {
    const std::lock_guard<std::mutex> lock(plugin_mutex());
    if (bag_) bag_->close();
}

BagHandle::~BagHandle() {
    const std::lock_guard<std::mutex> lock(plugin_mutex());
    bag_.reset();
}

}  // namespace imuwb::bag1::detail
