# Procedural three-storey building, 18 x 12 m: storeys of 2.8 m with 0.3 m slabs (floors at z = 0,
# 3.1, 6.2), a row of rooms along -y on each floor, and a U-turn stairwell at the +x end of the +y
# wall: a flight up along +x to a half-storey landing, a flight back along -x to the next floor,
# under an opening in every upper slab. The task box spans all three storeys; the start is in the
# lower hall.
name: three_storey
scene:
  generator: three_storey
  seed: 1
map_bounds: {min: [-10, -7, -1], max: [10, 7, 10.5]}
task_box:   {min: [-9, -6, 0], max: [9, 6, 9.0]}
start: {position: [0.0, 2.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 1200
