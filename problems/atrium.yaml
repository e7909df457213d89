# Procedural atrium building, 20 x 16 m, two storeys of 2.8 m (upper floor top at z = 3.1): an 8 x 5
# m void through both storeys at the centre, a gallery round it on the upper floor behind a 1 m
# parapet, rows of rooms along both long walls on both floors. The only way up is through the void;
# the start is at its foot.
name: atrium
scene:
  generator: atrium
  seed: 1
map_bounds: {min: [-11, -9, -1], max: [11, 9, 7]}
task_box:   {min: [-10, -8, 0], max: [10, 8, 5.9]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
