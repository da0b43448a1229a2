"""executive: a behaviour-tree robot executive taught by demonstration (L3D) for a simulated PR2."""

__version__ = "0.1.0"
