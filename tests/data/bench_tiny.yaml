# Tiny procedural maze for the benchmark harness's fast tests: 3 x 3 cells of 2.2 m, a coarse
# 40 x 30 depth camera and a 40 s limit, so one exploration takes a few seconds of wall time.
name: bench_tiny
scene:
  generator: maze
  seed: 3
  params: {cells_x: 3, cells_y: 3}
map_bounds: {min: [-4.5, -4.5, -0.5], max: [4.5, 4.5, 3.5]}
task_box:   {min: [-3.4, -3.4, 0], max: [3.4, 3.4, 2.5]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
sensor: {width: 40, height: 30}
time_limit: 40
