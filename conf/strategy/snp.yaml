# Spread-and-Pick (SPEC 4.4): at the GI point u, open to the maximum aperture (71.12 mm)
# along the line from u to the entanglement peak v, then close. GI settings come from gi.yaml.
defaults:
  - gi
  - _self_
_target_: pbtangle.strategies.SpreadAndPick
name: snp
