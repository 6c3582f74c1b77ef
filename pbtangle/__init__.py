"""pbtangle: a PyBullet simulator of robotic picking from piles of tangle-prone materials."""

__version__ = "0.1.0"
