#include "ilm/ros/schemas.hpp"

#include "ilm_ros_msgs/ros2msg_schemas.hpp"

namespace ilm::ros {

std::string_view ros2msg_schema(std::string_view type) {
  for (const auto& schema : generated::kRos2MsgSchemas)
    if (schema.type == type) return schema.text;
  return {};
}

std::vector<std::string_view> ros2msg_types() {
  std::vector<std::string_view> types;
  for (const auto& schema : generated::kRos2MsgSchemas) types.push_back(schema.type);
  return types;
}

}  // namespace ilm::ros
