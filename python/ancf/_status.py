"""How a run ended: one vocabulary for ``Model.simulate``, ``Scene.run``, ``summary.json``, the
studies and the report.

- ``finished``: ran to ``t_end`` (a static run: converged);
- ``stopped``: a callback asked the run to stop;
- ``interrupted``: SIGINT / SIGTERM / Ctrl-C;
- ``failed``: an error ended the run.

The older words are aliases: ``"ok"`` and ``"completed"`` mean ``finished``. :class:`Status` is
a ``str`` (it prints, compares and serializes as its word) whose ``==`` also accepts the
aliases, so ``out["status"] == "completed"`` written for an older version stays true.
"""

from __future__ import annotations

__all__ = ["Status", "WORDS", "ALIASES", "is_finished"]

#: The four words, in the order of how well a run went.
WORDS = ("finished", "stopped", "interrupted", "failed")
#: Older words and what they mean now.
ALIASES = {"ok": "finished", "completed": "finished"}


def _canonical(word: object) -> object:
    return ALIASES.get(word, word) if isinstance(word, str) else word


class Status(str):
    """A run's status word (``finished``, ``stopped``, ``interrupted``, ``failed``); equal to
    its aliases (``"ok"``, ``"completed"`` for ``finished``). ``Status("ok")`` is
    ``"finished"``; a word outside the vocabulary is a ``ValueError`` naming the words."""

    __slots__ = ()

    def __new__(cls, word: str = "finished") -> Status:
        canonical = _canonical(str(word))
        if canonical not in WORDS:
            raise ValueError(
                f"status must be one of {', '.join(WORDS)} (or an alias: "
                f"{', '.join(ALIASES)}), got {word!r}"
            )
        return super().__new__(cls, canonical)

    def __eq__(self, other: object) -> bool:
        return str.__eq__(self, _canonical(other))

    def __ne__(self, other: object) -> bool:
        return not self.__eq__(other)

    __hash__ = str.__hash__

    def __repr__(self) -> str:
        return f"Status({str.__repr__(self)})"

    def __reduce__(self):
        return (Status, (str(self),))


def is_finished(status: object) -> bool:
    """Whether ``status`` (a :class:`Status`, a word or an alias, e.g. read back from a CSV)
    says the run finished."""
    return _canonical(status) == "finished"
