"""See a run: the 3-D view of the platform moving (:func:`view`, ``platform-cosim view``) and
the results page of the experiments (``platform-cosim page --out out``,
:mod:`platform_cosim.viewer.page`). docs/results-page.md describes both."""

from .run_view import view

__all__ = ["view"]
