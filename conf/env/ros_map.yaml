# A ROS map_server map: map.yaml (image, resolution, origin, occupied_thresh, free_thresh, negate, mode) and the
# PGM or PNG it names (benchmr/environments/ros_map.py). Unknown cells (between free_thresh and occupied_thresh)
# count as occupied. Poses are in the ROS map frame (shifted by -origin into benchmr's frame, whose (0, 0) is the
# image's lower-left corner). benchmr-choose fills `poses` with generated pairs; by hand:
#   benchmr env=ros_map env.path=./map.yaml env.start=[1,1,0] env.goal=[8,5,0] robot=point
_target_: benchmr.environments.ros_map.RosMap
path: example.yaml         # the map.yaml, inside the working directory or a control.data_dirs folder
start: null                # [x, y, yaw] (m, m, rad) in the ROS map frame; replaces the chosen pair's start
goal: null
poses:                     # [{start: [x, y, yaw], goal: [x, y, yaw]}, ...] in the ROS map frame
  - {start: [-2.0, 0.5, 0.0], goal: [12.0, 4.0, 0.0]}
scenario: 0                # which pair of `poses`, from 0
