# A small procedural maze for fast end-to-end tests.
name: maze_small
scene:
  generator: maze
  seed: 3
  params: {cells_x: 5, cells_y: 5}
map_bounds: {min: [-6.5, -6.5, -1], max: [6.5, 6.5, 4]}
task_box:   {min: [-5.6, -5.6, 0], max: [5.6, 5.6, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 240
