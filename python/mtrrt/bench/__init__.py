"""The experiment harness: ``mtrrt bench`` (suites, runner, OMPL database and log,
statistics, figures, OMPL peers). One concept per module:

suite     the YAML suite files under ``benches/``
runner    job list, seeds, one run in a worker, streaming into the database
executors where runs execute: local processes or a Dask cluster; worker deaths
compare   outcome columns against measurements; are two benches identical
database  OMPL's benchmark database schema (SQLite), resume key
ompl_log  OMPL's benchmark log text format
stats     mean, variance, median, 95 % CI, normalization to RRT, tables
figures   solved fraction over time, box plots, Fig. 2 and Fig. 3 of the paper
peers     OMPL's control planners on the identical problem
progress  the terminal progress display
cli       the ``bench`` subcommand
"""

from .suite import Suite, load_suite

__all__ = ["Suite", "load_suite"]
