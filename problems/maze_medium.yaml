# Procedural grid maze, 17 x 17 cells of 2.2 m (37.4 m square): the middle size of the scale study.
name: maze_medium
scene:
  generator: maze
  seed: 1
  params: {cells_x: 17, cells_y: 17, cell_size: 2.2, loops: 0.1}
map_bounds: {min: [-19.7, -19.7, -1], max: [19.7, 19.7, 4]}
task_box:   {min: [-18.7, -18.7, 0], max: [18.7, 18.7, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 1800
