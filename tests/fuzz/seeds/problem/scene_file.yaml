scene:
  file: octa_maze.stl
  epee_config: octa_maze.yaml
map_bounds: {min: [-10, -10, -1], max: [10, 10, 3]}
task_box:   {min: [-9, -9, 0], max: [9, 9, 2]}
start: {position: [0, 0, 1]}
resolution: 0.1
