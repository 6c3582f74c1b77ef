# Rethink Sawyer (urdf/sawyer.urdf) with the Actobotics 637092 gripper (urdf/actobotics_gripper.urdf).
name: sawyer_actobotics
base: [0.0, 0.0, 0.0]      # pedestal on the floor; the arm base stands 0.91 m up (HARDWARE.md)
neutral: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161]   # HARDWARE.md neutral pose, IK seed
approach_clearance: 3.0    # mm above the pile top where the stepped descent starts (free space above)
approach_above_material: false  # true: the free-space approach goes on down to approach_clearance from whatever lies
                                # under (or beside) the gripper, so the stepped descent meets material at once
lower_speed: 0.02          # m/s into the pile, EST; 3 g piles at 0.05: 8 of 11 picks valid (overlaps, staples thrown out), at 0.02: 10 of 10
lift_speed: 0.2            # m/s out of it
max_acceleration: 1.0      # m/s^2, EST: the tool speeds up and slows down this hard on a straight-line move
                           # (a trajectory, not a jump to full speed, which is 20 g in one 1 ms step)
lift_height: 40.0          # mm above the pile top: the fixed height where the mass is read (SPEC 2)
tip_clearance: 0.1         # mm: plate tips "just touch" the floor (SPEC 4.1); at 0.5 they ride over every wire on it
press_limit: 3.0           # N, EST: the gripper hangs on a sprung mount (the Sawyer's series-elastic give) that presses
                           # the plates down with at most this; the arm lowers to tip_clearance and the mount gives.
                           # (Measured: PyBullet holds a plate on 3 crossed wires at a true 10 N with 0.015 mm overlap.)
                           # To calibrate: the strongest lever on a staple pick (docs/calibration/press_limit).
hold_time: 0.1             # s still at the lift height before the reading (loose items drop)
