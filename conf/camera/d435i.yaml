# Intel RealSense D435i on a fixed stand, looking straight down (SPEC 2, HARDWARE.md).
# It stands where its field of view just covers the picking area, but never closer than
# min_height (the sensor's minimum range); the tiny renderer draws it in DIRECT mode.
_target_: pbtangle.sim.camera.CameraSpec
width: 424          # px: a real D435i depth mode (16:9 like 848x480); ~25-35 ms per render
height: 240
hfov_deg: 87.0      # depth field of view 87 x 58 degrees
near: 0.1           # m, clip planes
far: 2.0
noise: true         # stereo noise sigma_z = z^2 eps / (f_px B)
subpixel: 0.08      # eps, HARDWARE.md 0.08-0.1
baseline: 0.05      # m, stereo baseline
min_height: 0.2     # m, minimum range ~0.17 m plus a margin
