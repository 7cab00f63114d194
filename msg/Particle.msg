# One pose hypothesis of the target object (doc/design.md section 2): the anchor cell (the minimum corner of
# the oriented cubes) and the orientation, with its weight in the belief.
float64 weight
int32 anchor_x
int32 anchor_y
uint8 orientation   # 0..3: flat, yaw k * 90 deg; 4..7: upright, yaw (k - 4) * 90 deg
