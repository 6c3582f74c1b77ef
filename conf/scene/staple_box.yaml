# E2-E3 (SPEC 5): a 12.8 x 10.6 x 2 cm box of staples standing on the scale, vibrated before each pick.
name: staple_box
table_height: 0.75         # m
centre_x: 0.65             # m in front of the Sawyer pedestal: well inside its reach
centre_y: 0.0
box_inner: [128.0, 106.0, 20.0]   # mm (SPEC 5, E2)
box_wall: 3.0              # mm
scale_platform: [180.0, 180.0, 30.0]  # mm, the load cell's top plate
# Vibration (SPEC 2: a 3 V, 12 000 rpm coin motor for 10 s before each staple pick).
# Simulating 10 s of 200 Hz shaking at 1 ms steps would cost ~10 000 steps of a 700-item
# pile per pick.  Its purpose is to re-pack the pile (fill the crater, flatten heaps), so
# pbtangle compresses it: 0.3 s of 50 Hz shaking (15 cycles, 20 steps per cycle, enough
# to resolve) at 0.1 mm amplitude, about 1 g peak acceleration, then settling on a
# velocity criterion.  Amplitude and time are calibration parameters (issue: calibrate).
vibration_time: 10.0       # s on the rig, recorded for reference
vibration_sim_time: 0.3    # s simulated
vibration_frequency: 50.0  # Hz
vibration_amplitude: 0.1   # mm (EST)
# Load cell + HX711 (HARDWARE.md)
scale_capacity: 10000.0    # g
scale_error: 0.0005        # combined error 0.05 %
scale_noise: 0.15          # g RMS noise floor (0.1-0.2)
scale_resolution: 0.2      # g practical resolution (0.2-1)
