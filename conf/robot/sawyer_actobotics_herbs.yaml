# The Sawyer of sawyer_actobotics.yaml, lifting herbs high enough to weigh them (herb materials pick it).
# The reading counts only items hanging clear of the pile top (pbtangle/trial.py), and a strand
# held by its end hangs its whole length below the plate tips: at the staples' 40 mm most
# 120 mm strands still trailed on the pile.  A 3-strand plastic pick with all 3 strands between
# the plates weighed 1 of them at 40 mm and all 3 at 160 mm (docs/herb_physics.md).  So the tips rise
# a strand's longest length (120 mm: plastic herbs, and wild rocket's mean + 2 sd) plus the
# staples' 40 mm above the pile top.
defaults:
  - sawyer_actobotics
  - _self_
lift_height: 160.0         # mm above the pile top
