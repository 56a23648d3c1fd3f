"""The one exception the core raises for a bad configuration."""


class ParameterError(ValueError):
    """A parameter broke a rule. ``name`` is the parameter, ``rule`` what it must satisfy."""

    def __init__(self, name: str, rule: str, value=None):
        self.name = name
        self.rule = rule
        self.value = value
        shown = "" if value is None else f" (got {value!r})"
        super().__init__(f"parameter '{name}': {rule}{shown}")


def require(ok: bool, name: str, rule: str, value=None) -> None:
    """Raise :class:`ParameterError` naming ``name`` unless ``ok``."""
    if not ok:
        raise ParameterError(name, rule, value)


def finite(x) -> bool:
    try:
        return x == x and abs(x) != float("inf")
    except TypeError:
        return False
