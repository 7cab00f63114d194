name: extremes
depth:
  mode: {width_px: 8, height_px: 8, hfov_deg: 170}
  baseline_m: 1.0e-6
  subpixel_px: 50
  disparity_step_px: 3
  lateral_sigma_px: 16
  stereo_shadow: true
  depth_unit_m: 0.05
  min_range_m: 0.19
  max_range_m: 0.2
  max_incidence_deg: 1
  flying_pixel_probability: 1
  edge_jump_m: 1.0e-9
colour:
  mode: {width_px: 1, height_px: 1, hfov_deg: 1}
  registration_offset_px: [-16, 16]
  noise_sigma: 10
  ambient: 0
  diffuse: 100
  light_elevation_deg: 0.001
  cast_shadows: true
  white_balance_sigma: 100
  exposure_sigma: 100
  cube_value_sigma: 100
  cube_saturation_sigma: 100
arm:
  hand_eye_sigma_m: 0.05
  hand_eye_sigma_deg: 10
  repeatability_sigma_m: 0.05
  repeatability_sigma_deg: 10
model:
  cell_flip_probability: 0.499
