# EPEE "Octa Maze" (the SCOPE paper's Table I). Bounds and task box as the shared octa_maze.yaml
# gives them; the start is the yaml's (0, 0) lifted to z = 1.0 (the middle of the 0-2 m task box).
name: octa_maze
scene:
  file: octa_maze.stl
  epee_config: octa_maze.yaml
map_bounds: {min: [-20, -20, -1], max: [20, 20, 3]}
task_box:   {min: [-17.3, -17.3, 0], max: [17.3, 17.3, 2]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
