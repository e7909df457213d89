# complex_office.yaml with a realistic depth sensor instead of a perfect one.
# Everything but the sensor block is the same as complex_office.yaml, so that the noise-free run
# of that file is this one's reference.
#
# Values, and why (a RealSense D435-class stereo camera on a small UAV with visual-inertial
# odometry, at the paper's 5 m range):
# - noise_sigma 0.01 m + noise_sigma_per_m 0.005: depth sigma of 1.5 cm at 1 m and 3.5 cm at 5 m,
#   the order of such a camera's RMS error well inside its range (its error grows faster than
#   linearly, but the paper's 5 m cut-off keeps it below half a 0.1 m voxel at 1 sigma).
# - dropout 0.05: 5 % of the pixels return nothing (textureless or dark surfaces, edges),
#   drawn independently per ray.
# - pose_jitter 0.01 m: 1 cm (per axis, 1 sigma) between the pose the map integrates the frame
#   at and the true sensing pose, the short-term jitter of a VIO estimate; no drift.
name: complex_office_noisy
scene:
  file: complex_office.stl
  epee_config: complex_office.yaml
map_bounds: {min: [-20, -20, -1], max: [20, 20, 3]}
task_box:   {min: [-15, -15, 0], max: [15, 15, 2]}
start: {position: [0.5, -0.5, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
sensor:
  noise_sigma: 0.01
  noise_sigma_per_m: 0.005
  dropout: 0.05
  pose_jitter: 0.01
