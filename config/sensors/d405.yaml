# Intel RealSense D405: a short-range active-stereo camera made for wrists, depth mode
# 848 x 480. Sources: the Intel RealSense D400 Series product family data sheet (D401/D405
# module: baseline, field of view, minimum Z by resolution, ideal range) and Grunnet-Jepsen,
# Sweetser and Woodfill, "Tuning depth cameras for best performance" (Intel white paper:
# the RMS depth error z^2 * subpixel / (focal_px * baseline) and a typical subpixel RMS).
# Values marked "assumed" are not in those documents: they are this package's choice of a
# plausible size, to be replaced by a measurement of a real unit.
name: d405
depth:
  mode: {width_px: 848, height_px: 480, hfov_deg: 87}  # data sheet: depth FOV 87 x 58 deg
  baseline_m: 0.018             # data sheet: 18 mm
  subpixel_px: 0.08             # white paper: typical subpixel RMS, well-textured surface
  disparity_step_px: 0.03125    # assumed: disparity in 1/32 px steps
  lateral_sigma_px: 0.3         # assumed: where a pixel's depth is measured, RMS, mode pixels
  stereo_shadow: true           # no return where the second imager does not see the point
  depth_unit_m: 0.0001          # librealsense: the D405's default depth unit, 0.1 mm
  min_range_m: 0.07             # data sheet: minimum Z 70 mm at 848 x 480
  max_range_m: 0.50             # data sheet: ideal range 7 to 50 cm
  max_incidence_deg: 80         # assumed: no return from surfaces seen more obliquely
  flying_pixel_probability: 0.3 # assumed: share of edge pixels that take a mixed depth
  edge_jump_m: 0.005            # a depth edge: a 4-neighbour at least 5 mm nearer or farther
colour:
  mode: {width_px: 1280, height_px: 720, hfov_deg: 87}  # colour from the left imager itself
  registration_offset_px: [0.5, 0.0]  # assumed: one sensor for both, resampling only
  noise_sigma: 0.03             # assumed: per pixel and channel, [0, 1] scale
  ambient: 0.6                  # assumed: a lab with ceiling light and one stronger lamp
  diffuse: 0.4
  light_elevation_deg: [45, 85] # the lamp's elevation, drawn per episode (azimuth uniform)
  cast_shadows: true
  white_balance_sigma: 0.05     # assumed: per-episode gain per channel, 1 + N(0, 0.05)
  exposure_sigma: 0.15          # assumed: per-episode gain, exp(N(0, 0.15))
  cube_value_sigma: 0.06        # assumed: toy blocks of one colour differ in brightness
  cube_saturation_sigma: 0.08   # and in saturation, within their hue
arm:                            # used only where switched on (ape_experiment --arm-error, sim_node ~arm_error)
  hand_eye_sigma_m: 0.002       # assumed: a hand-eye calibration's residual, per axis, per episode
  hand_eye_sigma_deg: 0.5       # assumed
  repeatability_sigma_m: 0.0001 # Franka Emika Panda data sheet: pose repeatability +/-0.1 mm
  repeatability_sigma_deg: 0.05 # assumed
model:                          # ape_calibrate --sensor d405 --scenes 200 --views 12 --seed 1 (64 x 64 px at 0.20 m)
  # measured: 36 of 53990 cells wrong (0.0007), 20 of 140312 voxels wrong (0.0001)
  cell_flip_probability: 0.010        # the larger rate's upper 95 % bound, rounded up to 0.005, >= 0.01
