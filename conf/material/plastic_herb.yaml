# Plastic herb with protrusions (SPEC 3, E1/E4-E6): many protrusions of varied length
# branching off a central stem.  Lengths in mm, masses in g, stiffness EI in N mm^2.
# EST: no public figure; a starting value to calibrate (SPEC 6: against E1 only).
defaults:
  - override /sim@_global_.sim: herbs  # jointed strands enter the grip's steps gently (conf/sim/herbs.yaml says why)
  - override /robot@_global_.robot: sawyer_actobotics_herbs  # lifts a strand clear of the pile before the reading
  - _self_
_target_: pbtangle.materials.herbs.HerbMaterial
name: plastic_herb
pile_mass: 30.0              # g (SPEC 5, E1/E4)
strand_mass: 1.08            # g per strand (SPEC 3)
strand_mass_sd: 0.0          # strands of one kind are identical (SPEC 3)
stem_length: 120.0           # mm, EST (fits the 13.5 cm width of the E1 box)
stem_length_sd: 0.0          # identical strands (SPEC 3)
stem_radius: 1.1             # mm, EST: 2.2 mm stems (PHYSICS-NOTES prototype)
stem_links: 12               # EST: 10 mm capsules; 11 stem + 16 protrusion links = 27 (prototype: ~27 per strand)
protrusions: 16              # per strand, EST ("many", SPEC 3)
protrusions_sd: 0.0          # identical strands
protrusion_length: 15.0      # mm, mean PL, EST ("varied length", SPEC 3)
protrusion_length_sd: 6.0    # mm, EST: lengths vary along a strand (drawn once, shared by all strands)
protrusion_length_min: 5.0   # mm, EST
protrusion_angle: 45.0       # deg from the stem towards its tip, EST
leaf_shape: capsule          # branchlets (SPEC 3: protrusions branching off)
protrusion_thickness: 1.2    # mm, EST: branchlet diameter; stem and branchlets then share one density (1.57 vs bare 1.61 g/cm^3)
stem_stiffness: 30.0         # N mm^2, EST: soft PVC E ~ 25 MPa x I(2.2 mm rod) = 1.15 mm^4
protrusion_stiffness: 5.0    # N mm^2, EST: E ~ 50 MPa x I(1.2 mm rod) = 0.10 mm^4
joint_give: 6.0              # deg, EST: a joint holds up to the moment EI x 6 deg / spacing, then gives
joint_spring_back: 0.05      # per 1 ms step (20 ms to spring back), EST; 0.01 never settled (2.5 m/s), 0.05-0.2 settle
joint_damping: 0.5           # per step, EST; least jitter of 0.1 / 0.5 / 1 in a settled pile (issue measurement)
friction: 0.4                # strand on strand (pair coefficient), plastic-plastic, HARDWARE.md EST 0.2-0.6
plate_friction: 0.4          # strand on the aluminium plates (EST, within the plastic range)
squash_stiffness: 2.0e5      # N/m a contact point, EST: Hertz line contact of a 2.2 mm soft-PVC stem (E ~ 25 MPa) along a 10 mm
                             # link gives 1-3 x 10^5 N/m.  Rigid plates shot stems out; of 0.5, 1 and 2 x 10^5, each damped
                             # about critically, only 2 x 10^5 held all three probe stems (materials/squash.py, docs/herb_physics.md)
squash_damping: 80.0         # N s/m: critical for a plate (8 g) on that spring, 2 sqrt(k m): a plate does not bounce on a stem
rolling_friction: 1.0e-5      # m, EST: rolling resistance (0.01 mm: ~1 % of the stem radius); without it bare stems tipped
                             # out rolled on at up to 150 rad/s and 0 of 3 re-formed 10 g bare piles settled (3 of 3 with it;
                             # a 30 g one still rolled at 26 rad/s; docs/herb_physics.md)
spin_inertia: 10.0           # a link's inertia about its own axis, times its shape's: NOT a material property but what keeps
                             # PyBullet's multibodies stable. A stem rolling fast with its shape's inertia sinks into what
                             # it lies on and is thrown (a bare stem on a 20 deg slope: 5.4 mm deep, 14 m/s); at 10, 0.01 mm.
                             # It rolls down a slope at 0.22 of its acceleration with the shape's inertia (docs/herb_physics.md, "Rolling stems")
bend_inertia: 10.0           # and across it, times its shape's: NOT a material property either, but what lets the solver hold
                             # a link squeezed between the plates (at 1x, E6's picks on 1.5 g piles passed 1-2 mm into a plate;
                             # docs/herb_physics.md, "Squeezed links")
identical_strands: true      # SPEC 3
seed: 0                      # fixed: the product's protrusion pattern, not a batch
bulk_packing: 0.03           # solid fraction of a loose pile, EST: only for the fit-in-box check
soft_leaves: false           # leaves are capsules: soft (cloth) leaves need leaf_shape blade (README "Soft leaves")
