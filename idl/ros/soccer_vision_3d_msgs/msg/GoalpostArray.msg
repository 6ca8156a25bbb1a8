std_msgs/Header header
Goalpost[] posts
