#include "message_schema/message_schema.h"

#include <google/protobuf/descriptor.pb.h>

#include <pushflow/image.h>

#include <set>

namespace pushflow::message_schema {
namespace {

void add_file(const google::protobuf::FileDescriptor& file, std::set<std::string>* added,
              google::protobuf::FileDescriptorSet* set) {
  if (!added->insert(file.name()).second) return;
  for (int i = 0; i < file.dependency_count(); ++i) add_file(*file.dependency(i), added, set);
  file.CopyTo(set->add_file());
}

}  // namespace

std::string file_descriptor_set(const google::protobuf::Descriptor& message) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> added;
  add_file(*message.file(), &added, &set);
  return set.SerializeAsString();
}

const google::protobuf::Descriptor* recorded_message(const std::string& port_type_name) {
  if (port_type_name == PortTraits<ImageFrame>::name()) return msg::Image::descriptor();
  if (port_type_name == PortTraits<RoiFrame>::name()) return msg::RoiFrame::descriptor();
  return google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(port_type_name);
}

}  // namespace pushflow::message_schema
