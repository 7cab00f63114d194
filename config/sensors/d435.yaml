# Intel RealSense D435: the most common active-stereo camera, depth mode 424 x 240 (the
# mode with the shortest minimum range: at 848 x 480 nothing nearer than about 0.2 m
# returns, which is the table itself from the reference height). Sources: the Intel
# RealSense D400 Series product family data sheet (baseline, fields of view, minimum Z by
# resolution, default depth unit) and Grunnet-Jepsen, Sweetser and Woodfill, "Tuning depth
# cameras for best performance" (Intel white paper: the RMS depth error
# z^2 * subpixel / (focal_px * baseline) and a typical subpixel RMS). Values marked
# "assumed" are this package's choice, to be replaced by a measurement of a real unit.
name: d435
depth:
  mode: {width_px: 424, height_px: 240, hfov_deg: 87}  # data sheet: depth FOV 87 x 58 deg
  baseline_m: 0.050             # data sheet: 50 mm
  subpixel_px: 0.08             # white paper: typical subpixel RMS, well-textured surface
  disparity_step_px: 0.03125    # assumed: disparity in 1/32 px steps
  lateral_sigma_px: 0.3         # assumed: where a pixel's depth is measured, RMS, mode pixels
  stereo_shadow: true
  depth_unit_m: 0.001           # data sheet / librealsense: default depth unit 1 mm
  min_range_m: 0.105            # data sheet: minimum Z about 105 mm at 424 x 240
  max_range_m: 3.0              # white paper: the range where the error stays under 2 %
  max_incidence_deg: 80         # assumed
  flying_pixel_probability: 0.3 # assumed
  edge_jump_m: 0.005
colour:
  mode: {width_px: 640, height_px: 480, hfov_deg: 69}   # the separate RGB imager, 69 deg across
  registration_offset_px: [1.5, 0.5]  # assumed: depth-to-colour registration error, colour px
  noise_sigma: 0.03             # assumed
  ambient: 0.6                  # assumed
  diffuse: 0.4
  light_elevation_deg: [45, 85]
  cast_shadows: true
  white_balance_sigma: 0.05     # assumed
  exposure_sigma: 0.15          # assumed
  cube_value_sigma: 0.06        # assumed
  cube_saturation_sigma: 0.08   # assumed
arm:                            # used only where switched on (ape_experiment --arm-error, sim_node ~arm_error)
  hand_eye_sigma_m: 0.002       # assumed: a hand-eye calibration's residual, per axis, per episode
  hand_eye_sigma_deg: 0.5       # assumed
  repeatability_sigma_m: 0.0001 # Franka Emika Panda data sheet: pose repeatability +/-0.1 mm
  repeatability_sigma_deg: 0.05 # assumed
model:                          # ape_calibrate --sensor d435 --scenes 200 --views 12 --seed 1 (64 x 64 px at 0.20 m)
  # measured: 132 of 53990 cells wrong (0.0024), 17 of 120624 voxels wrong (0.0001)
  cell_flip_probability: 0.010        # the larger rate's upper 95 % bound, rounded up to 0.005, >= 0.01
