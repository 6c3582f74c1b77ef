# Herb strands are multibodies (jointed links): Bullet's split impulse never acts on their
# contacts, so an overlap of depth d is undone at about contact_erp x d / step.  Switched at
# once to the grip's 1/8 ms and ERP 0.8, a still 30 g pile (0.21 mm deepest overlap) kicked
# its fastest strand to 3.6 m/s within 20 ms, and 30 g picks blew up before the plates
# touched anything.  The ramp starts the grip's ERP at the pile's rate per second (0.2 per
# 1 ms = 0.025 per 1/8 ms) and raises it to grip_contact_erp over 25 ms, while the plates
# are still above the pile (the descent starts 3 mm above its top at 2 cm/s): the same
# pile then stayed below 0.16 m/s, and 0.05 m/s once at ERP 0.8 (measured; docs/herb_physics.md).
# A light link pinched between a plate and the floor under the mount's 3 N (some 5,000 times
# its weight) is more than 100 solver iterations can hold: on a 2 g bare pile a stem that a
# plate tip stopped on was dragged by the close at up to 1.7 m/s, squeezed between the two
# tips and shot out at 17 m/s, and a 3 g plastic pick passed 1.2 mm into a plate.  At 300 both
# were valid (0.05 and 0.42 mm); a grip step costs about 2.5 times as much (docs/herb_physics.md).
# Measured again with the stabilisers (spin and bend inertia): at 100 the picks were the same
# where the tips reached the area (3 g piles, 2.1 x faster), not where they stopped on strands
# (6 g piles: 5 of 8 lifted other strands), as they do in every 30 g pick measured; so 300 stays until
# paired 30 g picks show 100 changes nothing on average (docs/herb_physics.md, "again").
# A fresh 30 g pile formed at the default 50 solver iterations settled (every strand below
# settle_speed when the pick began) 3 times in 7 (seeds 300, 400, 500: 4.2, 178 and 25 mm/s,
# 7 and 8 strands still moving in the two that did not); formed at 150, 4 times in 5 (seeds
# 100, 200, 300, 500; seed 400 at 32 mm/s, one strand).  A pick on an unsettled pile is
# invalid, and a pick costs an hour; forming at 150 took 0.95-2.3 times as long per seed
# (478-988 s against 232-563 s, three to four jobs on the two cores).
defaults:
  - default
  - _self_
solver_iterations: 150
# Strands can rest like staples (pbtangle/sim/resting.py: `sim.rest_margin=5` turns it on), but
# resting changes the trajectory, and it has not yet been shown over 40 paired picks to leave
# the picked mass unchanged; the carry test's hooked strand was carried without it, and not
# with it (a knife-edge scene: at 50 pile iterations it was carried both ways).  It also buys
# little: on a 30 g pile 24 of 28 strands reach under the plates (3,602 s a pick against
# 4,080 awake).  Until then every strand stays awake (README "Resting items").
rest_margin: null
grip_erp_ramp: 0.025   # s
# The descent stays at the grip's steps (sim.grip_refine_descent: true, the default).  At the pile's own step it cost
# 36-54 s instead of 803-923 s over six 3 g piles each of plastic herb and wild rocket, every pick with the same outcome,
# but on a 30 g plastic pile the tips went 3.4 mm deeper (2.65 against 6.07 mm above the area), 16 strands were between
# the plates instead of 13, and 12 came up instead of 5: not the same pick (docs/herb_physics.md, "A descent at the pile's step").
grip_solver_iterations: 300
