"""The paper's figures from saved data: `make_figures` (the ``turnover figures`` command),
the figure functions of `turnover.figures.paper`, and `movie`."""

from turnover.figures.make import FigureReport, make_figures
from turnover.figures.movie import movie

__all__ = ["FigureReport", "make_figures", "movie"]
