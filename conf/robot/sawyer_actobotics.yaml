# Rethink Sawyer (urdf/sawyer.urdf) with the Actobotics 637092 gripper (urdf/actobotics_gripper.urdf).
name: sawyer_actobotics
base: [0.0, 0.0, 0.0]      # pedestal on the floor; the arm base stands 0.91 m up (HARDWARE.md)
neutral: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161]   # HARDWARE.md neutral pose, IK seed
approach_clearance: 3.0    # mm above the pile top where the stepped descent starts (free space above)
lower_speed: 0.05          # m/s into the pile (slow enough that a halted arm stops within ~0.1 mm)
lift_speed: 0.2            # m/s out of it
lift_height: 40.0          # mm above the pile top: the fixed height where the mass is read (SPEC 2)
tip_clearance: 0.5         # mm: plate tips "just touch" the floor (SPEC 4.1) without grinding it
press_limit: 10.0          # N, EST: the most the arm (series-elastic joints) presses the plate tips down: a descent
                           # halts there, and while the plates close the wrist rises instead of pressing harder
backoff: 0.5               # mm retract after a halted descent, freeing what the tips pressed on
hold_time: 0.1             # s still at the lift height before the reading (loose items drop)
