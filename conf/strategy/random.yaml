# Random picking (SPEC 4.2): FP at a point drawn uniformly over the pile's area.
_target_: pbtangle.strategies.RandomPoint
name: random
yaw_deg: 90.0           # as FP (SPEC 4.1)
# The area shrinks by the plates' reach from the tool axis (at this yaw and the
# commanded aperture) plus this clearance, so no plate lands on a wall.
wall_clearance: 2.0     # mm
plate_width: 25.0       # mm, along each plate: urdf/actobotics_gripper.urdf (3 x 25 x 40 mm plates)
plate_thickness: 3.0    # mm, along the opening: same URDF
