// The topic checks of the bag readers: see ros_messages.h, "Bags".

#include <ros_messages/ros_messages.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>

namespace pushflow::ros_messages {
namespace {

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string joined;
  for (const std::string& item : items) joined += (joined.empty() ? "" : separator) + item;
  return joined;
}

}  // namespace

std::map<std::string, std::string> bag_topic_types(const rosbag::Bag& bag) {
  std::map<std::string, std::string> types;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  return types;
}

Status check_bag_topic(const std::map<std::string, std::string>& types, const std::string& bag,
                       const std::string& topic, const std::string& role, const std::vector<std::string>& accepted) {
  const auto it = types.find(topic);
  if (it == types.end()) {
    std::vector<std::string> listing;
    for (const auto& [name, type] : types) listing.push_back(name + " (" + type + ")");
    return StatusBuilder() << bag << " has no topic '" << topic << "' (" << role
                           << "); its topics: " << (listing.empty() ? "none" : join(listing, ", "));
  }
  PF_CHECK(std::find(accepted.begin(), accepted.end(), it->second) != accepted.end())
      << bag << ": topic '" << topic << "' (" << role << ") is " << it->second << ", expected " << join(accepted, " or ");
  return Status::Ok();
}

}  // namespace pushflow::ros_messages
