# Fixed-point picking (SPEC 4.1): centre of the pile, yaw 90 degrees.
_target_: pbtangle.strategies.FixedPoint
name: fp
yaw_deg: 90.0
