"""blastlab: shock-tube blast experiments on protective foams, from Python.

The same library as the ``blastlab`` command, in the notebook::

    import blastlab
    rec = blastlab.read("fixtures/twin/F384-L200.mcap")
    r = blastlab.reduce(rec, models=())
    r.transmitted["plateau_pa"], r.traces["transmitted_pa"]

Every figure equals the command line's ``--json`` answer for the same input. Errors:
``blastlab.BadInput`` (a ``ValueError``: the record, its metadata or an argument, with the
message the command prints) and ``blastlab.Error`` (a ``RuntimeError``: a failure on sound
input; an argument of the wrong type is ``BadInput`` too, naming it). Reading, reducing and
the models release the interpreter lock, so threads run
them in parallel; Ctrl-C stops a long run.
"""

from ._blastlab import (
    BadInput,
    BarShot,
    Campaign,
    Error,
    Record,
    Reduction,
    __version__,
)
from . import _blastlab
from ._guard import guarded
from . import models
from . import _study

# an argument of the wrong type is bad input, said as such (blastlab._guard)
calibrate = guarded(_blastlab.calibrate, "blastlab.calibrate")
campaign = guarded(_blastlab.campaign, "blastlab.campaign")
read = guarded(_blastlab.read, "blastlab.read")
reduce = guarded(_blastlab.reduce, "blastlab.reduce")
shpb = guarded(_blastlab.shpb, "blastlab.shpb")
verify = guarded(_blastlab.verify, "blastlab.verify")
study = guarded(_study.study, "blastlab.study")

__all__ = [
    "BadInput",
    "BarShot",
    "Campaign",
    "Error",
    "Record",
    "Reduction",
    "__version__",
    "calibrate",
    "campaign",
    "models",
    "read",
    "reduce",
    "shpb",
    "study",
    "verify",
]
