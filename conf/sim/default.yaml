# Physics settings (PHYSICS-NOTES.md, verified for pbtangle).
time_step: 0.001                 # s: at 2 ms a staple pile sinks, at 1/240 s it collapses
solver_iterations: 50            # worst resting penetration ~0.01 mm in a settled pile
contact_erp: 0.2
contact_breaking_threshold: 0.001  # m: the 0.02 m default inflates every AABB by 2 cm (2.5-3x slower)
settle_speed: 0.005              # m/s: the pile has settled when every item is slower
settle_max_time: 3.0             # s of simulated time before settling gives up
blowup_speed: 5.0                # m/s: an item this fast means the physics blew up
grip_substeps: 8                 # steps per time_step while the plates squeeze (wire passes a plate at 1 ms)
grip_solver_iterations: 100
grip_contact_erp: 0.8
grip_erp_ramp: 0.0               # s: the grip's ERP at once (staples, split impulse); herbs ramp it (conf/sim/herbs.yaml)
grip_refine_descent: true        # the descent into the pile at the grip's steps too; false: at the pile's, and the grip's
                                 # settings come in at the bottom (after the ERP ramp), before the close
grip_split_impulse: true         # overlaps undone without adding speed; off, wires pinned under a tip are thrown out of the box
rest_margin: 5.0                 # mm: items this far beyond the plates' reach rest (static) until a moving body touches them
wake_travel: 0.5                 # mm: an item moved this far from where it lay wakes the resting items it touches
wake_check_time: 0.0005          # s between checks (a lifted item moves 0.1 mm in it); every substep costs ~25 % more wall
rest_after: 0.02                 # s: an awake item still this long (within 0.1 mm), touching nothing moving, rests again
wake_force: 0.02                 # N: a resting item pressed harder than this wakes (~25 times a staple's weight); pushed, it cannot travel
