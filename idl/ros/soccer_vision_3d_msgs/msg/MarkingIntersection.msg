geometry_msgs/Point center
int32 num_rays
geometry_msgs/Vector3[] rays
soccer_vision_attribute_msgs/Confidence confidence
