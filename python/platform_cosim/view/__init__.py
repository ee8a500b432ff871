"""See a run: the 3-D view of the platform moving (``view``) and the results page of the
experiments (``python -m platform_cosim.view.page --out out``)."""

from .run_view import view

__all__ = ["view"]
