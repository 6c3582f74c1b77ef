# Plastic herb without protrusions (SPEC 3, E1): the same stem as plastic_herb.
# Lengths in mm, masses in g, stiffness EI in N mm^2.  EST: a starting value to calibrate.
defaults:
  - override /sim@_global_.sim: herbs  # jointed strands enter the grip's steps gently (conf/sim/herbs.yaml says why)
  - override /robot@_global_.robot: sawyer_actobotics_herbs  # lifts a strand clear of the pile before the reading
  - _self_
_target_: pbtangle.materials.herbs.HerbMaterial
name: plastic_herb_bare
pile_mass: 30.0              # g (SPEC 5, E1)
strand_mass: 0.68            # g per strand (SPEC 3)
strand_mass_sd: 0.0          # strands of one kind are identical (SPEC 3)
stem_length: 120.0           # mm, EST: as plastic_herb
stem_length_sd: 0.0
stem_radius: 1.1             # mm, EST: as plastic_herb (2.2 mm stems, PHYSICS-NOTES prototype)
stem_links: 12               # EST: as plastic_herb; 11 links per strand
protrusions: 0               # SPEC 3: no protrusions
protrusions_sd: 0.0
stem_stiffness: 30.0         # N mm^2, EST: as plastic_herb
joint_give: 6.0              # deg, EST: as plastic_herb
joint_spring_back: 0.05      # per step, EST: as plastic_herb
joint_damping: 0.5           # per step, EST: as plastic_herb
friction: 0.4                # strand on strand (pair coefficient), plastic-plastic, HARDWARE.md EST 0.2-0.6
plate_friction: 0.4          # strand on the aluminium plates (EST, within the plastic range)
squash_stiffness: 2.0e5      # N/m a contact point, EST: Hertz line contact of a 2.2 mm soft-PVC stem (E ~ 25 MPa) along a 10 mm
                             # link gives 1-3 x 10^5 N/m.  Rigid plates shot stems out; of 0.5, 1 and 2 x 10^5, each damped
                             # about critically, only 2 x 10^5 held all three probe stems (materials/squash.py, docs/herb_physics.md)
squash_damping: 80.0         # N s/m: critical for a plate (8 g) on that spring, 2 sqrt(k m): a plate does not bounce on a stem
rolling_friction: 1.0e-5      # m, EST: as plastic_herb (a round stem must stop rolling)
spin_inertia: 10.0           # as plastic_herb: PyBullet's multibodies need it (docs/herb_physics.md, "Rolling stems")
bend_inertia: 10.0           # as plastic_herb: the solver needs it to hold a squeezed link (docs/herb_physics.md, "Squeezed links")
identical_strands: true      # SPEC 3
seed: 0
bulk_packing: 0.03           # EST: only for the fit-in-box check
soft_leaves: false           # no leaves to soften (soft leaves need leaf_shape blade)
