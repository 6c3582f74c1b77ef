"""How an item gives under a plate: its squash, a spring and damper in every plate contact.

A strand's 0.04 g link squeezed by the servo's 6.5 N a plate carries some 16,000 times
its weight.  Between rigid plates Bullet's iterative solver cannot balance that: a stem
pressed on the floor, or doubled over between the plates, is shot out at 10-20 m/s
(docs/herb_physics.md).  Stems are soft (PVC, plant tissue) and give under a plate like
a stiff spring.  Declared as the plates' contact stiffness and damping, every plate
contact becomes a spring and damper that Bullet integrates implicitly, and the overlap
under a steady squeeze F is the squash: F / stiffness at each contact point (a link lying
along a plate touches it at one or two), beyond Bullet's 0.01 mm.  It does not cure a
bundle of links doubled up between the plates: their contacts with each other stay rigid,
and the unconverged overlap then shows at the soft plate contact.
Steel wire gives nothing measurable at these forces: staples declare none (rigid plates).
"""

from __future__ import annotations

from pbtangle.config import require


def check_squash(stiffness: float | None, damping: float | None) -> None:
    """Stop on half a spring, or a spring that does not push back."""
    require(
        (stiffness is None) == (damping is None),
        "material.squash_stiffness",
        "set it together with material.squash_damping, or neither (rigid plates)",
    )
    if stiffness is not None:
        require(stiffness > 0, "material.squash_stiffness", f"{stiffness} N/m must be positive")
        require(damping > 0, "material.squash_damping", f"{damping} N s/m must be positive")
