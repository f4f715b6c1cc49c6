# benchmr's example ROS map_server map: a 20 m x 15 m room split by a wall with a 1.75 m doorway
image: example.pgm
resolution: 0.25
origin: [-5.0, -2.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
