# Procedural two-level car park, 26 x 14 m, levels of 2.8 m (upper floor top at z = 3.1) joined by a
# 10 m ramp along the +y wall under an opening in the upper slab; pillars on a seeded 6 m grid and
# parked cars along the -y wall on both levels. The start is the middle of the lower level.
name: ramp
scene:
  generator: ramp
  seed: 1
map_bounds: {min: [-14, -8, -1], max: [14, 8, 7]}
task_box:   {min: [-13, -7, 0], max: [13, 7, 5.9]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
