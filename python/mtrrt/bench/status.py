"""OMPL's planner status values (ompl::base::PlannerStatus), as the benchmark database stores them.

Its own module, with no imports, so that the peers, the database and the runner all
use it without importing each other.
"""

from __future__ import annotations


class Status:
    UNKNOWN = 0
    INVALID_START = 1
    INVALID_GOAL = 2
    TIMEOUT = 4
    APPROXIMATE = 5
    EXACT = 6
    CRASH = 7
    ABORT = 8
