scene: {generator: maze, seed: -1, params: {cells_x: two}}
map_bounds: {min: [0, 0, 0], max: [0, 1, 1]}
task_box: [1, 2, 3]
start: {position: [.nan, 0, 1], yaw: ~}
resolution: !!str 0.1
