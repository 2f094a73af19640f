"""The voice engine's optional dependencies, imported when first used (the ``voice`` extra)."""
from __future__ import annotations

from types import ModuleType

EXTRA_HINT = "install the 'voice' extra: pip install -e .[voice]"


class VoiceUnavailable(ImportError):
    """A package the voice engine needs is not installed; the message names the extra."""


def _missing(package: str, exc: ImportError) -> VoiceUnavailable:
    return VoiceUnavailable(f"speech recognition needs {package} ({exc}); {EXTRA_HINT}")


def pocketsphinx() -> ModuleType:
    """The pocketsphinx module, or :class:`VoiceUnavailable`."""
    try:
        import pocketsphinx as module  # deferred: optional dependency (the voice extra)
    except ImportError as exc:
        raise _missing("pocketsphinx", exc) from exc
    return module


def webrtcvad() -> ModuleType:
    """The webrtcvad module (from webrtcvad-wheels), or :class:`VoiceUnavailable`."""
    try:
        import webrtcvad as module  # deferred: optional dependency (the voice extra)
    except ImportError as exc:
        raise _missing("webrtcvad-wheels", exc) from exc
    return module
