"""The voice engine's optional dependencies, imported when first used."""
from __future__ import annotations

import importlib
from types import ModuleType

EXTRA_HINT = "install the 'voice' extra: pip install -e .[voice]"
_PACKAGES = {"pocketsphinx": "pocketsphinx", "webrtcvad": "webrtcvad-wheels", "soxr": "soxr"}


class VoiceUnavailable(ImportError):
    """A package the voice engine needs is not installed; the message names the extra."""


def require(module: str) -> ModuleType:
    """Import ``module`` (pocketsphinx, webrtcvad, soxr) or raise :class:`VoiceUnavailable`."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        package = _PACKAGES.get(module, module)
        raise VoiceUnavailable(f"speech recognition needs {package} ({exc}); {EXTRA_HINT}") from exc
