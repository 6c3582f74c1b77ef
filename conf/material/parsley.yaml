# Flat-leaf parsley (SPEC 3, E7): a stem with leaflets (blade protrusions).
# Natural variation: each quantity with an sd is a normal truncated at mean +- 2 sd, so a
# HARDWARE.md range reads as mean +- 2 sd.  Lengths in mm, masses in g, EI in N mm^2.
defaults:
  - override /sim@_global_.sim: herbs  # jointed strands enter the grip's steps gently (conf/sim/herbs.yaml says why)
  - override /robot@_global_.robot: sawyer_actobotics_parsley  # lifts its longest stem clear of the pile
  - _self_
_target_: pbtangle.materials.herbs.HerbMaterial
name: parsley
pile_mass: 60.0              # g, EST: SPEC gives none; 3x the largest target mass (20 g, E7)
strand_mass: 2.0             # g, HARDWARE.md EST stem with leaves 1-3 g
strand_mass_sd: 0.5          # g, from the same range (+- 2 sd)
stem_length: 175.0           # mm, HARDWARE.md EST stem 10-25 cm
stem_length_sd: 37.5         # mm, from the same range
stem_radius: 1.25            # mm, EST: as wild rocket (HARDWARE.md 2-3 mm)
stem_links: 14               # EST: 7-18 mm capsules; 13 stem links + up to 13 leaflets = 26 links
protrusions: 9               # leaflets per stem, EST (about 3 leaves of 3 leaflets)
protrusions_sd: 2.0          # EST
protrusion_length: 35.0      # mm, mean PL, HARDWARE.md EST leaflets 2-5 cm
protrusion_length_sd: 7.5    # mm, from the same range
protrusion_length_min: 20.0  # mm, from the same range
protrusion_angle: 45.0       # deg from the stem towards its tip, EST
leaf_shape: blade
protrusion_width: 15.0       # mm along the stem, EST
protrusion_thickness: 0.5    # mm, EST: real blades are ~0.3 mm; thicker for robust contact at 1 ms steps
blade_margin: 0.05           # mm: Bullet's collision margin on a blade; its 1 mm default turns a blade thinner than 2 mm
                             # inside out, and stems then touch it across gaps (materials/herbs.py set_margin)
stem_stiffness: 38.0         # N mm^2, EST: as wild rocket
protrusion_stiffness: 1.6    # N mm^2, EST: leaf E ~ 10 MPa x I(15 x 0.5 mm blade) = 0.16 mm^4
joint_give: 6.0              # deg, EST: as plastic_herb
joint_spring_back: 0.05      # per step, EST: as plastic_herb
joint_damping: 0.5           # per step, EST: as plastic_herb
friction: 0.6                # leaf on leaf (pair coefficient), HARDWARE.md EST 0.3-0.8 (moisture: towards the top)
plate_friction: 0.5          # leaf on the aluminium plates, HARDWARE.md EST 0.3-0.8 (fresh leaf on metal)
squash_stiffness: 2.0e5      # N/m a contact point, EST: Hertz line contact of a 2.5 mm fresh stem (E ~ 20 MPa) along a 10 mm
                             # link gives 1-3 x 10^5 N/m.  Rigid plates shot stems out; of 0.5, 1 and 2 x 10^5, each damped
                             # about critically, only 2 x 10^5 held all three probe stems (materials/squash.py, docs/herb_physics.md)
squash_damping: 80.0         # N s/m: critical for a plate (8 g) on that spring, 2 sqrt(k m): a plate does not bounce on a stem
rolling_friction: 1.0e-5      # m, EST: as plastic_herb (a round stem must stop rolling)
spin_inertia: 10.0           # as plastic_herb: PyBullet's multibodies need it (docs/herb_physics.md, "Rolling stems")
bend_inertia: 10.0           # as plastic_herb: the solver needs it to hold a squeezed link (docs/herb_physics.md, "Squeezed links")
identical_strands: false     # natural variation (SPEC 3)
seed: ${seed}                # the run's seed: a fresh batch per seed (SPEC 3), the same batch for the same seed
bulk_packing: 0.06           # EST: only for the fit-in-box check
soft_leaves: false           # true: blades as cloth patches anchored to the stem (blades only; ~7x slower and leaky, README "Soft leaves")
