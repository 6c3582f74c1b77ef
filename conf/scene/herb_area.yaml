# E1, E4-E7 (SPEC 5): herbs picked from an open area of 30 x 25 cm; before every pick the
# whole quantity is tipped into a box and the box is emptied back onto the area (SPEC 3).
# E1 re-forms from an 18 x 13.5 x 7 cm box (the default here); E4-E5 from an
# 18.5 x 13.5 x 4.5 cm one:  scene.reform_box=[185,135,45]
name: herb_area
kind: open_area
table_height: 0.75         # m
centre_x: 0.65             # m in front of the Sawyer pedestal, as for the staple box
centre_y: 0.0
area: [300.0, 250.0]       # mm (SPEC 5, E1/E4); the camera's view just covers it (SPEC 2)
area_board: 5.0            # mm, EST: a rimless board on the table ("open area": no walls);
                           # an item pushed over its edge drops below it and counts as escaped
reform_box: [180.0, 135.0, 70.0]  # mm inside (SPEC 5, E1)
box_wall: 3.0              # mm, EST: walls and floor of the re-forming box
box_mass: 0.25             # kg, EST: the re-forming box (held by a motor; its mass barely matters)
reform_tip_angle: 135.0    # deg, EST: turned past the vertical so that the contents slide out over the lip
reform_tip_speed: 90.0     # deg/s, EST: a hand turning a box over (135 deg in 1.5 s)
reform_hold: 1.0           # s, EST: held tipped at most this long, until nothing is left inside
reform_clearance: 10.0     # mm, EST: the tipped box's lowest corner above the area
# box_inner and scale_platform describe the staple box on the scale; an open area uses neither.
# Herbs "barely respond to vibration" (SPEC 3) and the rig vibrates only before staple
# picks (SPEC 2): no vibration here (0 s simulated; a pile then only settles).
vibration_time: 0.0        # s on the rig
vibration_sim_time: 0.0    # s simulated
vibration_frequency: 50.0  # Hz (unused at 0 s)
vibration_amplitude: 0.0   # mm
# The scale weighs the picked portion (see pbtangle/trial.py); load cell + HX711 (HARDWARE.md)
scale_capacity: 10000.0    # g
scale_error: 0.0005        # combined error 0.05 %
scale_noise: 0.15          # g RMS noise floor (0.1-0.2)
scale_resolution: 0.2      # g practical resolution (0.2-1)
