# Physics settings (PHYSICS-NOTES.md, verified for pbtangle).
time_step: 0.001                 # s: at 2 ms a staple pile sinks, at 1/240 s it collapses
solver_iterations: 50            # worst resting penetration ~0.01 mm in a settled pile
contact_erp: 0.2
contact_breaking_threshold: 0.001  # m: the 0.02 m default inflates every AABB by 2 cm (2.5-3x slower)
settle_speed: 0.005              # m/s: the pile has settled when every item is slower
settle_max_time: 3.0             # s of simulated time before settling gives up
blowup_speed: 5.0                # m/s: an item this fast means the physics blew up
