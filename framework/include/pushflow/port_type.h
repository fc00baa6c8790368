#pragma once
// Port types. Any type that travels on a port has a name (checked when ports are connected), and a codec so that
// recording and replay can serialize it. Protobuf messages get both for free; other types specialize PortTraits:
//
//   template <> struct pushflow::PortTraits<MyType> {
//     static std::string name() { return "my.Type"; }
//     static bool encode(const MyType& v, std::string* bytes);
//     static bool decode(const std::string& bytes, MyType* v);
//     // Optional: lets LATEST_BEFORE inputs interpolate (alpha in [0,1] between a and b).
//     static MyType interpolate(const MyType& a, const MyType& b, double alpha);
//   };
//
// Types are compared by name, never by typeid, because each plugin is a separately loaded library.

#include <google/protobuf/message.h>
#include <pushflow/messages.pb.h>

#include <memory>
#include <string>
#include <type_traits>

namespace pushflow {

template <class T, class Enable = void>
struct PortTraits;  // specialize for non-protobuf types

template <class T>
struct PortTraits<T, std::enable_if_t<std::is_base_of_v<google::protobuf::Message, T>>> {
  static std::string name() { return T::descriptor()->full_name(); }
  static bool encode(const T& v, std::string* bytes) { return v.SerializeToString(bytes); }
  static bool decode(const std::string& bytes, T* v) { return v->ParseFromString(bytes); }
};

// Interpolation of the common message types (defined in the SDK library); other types may add their own.
msg::Pose interpolate_pose(const msg::Pose& a, const msg::Pose& b, double alpha);
msg::RobotState interpolate_robot_state(const msg::RobotState& a, const msg::RobotState& b, double alpha);
msg::ObjectState interpolate_object_state(const msg::ObjectState& a, const msg::ObjectState& b, double alpha);
msg::Scalar interpolate_scalar(const msg::Scalar& a, const msg::Scalar& b, double alpha);

template <class T>
struct Interpolator {
  static constexpr bool kAvailable = false;
};
#define PUSHFLOW_INTERPOLATOR(Type, fn)                                                               \
  template <>                                                                                         \
  struct Interpolator<Type> {                                                                         \
    static constexpr bool kAvailable = true;                                                          \
    static Type run(const Type& a, const Type& b, double alpha) { return fn(a, b, alpha); }          \
  };
PUSHFLOW_INTERPOLATOR(msg::Pose, interpolate_pose)
PUSHFLOW_INTERPOLATOR(msg::RobotState, interpolate_robot_state)
PUSHFLOW_INTERPOLATOR(msg::ObjectState, interpolate_object_state)
PUSHFLOW_INTERPOLATOR(msg::Scalar, interpolate_scalar)
#undef PUSHFLOW_INTERPOLATOR

// The type-erased view of a port type that the runtime works with.
struct PortType {
  std::string name;
  bool (*encode)(const void* value, std::string* bytes) = nullptr;
  std::shared_ptr<const void> (*decode)(const std::string& bytes) = nullptr;
  // Null when the type cannot be interpolated.
  std::shared_ptr<const void> (*interpolate)(const void* a, const void* b, double alpha) = nullptr;
};

template <class T>
PortType port_type_of() {
  using Traits = PortTraits<T>;
  PortType t;
  t.name = Traits::name();
  t.encode = [](const void* v, std::string* bytes) { return Traits::encode(*static_cast<const T*>(v), bytes); };
  t.decode = [](const std::string& bytes) -> std::shared_ptr<const void> {
    auto v = std::make_shared<T>();
    if (!Traits::decode(bytes, v.get())) return nullptr;
    return v;
  };
  if constexpr (Interpolator<T>::kAvailable) {
    t.interpolate = [](const void* a, const void* b, double alpha) -> std::shared_ptr<const void> {
      return std::make_shared<T>(
          Interpolator<T>::run(*static_cast<const T*>(a), *static_cast<const T*>(b), alpha));
    };
  }
  return t;
}

}  // namespace pushflow
