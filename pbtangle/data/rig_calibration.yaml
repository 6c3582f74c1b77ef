# Real measurements the simulated materials are calibrated against, and nothing else.
# Source: ../shared/SPEC.md section 6, "Calibration data from the real rig" (the study's
# own rig: Sawyer + Actobotics gripper, fixed-point picking).  Version 1, copied verbatim;
# change it only when the source changes, and bump the version with it.
version: 1
source: "SPEC.md section 6 (real rig)"

staples_e2:
  description: "E2: FP, staples, w = 40 mm, p = 60 g, 60 trials per leg length; picked mass in g"
  method: fp
  aperture_mm: 40.0
  pile_mass_g: 60.0
  trials_per_condition: 60
  picked_mass_g:          # l (mm): [mean, s.d.]
    6: [1.786, 1.013]
    8: [2.466, 1.370]
    10: [3.184, 1.729]
    12: [2.986, 1.333]
  peak_protrusion_length_mm: 10
  # Acceptance (issue: calibrate), not rig data: each mean within 15 %, each s.d. within 20 %.
  mean_tolerance: 0.15
  sd_tolerance: 0.20

plastic_herbs_e1:
  description: "E1: FP, plastic herbs with vs without protrusions; strands 1.08 g / 0.68 g"
  method: fp
  strand_mass_g: {plastic_herb: 1.08, plastic_herb_bare: 0.68}
  # "The mean picked mass is higher with protrusions at every aperture"
  higher_mean_with_protrusions: true
  # "the picked-mass variance is about 76 % higher with protrusions than without"
  variance_ratio: 1.76
  # Acceptance (issue: calibrate, "near +76 %"), not rig data: the ratio within 20 % of 1.76.
  variance_ratio_tolerance: 0.20
