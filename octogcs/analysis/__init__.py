"""Log analysis: the paper's tables for recorded flights (`octogcs analyze`)."""

from .scores import LogScores, score_log
from .series import FlightSeries, load_series

__all__ = ["FlightSeries", "LogScores", "load_series", "score_log"]
