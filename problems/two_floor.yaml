# Procedural two-storey building, 16 x 12 m: storeys of 2.8 m with 0.3 m slabs (upper floor top at
# z = 3.1), rooms on both floors, a straight staircase along the +y wall rising through an opening
# in the upper slab. The task box spans both storeys; the start is in the lower stair hall.
name: two_floor
scene:
  generator: two_floor
  seed: 1
map_bounds: {min: [-9, -7, -1], max: [9, 7, 7]}
task_box:   {min: [-8, -6, 0], max: [8, 6, 5.9]}
start: {position: [0.0, 1.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
