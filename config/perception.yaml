# Parameters of perception (ape_perception; SPEC §4): RGB image -> grid observation or the
# binary bit, point cloud -> 3D voxel observation with core cells, ICP refinement of the final
# pose. Used by ape_experiment --world bullet (--perception FILE). Every key is optional: a
# missing key keeps the default shown here; an unknown key or a bad value stops the program
# with a message naming it.

colours:                        # HSV classes (OpenCV: hue in degrees, saturation, value in [0, 1])
  target_hue_deg: 0.0           # the target's hue (red, SPEC §2)
  target_hue_tolerance_deg: 20.0  # saturated pixels within this hue distance are the target
  min_saturation: 0.45          # below: unsaturated (the light grey table, or dark grey)
  max_table_value_drop: 0.5     # unsaturated and darker than this share of white: an obstacle
                                # (other_object); lighter: the table

grid:                           # grid observation: the table cells of the camera footprint
  min_cell_share: 0.3           # a cell is object / other_object when that class has the most
                                # pixels and at least this share of the cell's pixels, else empty
  min_pixels_per_cell: 4        # cells with fewer pixels (rays meeting the table plane in the
                                # cell) are not reported

binary:                         # the paper's binary baseline: "target seen in this image"
  min_target_pixels: 12         # fires at this many target pixels inside the footprint

voxels:                         # 3D observation: core cells (soft equality, SPEC §4)
  min_points_per_quadrant: 1    # a face quadrant counts as covered at this many points
  min_points_per_voxel: 3       # fewer points (stray edge points, noise): the voxel has no points
  edge_margin_m: 0.003          # a point this near (along its ray) to two face planes is on an
                                # edge: with the depth noise (1 mm) either face could have given
                                # it, so it is dropped (no stray points beyond edges)
  min_face_area_px: 16.0        # a face seen edge-on gives no usable points; must equal the pose
                                # model's VisibilityOptions (ape_experiment checks it)

icp:                            # point-to-point ICP (PCL) of the final estimate's model cloud
  max_iterations: 100           # point-to-point ICP converges slowly along flat faces
  max_correspondence_m: 0.01    # observed/model pairs farther apart are ignored
  downsample_leaf_m: 0.002      # observed target points thinned to one per 2 mm cube (0: off)
  model_samples_per_edge: 20    # model cloud: 20 x 20 points on each outer face of each cube
                                # (1 mm apart; sparser models let point-to-point ICP stick)
