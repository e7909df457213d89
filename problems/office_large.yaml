# Procedural office at scale: 60 x 40 x 3 m (six times the floor of office.yaml), two corridors
# along x joined by a cross corridor through the middle; the start lies in the cross corridor.
name: office_large
scene:
  generator: office
  seed: 1
  params: {size_x: 60, size_y: 40}
map_bounds: {min: [-31, -21, -1], max: [31, 21, 4]}
task_box:   {min: [-30, -20, 0], max: [30, 20, 3]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 2400
