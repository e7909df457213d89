# Procedural grid maze: 9 x 9 cells of 2.2 m (2.0 m clear corridors), walls 3 m high, a ceiling;
# the start is the centre of the centre cell, where the maze's depth-first search begins.
name: maze
scene:
  generator: maze
  seed: 1
  params: {cells_x: 9, cells_y: 9, cell_size: 2.2, loops: 0.1}
map_bounds: {min: [-11, -11, -1], max: [11, 11, 4]}
task_box:   {min: [-10, -10, 0], max: [10, 10, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
