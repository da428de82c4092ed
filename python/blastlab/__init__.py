"""blastlab: shock-tube blast experiments on protective foams, from Python.

The same library as the ``blastlab`` command, in the notebook::

    import blastlab
    rec = blastlab.read("fixtures/twin/F384-L200.mcap")
    r = blastlab.reduce(rec, models=())
    r.transmitted["plateau_pa"], r.traces["transmitted_pa"]

Every figure equals the command line's ``--json`` answer for the same input. Errors:
``blastlab.BadInput`` (a ``ValueError``: the record, its metadata or an argument, with the
message the command prints) and ``blastlab.Error`` (a ``RuntimeError``: a failure on sound
input). Reading, reducing and the models release the interpreter lock, so threads run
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
    calibrate,
    campaign,
    read,
    reduce,
    shpb,
    verify,
)
from . import models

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
    "verify",
]
