#pragma once
// Every rosbag::Bag of the process, made, opened, closed and destroyed under one lock.
//
// Debian's rosbag_storage gives each Bag a pluginlib ClassLoader for its encryptor: the
// constructor makes the loader, open() creates the encryptor plugin, the destructor unloads the
// plugin library. class_loader keeps process-wide tables and is not safe for two threads at once:
// a batch that opened two bags on two threads lost one ("MultiLibraryClassLoader: Could not create
// object of class type rosbag::NoEncryptor as no factory exists for it"). Reading and writing in
// between touch only the bag's own file and encryptor, so they need no lock, and bags on other
// threads still read in parallel.
#include <memory>
#include <string>

#include <rosbag/bag.h>

namespace imuwb::bag1::detail {

class BagHandle {
  public:
    // Opens `file` in `mode`; throws what rosbag::Bag::open throws (rosbag::BagException).
    BagHandle(const std::string& file, rosbag::bagmode::BagMode mode);
    ~BagHandle();  // closes and destroys the bag under the lock
    BagHandle(const BagHandle&) = delete;
    BagHandle& operator=(const BagHandle&) = delete;

    rosbag::Bag& bag() noexcept { return *bag_; }
    // Closes now, under the lock (a writer's close() writes the index; its errors throw here).
    void close();

  private:
    std::unique_ptr<rosbag::Bag> bag_;
};

}  // namespace imuwb::bag1::detail
