#include "message_schema/message_schema.h"

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <gtest/gtest.h>

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

namespace pushflow::message_schema {
namespace {

// A reader with nothing but the schema: a fresh pool built from the set decodes what the port's codec wrote.
TEST(MessageSchema, TheSetAloneDecodesWhatThePortWrote) {
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(file_descriptor_set(*msg::Pose::descriptor())));
  google::protobuf::DescriptorPool pool;
  for (const auto& file : set.file()) ASSERT_NE(pool.BuildFile(file), nullptr) << file.name();
  const google::protobuf::Descriptor* pose = pool.FindMessageTypeByName("pushflow.msg.Pose");
  ASSERT_NE(pose, nullptr);

  msg::Pose written;
  written.mutable_position()->set_x(1.25);
  written.set_child_frame_id("O");
  std::string bytes;
  ASSERT_TRUE(port_type_of<msg::Pose>().encode(&written, &bytes));
  google::protobuf::DynamicMessageFactory factory(&pool);
  std::unique_ptr<google::protobuf::Message> read(factory.GetPrototype(pose)->New());
  ASSERT_TRUE(read->ParseFromString(bytes));
  EXPECT_EQ(read->ShortDebugString(), written.ShortDebugString());
}

TEST(MessageSchema, ImagesRecordAsTheImageMessage) {
  EXPECT_EQ(recorded_message(PortTraits<ImageFrame>::name()), msg::Image::descriptor());
  EXPECT_EQ(recorded_message(PortTraits<RoiFrame>::name()), msg::RoiFrame::descriptor());
  EXPECT_EQ(recorded_message(port_type_of<msg::Control>().name), msg::Control::descriptor());
  EXPECT_EQ(recorded_message("no.Such"), nullptr);
}

}  // namespace
}  // namespace pushflow::message_schema
