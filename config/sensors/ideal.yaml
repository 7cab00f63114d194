# The ideal camera: what the simulated camera was before sensor profiles, and the compiled-in
# default (ape::sim::SensorProfile()). Gaussian noise only: every surface in view returns a
# depth, at any range and any angle, with clean edges; one light straight above, no shadows,
# exact colours. The geometry (resolution, field of view, height) is the configuration's
# `camera` section, not the profile's.
name: ideal
depth:
  constant_sigma_m: 0.001       # Gaussian depth noise along the optical axis, m
colour:
  noise_sigma: 0.02             # Gaussian noise per pixel and channel, on the [0, 1] scale
  ambient: 0.45                 # shade = ambient + diffuse * max(0, normal . light)
  diffuse: 0.55
  light_elevation_deg: 90       # straight above
