"""The viewer's optional dependency: importing meshcat with a clear error if it is missing.

``ViewerError`` (a scene that cannot be built or shown: missing meshcat, a mesh file not
found, no meshcat server answering) lives with the other errors in ``mmplan.exceptions``."""

from __future__ import annotations

import warnings

from ..exceptions import ViewerError

__all__ = ["ViewerError", "require_meshcat"]


def require_meshcat():
    """Import and return the ``meshcat`` package, or raise ViewerError saying how to
    install it (the viewer is optional: nothing else in mmplan imports meshcat)."""
    try:
        with warnings.catch_warnings():  # meshcat 0.3.2 imports a deprecated pyzmq module
            warnings.simplefilter("ignore", DeprecationWarning)
            import meshcat
        import meshcat.animation  # noqa: F401
        import meshcat.commands  # noqa: F401
        import meshcat.geometry  # noqa: F401
    except ImportError as exc:
        raise ViewerError(
            f"the viewer needs the 'meshcat' package ({exc}); install it with `pip install meshcat`"
        ) from None
    return meshcat
