# As sawyer_actobotics_herbs.yaml, for parsley's longer stems: 175 + 2 x 37.5 = 250 mm at the
# longest (conf/material/parsley.yaml), plus the staples' 40 mm.
defaults:
  - sawyer_actobotics_herbs
  - _self_
lift_height: 290.0         # mm above the pile top
