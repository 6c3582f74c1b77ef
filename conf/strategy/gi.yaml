# Collision-free picking by the Graspability Index (SPEC 4.3, Domae et al. 2014).
# Levels are relative to the observed pile, whose height changes from pick to pick.
# "Highest point" / "floor" = the robust_percentile % shallowest / deepest depth in the
# area (the floor where it shows, else the deepest gap), so stray pixels cannot set them.
# Staple piles (rendered at ~0.45 mm/px) show a few mm of relief: 0.55-0.75 mm wires,
# 3-8 mm from floor to the top of a 20-60 g pile; deeper bands find no collision-free pose.
_target_: pbtangle.strategies.GraspabilityPick
name: gi
contact_band: 1.0        # mm below the highest point: O_c, the top of the target, about one wire
                         # layer; never below the insertion level (EST, to calibrate)
collision_band: 2.0      # mm below the highest point: the insertion level; surface above it is
                         # O_c', where a descending plate would hit; the plates push the looser
                         # layers below it aside (EST, to calibrate)
floor_clearance: 0.5     # mm: the insertion level stays this far above the floor: conf/robot's
                         # tip_clearance (the tips stop 0.5 mm above it); also > 6 sigma of the
                         # modelled depth noise at the ~0.1 m camera (0.07 mm; 0.65 mm at 0.3 m)
robust_percentile: 1.0   # % of the area's pixels ignored at either end when finding top and floor
n_yaws: 18               # yaws swept over [0, 180) degrees: 10-degree steps
sigma: 4.0               # mm, Gaussian X: prefers poses that survive a few mm of hand-eye error
plate_width: 25.0        # mm, along each plate: urdf/actobotics_gripper.urdf (3 x 25 x 40 mm plates)
plate_thickness: 3.0     # mm, along the opening: same URDF
