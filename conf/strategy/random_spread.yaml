# Random spread (SPEC 4.5): at the GI point u, spread to the maximum aperture (71.12 mm)
# along a direction drawn uniformly from [0, 180) degrees, then close. It controls for
# SnP's spread: the same pick, the direction not chosen. GI settings come from gi.yaml.
defaults:
  - gi
  - _self_
_target_: pbtangle.strategies.RandomSpread
name: random_spread
