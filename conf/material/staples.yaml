# Rapesco 923-type staples (SPEC 3, HARDWARE.md).  Lengths in mm, pile mass in g.
_target_: pbtangle.materials.staples.StapleMaterial
name: staples
protrusion_length: 10.0    # mm, leg length l (923/6, /8, /10, /12)
crown: 12.0                # mm, d
wire_width: 0.75           # mm, EST (HARDWARE.md: about 0.75 x 0.55 mm)
wire_thickness: 0.55       # mm, EST
density: 7850.0            # kg/m^3, steel
pile_mass: 60.0            # g (SPEC 5, E2)
friction: 0.5              # staple on staple (pair coefficient), steel-steel, HARDWARE.md EST 0.4-0.6 kinetic; to calibrate
plate_friction: 0.45       # staple on the aluminium plates (EST, steel-aluminium ~0.45 kinetic); to calibrate
restitution: 0.0
bulk_packing: 0.1          # solid fraction of a loose pile: only for the fit-in-box check
