"""The models one at a time, as ``blastlab model rppl|fv`` gives them (dicts whose
histories, profiles and fields are numpy arrays)."""

from . import _blastlab
from ._guard import guarded

fv = guarded(_blastlab.fv, "blastlab.models.fv")
rppl = guarded(_blastlab.rppl, "blastlab.models.rppl")

__all__ = ["fv", "rppl"]
