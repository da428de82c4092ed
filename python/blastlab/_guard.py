"""Wrong types are bad input: every function of the package raises ``BadInput`` (a
``ValueError``, with the argument named) for an argument of the wrong type, as the command
line exits 2 for a flag it cannot read, instead of the ``TypeError`` or ``OverflowError`` the
native argument conversion raises. A ``bool`` is refused wherever a number or a text is
expected (``factor=True`` is not 1 Pa/V); only the switches take one.
"""

import functools
import inspect

from ._blastlab import BadInput

#: The arguments that are switches (a bool is their value).
SWITCHES = frozenset({"sweep", "bisection", "save", "cache"})


def _bools_in(value):
    """Whether `value` is a bool, or a list or tuple holding one."""
    if isinstance(value, bool):
        return True
    if isinstance(value, (list, tuple)):
        return any(isinstance(v, bool) for v in value)
    return False


def guarded(native, name):
    """`native` called with its arguments checked (module doc); `name` is how the user calls
    it (``blastlab.reduce``), for the messages."""
    try:
        signature = inspect.signature(native)
    except (TypeError, ValueError):
        signature = None

    @functools.wraps(native)
    def call(*args, **kwargs):
        if signature is not None:
            try:
                bound = signature.bind(*args, **kwargs)
            except TypeError as e:
                raise BadInput(f"{name}: {e}") from None
            for arg, value in bound.arguments.items():
                if arg not in SWITCHES and _bools_in(value):
                    raise BadInput(
                        f"{name}: argument {arg!r}: a bool ({value!r}) where a number or a text is expected"
                    )
        try:
            return native(*args, **kwargs)
        except (TypeError, OverflowError) as e:
            # the native conversion of an argument (its message names the argument)
            raise BadInput(f"{name}: {e}") from None

    return call
