# EPEE "Complex Office" (the SCOPE paper's Table I). Bounds and task box as the shared
# complex_office.yaml gives them. The start is (0.5, -0.5, 1.0), not the yaml's (0, 0, 0): the yaml
# start is on the floor, and at z = 1 the point (0, 0) is 0.17 m from a diagonal wall, so a 0.2 m
# vehicle would start in collision (see shared/maps/README.md).
name: complex_office
scene:
  file: complex_office.stl
  epee_config: complex_office.yaml
map_bounds: {min: [-20, -20, -1], max: [20, 20, 3]}
task_box:   {min: [-15, -15, 0], max: [15, 15, 2]}
start: {position: [0.5, -0.5, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
