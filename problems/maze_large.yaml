# Procedural grid maze at scale: 25 x 25 cells of 2.2 m (55 m square, 7.7 times the area of
# maze.yaml), walls 3 m high, a ceiling; the start is the centre of the centre cell.
name: maze_large
scene:
  generator: maze
  seed: 1
  params: {cells_x: 25, cells_y: 25, cell_size: 2.2, loops: 0.1}
map_bounds: {min: [-28.5, -28.5, -1], max: [28.5, 28.5, 4]}
task_box:   {min: [-27.5, -27.5, 0], max: [27.5, 27.5, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 2400
