# Rethink Sawyer (urdf/sawyer.urdf) with the Actobotics 637092 gripper (urdf/actobotics_gripper.urdf).
name: sawyer_actobotics
base: [0.0, 0.0, 0.0]      # pedestal on the floor; the arm base stands 0.91 m up (HARDWARE.md)
neutral: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, 3.3161]   # HARDWARE.md neutral pose, IK seed
approach_clearance: 10.0   # mm above the pile top where the stepped descent starts
lower_speed: 0.1           # m/s into the pile
lift_speed: 0.2            # m/s out of it
lift_height: 60.0          # mm above the pile top: the fixed height where the mass is read (SPEC 2)
tip_clearance: 0.5         # mm: plate tips "just touch" the floor (SPEC 4.1) without grinding it
hold_time: 0.15            # s still at the lift height before the reading (loose items drop)
