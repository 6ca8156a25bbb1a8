std_msgs/Header header
MarkingEllipse[] ellipses
MarkingIntersection[] intersections
MarkingSegment[] segments
