# Procedural office (the generator's defaults: 20 x 20 x 3 m, two corridors along x joined by a
# cross corridor through the middle; the start (0, 0, 1) lies in the cross corridor).
name: office
scene:
  generator: office
  seed: 1
map_bounds: {min: [-11, -11, -1], max: [11, 11, 4]}
task_box:   {min: [-10, -10, 0], max: [10, 10, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 600
