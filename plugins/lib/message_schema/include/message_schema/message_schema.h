#pragma once
// The protobuf schema of what travels on a port, as recorders and live viewers publish it: MCAP's `protobuf`
// schema encoding and the Foxglove WebSocket protocol's both take a message's full name and a serialized
// google.protobuf.FileDescriptorSet that holds its .proto file and every file it imports.
//
// Every port type records as a protobuf message (port_type.h): a protobuf type as itself, an ImageFrame as
// pushflow.msg.Image and a RoiFrame as pushflow.msg.RoiFrame (image.h), so one schema serves the live view, the file
// and the replay.

#include <google/protobuf/descriptor.h>

#include <string>

namespace pushflow::message_schema {

// The serialized FileDescriptorSet of `message`'s file and its imports, each file after the files it imports.
std::string file_descriptor_set(const google::protobuf::Descriptor& message);

// The protobuf message a port type's codec writes ("pushflow.msg.Pose" for msg::Pose, "pushflow.msg.Image" for
// "pushflow.ImageFrame"), or null for a type that has none.
const google::protobuf::Descriptor* recorded_message(const std::string& port_type_name);

}  // namespace pushflow::message_schema
