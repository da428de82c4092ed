"""The models one at a time, as ``blastlab model rppl|fv`` gives them (dicts whose
histories, profiles and fields are numpy arrays)."""

from ._blastlab import fv, rppl

__all__ = ["fv", "rppl"]
